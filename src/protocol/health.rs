//! Numerical health of a run: what stops it, with a message a user can act on.

use crate::engine::state::World;
use crate::engine::stats::StepStats;
use serde::{Deserialize, Serialize};

/// What went wrong, where and when.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HealthProblem {
    pub step: u64,
    pub time: f64,
    /// The disk at fault, 1-based as in the XYZ files.
    pub disk: usize,
    pub message: String,
}

impl std::fmt::Display for HealthProblem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "step {} (t = {:.6}): disk {}: {}",
            self.step, self.time, self.disk, self.message
        )
    }
}

/// Check the state after a step: every position and velocity finite, no pair or wall
/// overlap beyond `max_overlap` (a fraction of the contact's diameter), no disk outside the
/// container. The common case costs one pass of additions over the disks.
pub fn check(world: &World, stats: &StepStats, max_overlap: f64) -> Option<HealthProblem> {
    let d = &world.disks;
    let sum: f64 = d
        .position
        .iter()
        .zip(&d.velocity)
        .map(|(p, v)| p.x + p.y + v.x + v.y)
        .sum::<f64>()
        + d.spin.iter().sum::<f64>();
    let problem = |disk: usize, message: String| {
        Some(HealthProblem {
            step: world.step,
            time: world.time(),
            disk: disk + 1,
            message,
        })
    };
    if !sum.is_finite() {
        let i = (0..d.len())
            .find(|&i| {
                !(d.position[i].x.is_finite()
                    && d.position[i].y.is_finite()
                    && d.velocity[i].x.is_finite()
                    && d.velocity[i].y.is_finite()
                    && d.spin[i].is_finite())
            })
            .unwrap_or(0);
        return problem(
            i,
            format!(
                "position, velocity or spin is not finite (x = ({}, {}), v = ({}, {}), ω = {}); \
                 the integration blew up: the time step is probably too large for the \
                 stiffness (numerics.time_step, *.normal_stiffness), or a mass or diameter is \
                 tiny",
                d.position[i].x, d.position[i].y, d.velocity[i].x, d.velocity[i].y, d.spin[i]
            ),
        );
    }
    if stats.outside > 0 {
        let c = world.container.centre(world.time());
        let i = (0..d.len())
            .find(|&i| (d.position[i] - c).norm() > world.container.radius)
            .unwrap_or(0);
        return problem(
            i,
            format!(
                "its centre lies {:.4} from the container centre, outside the wall (R = {}); \
                 the wall is too soft for the impact speed (wall.normal_stiffness) or the time \
                 step too large",
                (d.position[i] - c).norm(),
                world.container.radius
            ),
        );
    }
    if stats.max_pair_overlap > max_overlap {
        let (mut worst, mut at) = (0.0, (0, 0));
        for e in &world.pairs.entries {
            let (i, j) = (e.lo as usize, e.hi as usize);
            let contact = 0.5 * (d.diameter[i] + d.diameter[j]);
            let overlap = (contact - (d.position[i] - d.position[j]).norm()) / contact;
            if overlap > worst {
                worst = overlap;
                at = (i, j);
            }
        }
        return problem(
            at.0,
            format!(
                "overlaps disk {} by {:.4} of a diameter, beyond numerics.max_overlap = {}; \
                 the contact is too soft for the impact speed (particle.normal_stiffness) or \
                 the time step too large",
                at.1 + 1,
                worst,
                max_overlap
            ),
        );
    }
    if stats.max_wall_overlap > max_overlap {
        let c = world.container.centre(world.time());
        let (i, overlap) = (0..d.len())
            .map(|i| {
                let o = ((d.position[i] - c).norm() + 0.5 * d.diameter[i] - world.container.radius)
                    / d.diameter[i];
                (i, o)
            })
            .fold((0, f64::NEG_INFINITY), |a, b| if b.1 > a.1 { b } else { a });
        return problem(
            i,
            format!(
                "overlaps the wall by {overlap:.4} of its diameter, beyond numerics.max_overlap \
                 = {max_overlap}; the wall is too soft for the impact speed \
                 (wall.normal_stiffness) or the time step too large"
            ),
        );
    }
    None
}
