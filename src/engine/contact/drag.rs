//! Viscous drag of the container's bottom.

use crate::Vec2;

/// Drag on a disk of mass `m` moving with `v` over a bottom moving with `v_c`:
/// `F_b = −γ_b m (v − v_c)`. It exerts no torque.
#[inline]
pub fn bottom_drag(damping: f64, mass: f64, velocity: Vec2, bottom_velocity: Vec2) -> Vec2 {
    (velocity - bottom_velocity) * (-damping * mass)
}
