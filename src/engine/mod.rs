//! The engine: the state of the disks, the contact laws, the forces, the neighbour search
//! and the time step. Nothing here reads the input format; `config` builds these types.

pub mod checksum;
pub mod contact;
pub mod forces;
pub mod history;
pub mod lanes;
pub mod neighbors;
pub mod state;
pub mod stats;
pub mod step;
