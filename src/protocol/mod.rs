//! The protocol of one state point: the initial state, the run with its sampling and
//! snapshots, the run folder it writes, checkpoints and the health check.

pub mod checkpoint;
pub mod health;
pub mod init;
pub mod run;
pub mod run_folder;
