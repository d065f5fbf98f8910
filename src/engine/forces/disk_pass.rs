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
    let container_centre = world.container.centre(time);
    let container_velocity = world.container.velocity(time);
    let container_radius = world.container.radius;
    let d: &mut Disks = &mut world.disks;

    let n = d.len();
    let clearance = &wall_clearance_sq[..n];
    let (position, wall_shear) = (&d.position[..n], &mut d.wall_shear[..n]);
    for i in 0..n {
        let offset = position[i] - container_centre;
        if !can_touch_wall(offset.norm_squared(), clearance[i]) {
            if advance {
                wall_shear[i] = 0.0;
            }
            continue;
        }
        let disk = WallKinematics {
            position: d.position[i],
            velocity: d.velocity[i],
            spin: d.spin[i],
            diameter: d.diameter[i],
            mass: d.mass[i],
            container_centre,
            container_velocity,
            container_radius,
        };
        let shear = match wall_contact(wall, &disk, wall_shear[i], dt) {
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
        if advance {
            wall_shear[i] = shear;
        }
    }
    drag_pass(bottom_damping, container_velocity, d);
    if body_acceleration != Vec2::zeros() {
        for (f, m) in d.force.iter_mut().zip(&d.mass) {
            *f += body_acceleration * *m;
        }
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
