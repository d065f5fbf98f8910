//! Radial profile of a state: how density, order and motion change from the container's
//! centre to its wall. It shows the mechanism the paper gives for its disordered regions
//! (the rim squeezed to the wall while the centre stays unaffected).

use super::order::{DiskOrder, OrderClass};
use crate::Vec2;

/// One ring `r_inner ≤ |x − centre| < r_outer` of the profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ring {
    pub r_inner: f64,
    pub r_outer: f64,
    /// Disks whose centres lie in the ring.
    pub disks: usize,
    /// Their area, `disks · π σ²/4`, over the ring's area.
    pub area_fraction: f64,
    /// Fractions of the ring's disks that are hexagonal and square (0 for an empty ring).
    pub f_hex: f64,
    pub f_sq: f64,
    /// Mean lab-frame speed of the ring's disks (`None` without velocities or disks).
    pub mean_speed: Option<f64>,
}

/// The profile in `rings` rings of equal width from the centre to `radius` (the container's
/// radius; a centre exactly on the wall falls in the outer ring), for disks of diameter
/// `sigma`.
pub fn radial_profile(
    positions: &[Vec2],
    velocities: Option<&[Vec2]>,
    orders: &[DiskOrder],
    centre: Vec2,
    radius: f64,
    sigma: f64,
    rings: usize,
) -> Vec<Ring> {
    let rings = rings.max(1);
    let width = radius / rings as f64;
    let mut counts = vec![(0usize, 0usize, 0usize, 0.0f64); rings];
    for (i, p) in positions.iter().enumerate() {
        let r = (p - centre).norm();
        let k = ((r / width) as usize).min(rings - 1);
        let c = &mut counts[k];
        c.0 += 1;
        match orders.get(i).map(|o| o.class) {
            Some(OrderClass::Hexagonal) => c.1 += 1,
            Some(OrderClass::Square) => c.2 += 1,
            _ => {}
        }
        if let Some(v) = velocities.and_then(|v| v.get(i)) {
            c.3 += v.norm();
        }
    }
    counts
        .iter()
        .enumerate()
        .map(|(k, &(n, hex, sq, speed))| {
            let (r0, r1) = (k as f64 * width, (k + 1) as f64 * width);
            let share = |m: usize| if n == 0 { 0.0 } else { m as f64 / n as f64 };
            Ring {
                r_inner: r0,
                r_outer: r1,
                disks: n,
                area_fraction: n as f64 * sigma * sigma / 4.0 / (r1 * r1 - r0 * r0),
                f_hex: share(hex),
                f_sq: share(sq),
                mean_speed: (velocities.is_some() && n > 0).then(|| speed / n as f64),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::order::DiskOrder;

    #[test]
    fn rings_count_area_order_and_speed_of_their_disks() {
        // Two disks in the inner ring (one hexagonal, speeds 1 and 3), one on the wall.
        let positions = [
            Vec2::new(0.5, 0.0),
            Vec2::new(0.0, -1.0),
            Vec2::new(4.0, 0.0),
        ];
        let velocities = [Vec2::new(1.0, 0.0), Vec2::new(0.0, 3.0), Vec2::zeros()];
        let order = |class| DiskOrder {
            q6: 0.7,
            neighbors: 6,
            class,
        };
        let orders = [
            order(OrderClass::Hexagonal),
            order(OrderClass::Disordered),
            order(OrderClass::Square),
        ];
        let p = radial_profile(
            &positions,
            Some(&velocities),
            &orders,
            Vec2::zeros(),
            4.0,
            1.0,
            2,
        );
        assert_eq!(p.len(), 2);
        assert_eq!((p[0].disks, p[1].disks), (2, 1));
        assert_eq!((p[0].f_hex, p[0].f_sq), (0.5, 0.0));
        assert_eq!((p[1].f_hex, p[1].f_sq), (0.0, 1.0));
        assert_eq!(p[0].mean_speed, Some(2.0));
        // Area fraction: 2 · π/4 over π · 2².
        assert!((p[0].area_fraction - 2.0 / 4.0 / 4.0).abs() < 1e-15);
        assert!((p[1].area_fraction - 1.0 / 4.0 / 12.0).abs() < 1e-15);
        assert!(
            radial_profile(&positions, None, &orders, Vec2::zeros(), 4.0, 1.0, 2)[0]
                .mean_speed
                .is_none()
        );
    }
}
