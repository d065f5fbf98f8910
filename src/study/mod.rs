//! Studies of many state points: sweep files and their plan (`sweep_file`), running the
//! points on all cores (`runner`), one point's keep / reclassify / resume policy (`point`),
//! the figures (`plot`), the adaptive refinement of a contour (`refine`), the classification sensitivity
//! (`sensitivity`), where its curves peak (`maxima`) and what a (P, A) map's regions show
//! (`regions`).

pub mod folder;
pub mod maxima;
pub mod plot;
pub mod point;
pub mod refine;
pub mod regions;
pub mod runner;
pub mod sensitivity;
pub mod slurm;
pub mod sweep;
pub mod sweep_file;

pub use sweep_file::*;
