//! The per-disk forces after the pairs: the wall contact, the bottom drag and the body
//! force, disk by disk in index order.

use crate::engine::contact::{
    bottom_drag, can_touch_wall, wall_contact, ContactModel, WallKinematics,
};
use crate::engine::state::{components, components_mut, Disks, World};
use crate::engine::stats::StepStats;
use crate::Vec2;

/// Add the wall, drag and body forces to every disk of `world`, count wall contacts into
/// `stats`, and with `advance` store each disk's new wall shear. `wall_clearance_sq` holds
/// each disk's [`crate::engine::contact::wall_clearance_sq`] for this container.
#[allow(clippy::too_many_arguments)]
pub fn disk_pass(
    wall: &ContactModel,
    wall_clearance_sq: &[f64],
    bottom_damping: f64,
    body_acceleration: Vec2,
    world: &mut World,
    advance: bool,
    stats: &mut StepStats,
) {
    let dt = world.time_step;
    let time = world.time();
    // The container's position and velocity once for the whole pass (one `sincos`).
    let (container_centre, container_velocity) = world.container.motion(time);
    let container_radius = world.container.radius;
    let d: &mut Disks = &mut world.disks;

    let wall_disks = WallDisks {
        wall,
        clearance: wall_clearance_sq,
        container_centre,
        container_velocity,
        container_radius,
        dt,
        advance,
    };
    wall_disks.pass(d, stats);
    drag_pass(bottom_damping, container_velocity, d);
    if body_acceleration != Vec2::zeros() {
        for (f, m) in d.force.iter_mut().zip(&d.mass) {
            *f += body_acceleration * *m;
        }
    }
}

/// The wall pass: what every disk's wall contact needs to know.
struct WallDisks<'a> {
    wall: &'a ContactModel,
    /// Each disk's `(R − σ/2)²` (`wall_clearance_sq`).
    clearance: &'a [f64],
    container_centre: Vec2,
    container_velocity: Vec2,
    container_radius: f64,
    dt: f64,
    advance: bool,
}

impl WallDisks<'_> {
    /// Every disk's wall contact in index order. The test that a disk can touch the wall
    /// (`ρ² > (R − σ/2)²`) runs on four disks at a time where the CPU has AVX2; a group of
    /// which none can touch only clears its wall histories (the common case: only the
    /// disks at the rim are tested further).
    fn pass(&self, d: &mut Disks, stats: &mut StepStats) {
        let mut done = 0;
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: the CPU supports AVX2, checked just above.
                done = unsafe { self.groups_avx2(d, stats) };
            }
        }
        for i in done..d.len() {
            self.one(i, d, stats);
        }
    }

    /// Disk `i`: its wall contact, or a cleared wall history when it cannot touch.
    #[inline(always)]
    fn one(&self, i: usize, d: &mut Disks, stats: &mut StepStats) {
        let offset = d.position[i] - self.container_centre;
        if can_touch_wall(offset.norm_squared(), self.clearance[i]) {
            self.contact(i, d, stats);
        } else if self.advance {
            d.wall_shear[i] = 0.0;
        }
    }

    /// The wall law on disk `i`, which can touch.
    #[inline(always)]
    fn contact(&self, i: usize, d: &mut Disks, stats: &mut StepStats) {
        let disk = WallKinematics {
            position: d.position[i],
            velocity: d.velocity[i],
            spin: d.spin[i],
            diameter: d.diameter[i],
            mass: d.mass[i],
            container_centre: self.container_centre,
            container_velocity: self.container_velocity,
            container_radius: self.container_radius,
        };
        let shear = match wall_contact(self.wall, &disk, d.wall_shear[i], self.dt) {
            Some(c) => {
                d.force[i] += c.force;
                d.torque[i] += c.torque;
                stats.wall_contacts += 1;
                stats.wall_sliding += usize::from(c.sliding);
                stats.max_wall_overlap = stats.max_wall_overlap.max(c.relative_overlap);
                stats.outside += usize::from(c.relative_overlap > 0.5);
                c.shear_displacement
            }
            None => 0.0,
        };
        if self.advance {
            d.wall_shear[i] = shear;
        }
    }

    /// [`WallDisks::pass`] on whole groups of four disks; returns how many disks it covered.
    /// The test is [`can_touch_wall`] lane by lane: `ρ² = o_x o_x + o_y o_y` of the offset
    /// from the centre, the same operations in the same order as the scalar test.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn groups_avx2(&self, d: &mut Disks, stats: &mut StepStats) -> usize {
        use crate::engine::lanes::avx2::F64x4;
        use crate::engine::lanes::Real;
        let n = d.len();
        let groups = n / 4;
        let (cx, cy) = (
            F64x4::splat(self.container_centre.x),
            F64x4::splat(self.container_centre.y),
        );
        for group in 0..groups {
            let start = 4 * group;
            let p = &d.position[start..start + 4];
            let ox = F64x4::from_array([p[0].x, p[1].x, p[2].x, p[3].x]) - cx;
            let oy = F64x4::from_array([p[0].y, p[1].y, p[2].y, p[3].y]) - cy;
            let clearance = F64x4::load(self.clearance[start..start + 4].try_into().unwrap());
            // NaN counts as touching, as in `can_touch_wall`.
            let touching = (!(ox * ox + oy * oy).le(clearance)).bits();
            if touching == 0 {
                if self.advance {
                    d.wall_shear[start..start + 4].fill(0.0);
                }
                continue;
            }
            for i in start..start + 4 {
                if touching >> (i - start) & 1 == 1 {
                    self.contact(i, d, stats);
                } else if self.advance {
                    d.wall_shear[i] = 0.0;
                }
            }
        }
        4 * groups
    }
}

/// The bottom drag of every disk, [`bottom_drag`] written over the components so that the
/// loop vectorises (for AVX2 when the CPU has it): element by element the same arithmetic,
/// `f += (v − v_c) (−γ_b m)`.
fn drag_pass(damping: f64, bottom_velocity: Vec2, d: &mut Disks) {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2, checked just above.
            unsafe { drag_avx2(damping, bottom_velocity, d) };
            return;
        }
    }
    drag_lanes(damping, bottom_velocity, d);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn drag_avx2(damping: f64, bottom_velocity: Vec2, d: &mut Disks) {
    drag_lanes(damping, bottom_velocity, d);
}

#[inline(always)]
fn drag_lanes(damping: f64, bottom_velocity: Vec2, d: &mut Disks) {
    let n = d.mass.len();
    let force = &mut components_mut(&mut d.force)[..2 * n];
    let velocity = &components(&d.velocity)[..2 * n];
    let mass = &d.mass[..n];
    for i in 0..n {
        let drag = bottom_drag(
            damping,
            mass[i],
            Vec2::new(velocity[2 * i], velocity[2 * i + 1]),
            bottom_velocity,
        );
        force[2 * i] += drag.x;
        force[2 * i + 1] += drag.y;
    }
}
