//! Radial profile of a state: how density, order and motion change from the container's
//! centre to its wall, or from a cluster's centre to its surface. It shows the mechanism the
//! paper gives for its disordered regions (the rim squeezed to the wall while the centre stays
//! unaffected) and whether a cluster melts from its surface (a disordered, mobile outer layer
//! around a solid core, as swirled spheres do).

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
    /// Mean over the ring's disks of the speed left when the best rigid motion of all disks
    /// is taken away ([`rigid_motion`]): how fast they move with respect to the whole. Zero
    /// when everything moves as one body, as a cluster carried by the bottom does; large in a
    /// molten layer. `None` as `mean_speed`.
    pub non_rigid_speed: Option<f64>,
}

/// The rigid motion that best fits the disks' velocities in least squares: the translation
/// `V` (their mean velocity) and the angular velocity `Ω` about their centroid `c`,
/// `Ω = Σ (x − c) × (v − V) / Σ |x − c|²`. Returns `(c, V, Ω)`.
pub fn rigid_motion(positions: &[Vec2], velocities: &[Vec2]) -> (Vec2, Vec2, f64) {
    let (centroid, translation) = (mean(positions), mean(velocities));
    let (mut moment, mut inertia) = (0.0, 0.0);
    for (x, v) in positions.iter().zip(velocities) {
        let (r, u) = (x - centroid, v - translation);
        moment += r.x * u.y - r.y * u.x;
        inertia += r.norm_squared();
    }
    let omega = if inertia > 0.0 { moment / inertia } else { 0.0 };
    (centroid, translation, omega)
}

/// The mean of `vectors` (zero for none).
fn mean(vectors: &[Vec2]) -> Vec2 {
    vectors.iter().fold(Vec2::zeros(), |a, v| a + v) / vectors.len().max(1) as f64
}

/// The disks' centroid and the radius of the smallest circle about it that holds every disk
/// whole: the centre and radius of a profile of a cluster rather than of the container.
pub fn cluster_circle(positions: &[Vec2], sigma: f64) -> (Vec2, f64) {
    let centroid = mean(positions);
    let reach = positions
        .iter()
        .map(|p| (p - centroid).norm())
        .fold(0.0, f64::max);
    (centroid, reach + sigma / 2.0)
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
    let rigid = velocities.map(|v| rigid_motion(positions, v));
    let mut counts = vec![(0usize, 0usize, 0usize, 0.0f64, 0.0f64); rings];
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
        if let (Some(v), Some((centroid, mean, omega))) = (velocities.and_then(|v| v.get(i)), rigid)
        {
            let r = p - centroid;
            c.3 += v.norm();
            c.4 += (v - mean - omega * Vec2::new(-r.y, r.x)).norm();
        }
    }
    counts
        .iter()
        .enumerate()
        .map(|(k, &(n, hex, sq, speed, non_rigid))| {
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
                non_rigid_speed: (velocities.is_some() && n > 0).then(|| non_rigid / n as f64),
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
            hexagonal_symmetry: true,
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
        // The non-rigid speeds are what is left after the fitted rigid motion.
        let (c, v, w) = rigid_motion(&positions, &velocities);
        let left = |i: usize| {
            let r = positions[i] - c;
            (velocities[i] - v - w * Vec2::new(-r.y, r.x)).norm()
        };
        assert!((p[0].non_rigid_speed.unwrap() - (left(0) + left(1)) / 2.0).abs() < 1e-15);
        assert!((p[1].non_rigid_speed.unwrap() - left(2)).abs() < 1e-15);
        // Area fraction: 2 · π/4 over π · 2².
        assert!((p[0].area_fraction - 2.0 / 4.0 / 4.0).abs() < 1e-15);
        assert!((p[1].area_fraction - 1.0 / 4.0 / 12.0).abs() < 1e-15);
        assert!(
            radial_profile(&positions, None, &orders, Vec2::zeros(), 4.0, 1.0, 2)[0]
                .mean_speed
                .is_none()
        );
    }

    #[test]
    fn a_rigid_motion_is_found_exactly_and_leaves_no_non_rigid_speed() {
        // Disks translating at (0.3, −0.2) and turning at Ω = 0.7 about their centroid.
        let positions = [
            Vec2::new(0.0, 0.0),
            Vec2::new(2.0, 0.5),
            Vec2::new(-1.0, 3.0),
            Vec2::new(1.5, -2.0),
        ];
        let (translation, omega) = (Vec2::new(0.3, -0.2), 0.7);
        let (centroid, _) = cluster_circle(&positions, 0.0);
        let velocities: Vec<Vec2> = positions
            .iter()
            .map(|x| {
                let r = x - centroid;
                translation + omega * Vec2::new(-r.y, r.x)
            })
            .collect();
        let (c, v, w) = rigid_motion(&positions, &velocities);
        assert!((c - centroid).norm() < 1e-15);
        assert!((v - translation).norm() < 1e-15);
        assert!((w - omega).abs() < 1e-15);
        let orders = [DiskOrder {
            q6: 0.0,
            neighbors: 0,
            hexagonal_symmetry: false,
            class: OrderClass::Disordered,
        }; 4];
        let p = radial_profile(&positions, Some(&velocities), &orders, c, 4.0, 1.0, 2);
        assert!(p.iter().all(|r| r.non_rigid_speed.unwrap() < 1e-15));
    }

    #[test]
    fn the_cluster_circle_is_centred_on_the_centroid_and_holds_every_disk_whole() {
        let positions = [
            Vec2::new(1.0, 1.0),
            Vec2::new(3.0, 1.0),
            Vec2::new(2.0, 4.0),
        ];
        let (centre, radius) = cluster_circle(&positions, 1.0);
        assert!((centre - Vec2::new(2.0, 2.0)).norm() < 1e-15);
        // The farthest centre is (2, 4), two away; plus σ/2.
        assert!((radius - 2.5).abs() < 1e-15);
        // Every disk then lies in one of the rings of a profile about it.
        let orders = [DiskOrder {
            q6: 0.0,
            neighbors: 0,
            hexagonal_symmetry: false,
            class: OrderClass::Disordered,
        }; 3];
        let p = radial_profile(&positions, None, &orders, centre, radius, 1.0, 4);
        assert_eq!(p.iter().map(|r| r.disks).sum::<usize>(), 3);
    }
}
