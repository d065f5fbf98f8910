//! What is measured on a state: the q6 bond order and its classes, the radial profile, and
//! the statistics of repeated measurements.

pub mod clusters;
pub mod order;
pub mod radial;
pub mod record;
pub mod statistics;
