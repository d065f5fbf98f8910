//! Initial states: random non-overlapping placement from the seed.

use crate::config::Config;
use crate::engine::state::{Disks, World};
use crate::engine::step::Stepper;
use crate::Vec2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Jamming limit of random sequential adsorption of equal disks, 0.547 (Feder 1980,
/// J. Theor. Biol. 87, 237; Hinrichsen, Feder & Jøssang 1986): random insertion cannot
/// reach a higher filling fraction, so asking for one fails at once.
pub const RANDOM_INSERTION_LIMIT: f64 = 0.547;

/// Attempts per disk before random insertion gives up.
pub const ATTEMPTS_PER_DISK: usize = 100_000;

/// Place `N` disks at uniformly random, non-overlapping positions fully inside the container
/// at `t = 0` (centre `(0, A)`), by random sequential insertion with a ChaCha8 generator
/// seeded from `config.seed`. Fails with a message when a disk cannot be placed; random
/// insertion of equal disks jams near a filling fraction of 0.55, so dense systems must
/// start from a snapshot (`--init`).
pub fn random_positions(config: &Config) -> Result<Vec<Vec2>, String> {
    if config.filling_fraction() > RANDOM_INSERTION_LIMIT {
        return Err(format!(
            "filling fraction {:.3} (N = {}, σ = {}, R = {}) is above {RANDOM_INSERTION_LIMIT}, \
             the most random insertion of disks can reach; use fewer disks, a larger container, \
             or start from a denser snapshot with --init",
            config.filling_fraction(),
            config.system.disks,
            config.system.disk_diameter,
            config.system.container_radius
        ));
    }
    let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
    let sigma = config.system.disk_diameter;
    let inner = config.system.container_radius - 0.5 * sigma;
    let centre = config.container().centre(0.0);
    let n = config.system.disks;
    let mut placed: Vec<Vec2> = Vec::with_capacity(n);
    for k in 0..n {
        let mut found = None;
        for _ in 0..ATTEMPTS_PER_DISK {
            // Uniform in the square, kept if inside the circle: uniform in the disk.
            let p = Vec2::new(rng.gen_range(-inner..=inner), rng.gen_range(-inner..=inner));
            if p.norm_squared() > inner * inner {
                continue;
            }
            if placed
                .iter()
                .all(|q| (p - q).norm_squared() >= sigma * sigma)
            {
                found = Some(p);
                break;
            }
        }
        match found {
            Some(p) => placed.push(p),
            None => {
                return Err(format!(
                    "could not place disk {} of {n} without overlap after {ATTEMPTS_PER_DISK} \
                     random attempts (filling fraction {:.3}); random insertion jams near 0.55: \
                     use fewer disks, a larger container, or start from a snapshot with --init",
                    k + 1,
                    config.filling_fraction()
                ))
            }
        }
    }
    Ok(placed.into_iter().map(|p| p + centre).collect())
}

/// Check that disks read from a snapshot lie inside the container at `t = 0` (centre
/// `(0, A)`), where every run starts; names the first disk that does not. (The reader
/// already rejects non-finite coordinates.)
pub fn check_inside_container(config: &Config, positions: &[Vec2]) -> Result<(), String> {
    let centre = config.container().centre(0.0);
    let radius = config.system.container_radius;
    for (i, p) in positions.iter().enumerate() {
        let rho = (p - centre).norm();
        if rho >= radius {
            return Err(format!(
                "disk {} at ({:.4}, {:.4}) lies {:.4} from the container centre (0, A) = ({:.4}, {:.4}) \
                 at t = 0, outside the container of radius {radius}",
                i + 1,
                p.x,
                p.y,
                rho,
                centre.x,
                centre.y
            ));
        }
    }
    Ok(())
}

/// The configured disks at rest at `positions`, in a world with its stepper prepared (the
/// neighbour list built and the initial forces computed), ready to step.
pub fn prepared_at_rest(config: &Config, positions: Vec<Vec2>) -> (World, Stepper) {
    let disks = Disks::at_rest(
        positions,
        config.system.disk_diameter,
        config.system.disk_mass,
    );
    let mut world = config.world(disks);
    let mut stepper = config.stepper();
    stepper.prepare(&mut world);
    (world, stepper)
}
