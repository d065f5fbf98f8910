//! The force passes of one step: every candidate pair (`pair_pass`), then every disk's wall
//! contact, bottom drag and body force (`disk_pass`), in that fixed order.

pub mod disk_pass;
pub mod pair_pass;
