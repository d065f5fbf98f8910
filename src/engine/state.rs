//! What persists between steps: the disks, their contact history, the clock.

use crate::engine::history::PairHistories;
use crate::Vec2;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Per-disk state, one array per field.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Disks {
    pub position: Vec<Vec2>,
    pub velocity: Vec<Vec2>,
    /// Angular velocity ω (z component).
    pub spin: Vec<f64>,
    /// Orientation angle; integrated for completeness, it enters no force.
    pub angle: Vec<f64>,
    /// Force and torque of the last force evaluation.
    pub force: Vec<Vec2>,
    pub torque: Vec<f64>,
    pub diameter: Vec<f64>,
    pub mass: Vec<f64>,
    /// Shear displacement `ξ_w` of each disk's wall contact (0 when not touching).
    pub wall_shear: Vec<f64>,
}

impl Disks {
    /// Identical disks at rest at the given positions.
    pub fn at_rest(positions: Vec<Vec2>, diameter: f64, mass: f64) -> Disks {
        let n = positions.len();
        Disks {
            position: positions,
            velocity: vec![Vec2::zeros(); n],
            spin: vec![0.0; n],
            angle: vec![0.0; n],
            force: vec![Vec2::zeros(); n],
            torque: vec![0.0; n],
            diameter: vec![diameter; n],
            mass: vec![mass; n],
            wall_shear: vec![0.0; n],
        }
    }

    pub fn len(&self) -> usize {
        self.position.len()
    }

    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }

    /// Moment of inertia of a uniform disk, `I = m σ²/8`.
    #[inline]
    pub fn inertia(&self, i: usize) -> f64 {
        self.mass[i] * self.diameter[i] * self.diameter[i] / 8.0
    }

    /// Translational kinetic energy `Σ m v²/2` (lab frame).
    pub fn kinetic_energy(&self) -> f64 {
        self.velocity
            .iter()
            .zip(&self.mass)
            .map(|(v, m)| 0.5 * m * v.norm_squared())
            .sum()
    }

    /// Rotational kinetic energy `Σ I ω²/2`.
    pub fn rotational_energy(&self) -> f64 {
        (0..self.len())
            .map(|i| 0.5 * self.inertia(i) * self.spin[i] * self.spin[i])
            .sum()
    }
}

/// The circular container and its swirling drive. Its centre moves on a circle without
/// rotating: `x_c = A sin(2πt/P)`, `y_c = A cos(2πt/P)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Container {
    pub radius: f64,
    pub amplitude: f64,
    pub period: f64,
}

impl Container {
    /// Drive cycles `t/P` completed at time `t`: the one place it is computed.
    #[inline]
    pub fn cycles(&self, time: f64) -> f64 {
        time / self.period
    }

    /// The drive's phase `φ = 2π t/P` at time `t`: the one place it is computed, from
    /// [`Container::cycles`].
    #[inline]
    pub fn phase(&self, time: f64) -> f64 {
        2.0 * PI * self.cycles(time)
    }

    /// Centre position at time `t`, `A (sin φ, cos φ)` (sine and cosine from `libm`, for
    /// portable bits).
    pub fn centre(&self, time: f64) -> Vec2 {
        self.motion(time).0
    }

    /// Velocity of the wall and the bottom at time `t`, `dr_c/dt = A ω (cos φ, −sin φ)` with
    /// `ω = 2π/P`.
    pub fn velocity(&self, time: f64) -> Vec2 {
        self.motion(time).1
    }

    /// [`Container::centre`] and [`Container::velocity`] at time `t` from one `sincos`.
    pub fn motion(&self, time: f64) -> (Vec2, Vec2) {
        let omega = 2.0 * PI / self.period;
        let (sin, cos) = libm::sincos(self.phase(time));
        (
            Vec2::new(self.amplitude * sin, self.amplitude * cos),
            Vec2::new(self.amplitude * omega * cos, -self.amplitude * omega * sin),
        )
    }
}

/// Everything that must persist between steps. The stepper's neighbour grid and candidate
/// lists are scratch and can be rebuilt from it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct World {
    pub disks: Disks,
    /// Per-pair history keyed by `(lo, hi)`, sorted.
    pub pairs: PairHistories,
    pub container: Container,
    pub time_step: f64,
    /// Steps taken; the time is `step · dt`, never accumulated.
    pub step: u64,
}

impl World {
    /// The disks in `container` at time zero, with no pair history.
    pub fn new(disks: Disks, container: Container, time_step: f64) -> World {
        World {
            disks,
            pairs: PairHistories::default(),
            container,
            time_step,
            step: 0,
        }
    }

    pub fn time(&self) -> f64 {
        self.step as f64 * self.time_step
    }

    /// `t/P` now.
    pub fn cycles(&self) -> f64 {
        self.container.cycles(self.time())
    }
}

/// The components of a slice of vectors as one slice, `[x0, y0, x1, y1, …]`, so that
/// per-disk loops run over plain numbers and vectorise.
#[inline]
pub fn components(v: &[Vec2]) -> &[f64] {
    const { assert!(std::mem::size_of::<Vec2>() == 2 * std::mem::size_of::<f64>()) };
    const { assert!(std::mem::align_of::<Vec2>() == std::mem::align_of::<f64>()) };
    // SAFETY: `Vec2` is nalgebra's `Vector2<f64>`, a `#[repr(C)]` matrix over a
    // `[[f64; 2]; 1]` array storage: two f64 without padding (size and alignment asserted
    // above), so `n` vectors are `2n` contiguous f64.
    unsafe { std::slice::from_raw_parts(v.as_ptr().cast::<f64>(), 2 * v.len()) }
}

/// [`components`], mutable.
#[inline]
pub fn components_mut(v: &mut [Vec2]) -> &mut [f64] {
    // SAFETY: as in `components`; the borrow of `v` is exclusive for the slice's life.
    unsafe { std::slice::from_raw_parts_mut(v.as_mut_ptr().cast::<f64>(), 2 * v.len()) }
}
