//! Reading and writing: extended XYZ snapshots, PNG pictures, the run's summary and series.

pub mod atomic;
pub mod chart;
pub mod folder_lock;
pub mod frames;
pub mod lammps;
pub mod order_record;
pub mod picture;
pub mod svg;
pub mod xyz;
