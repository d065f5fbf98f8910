//! What is measured on a state: the q6 bond order and its classes, and the statistics of
//! repeated measurements.

pub mod order;
pub mod statistics;
