//! Case 15: normal modes of the pressed seven-disk flower. The linearised assembly of
//! `validation::modes` against the engine's forces, its eigenmodes against the engine's
//! oscillations, and the modes' energies along a run.

use super::super::modes::{
    coordinate_masses, displaced, engine_forces, linear_contacts, normal_modes, pressed_flower,
    stiffness_matrix, trajectory, LinearContact,
};
use super::super::{CaseReport, Figure, Series};
use crate::config::Config;
use crate::engine::state::World;
use faer::linalg::solvers::SolveLstsq;
use faer::Mat;

/// The pair overlap of the flower, a fraction of σ.
const PAIR_OVERLAP: f64 = 0.01;
/// The largest change of any overlap, and the largest shear, in the runs: a fraction of
/// the contact's overlap.
const STRAIN: f64 = 1e-3;
/// Central-difference step, a fraction of σ.
const STEP: f64 = 1e-6;
/// Periods of a mode in its run.
const PERIODS: f64 = 40.0;

/// The flower, its contacts, its coordinates' masses and its modes.
struct Flower {
    config: Config,
    world: World,
    contacts: Vec<LinearContact>,
    masses: Vec<f64>,
    stiffness: Mat<f64>,
    eigenvalues: Vec<f64>,
    eigenvectors: Mat<f64>,
}

fn flower(frictionless: bool) -> Flower {
    let mut base = Config::default();
    if frictionless {
        base.particle.tangential_stiffness_ratio = 0.0;
        base.wall.tangential_stiffness_ratio = 0.0;
    }
    let (config, world) = pressed_flower(&base, PAIR_OVERLAP * base.system.disk_diameter);
    let contacts = linear_contacts(&world, &config);
    let masses = coordinate_masses(&world.disks);
    let stiffness = stiffness_matrix(&contacts, masses.len(), true);
    let (eigenvalues, eigenvectors) = normal_modes(&stiffness, &masses);
    Flower {
        config,
        world,
        contacts,
        masses,
        stiffness,
        eigenvalues,
        eigenvectors,
    }
}

impl Flower {
    /// Displacement `u = M^(−1/2) e_k` of mode `k`.
    fn mode_shape(&self, k: usize) -> Vec<f64> {
        (0..self.masses.len())
            .map(|a| self.eigenvectors[(a, k)] / self.masses[a].sqrt())
            .collect()
    }

    /// `e_kᵀ M^(1/2) u`
    fn project(&self, k: usize, u: &[f64]) -> f64 {
        u.iter()
            .enumerate()
            .map(|(a, x)| self.eigenvectors[(a, k)] * self.masses[a].sqrt() * x)
            .sum()
    }

    /// The largest `|Δδ|/δ` or `|ξ|/δ` over the contacts under `u` (a mode of spins and
    /// sideways motion alone changes no overlap).
    fn strain(&self, u: &[f64]) -> f64 {
        self.contacts
            .iter()
            .map(|c| c.overlap_change(u).abs().max(c.shear(u).abs()) / c.overlap)
            .fold(0.0, f64::max)
    }

    /// `u` scaled so that its largest strain is [`STRAIN`].
    fn at_strain(&self, u: &[f64]) -> Vec<f64> {
        let s = STRAIN / self.strain(u);
        u.iter().map(|x| x * s).collect()
    }

    fn largest_stiffness(&self, k: &Mat<f64>) -> f64 {
        let n = self.masses.len();
        (0..n)
            .flat_map(|a| (0..n).map(move |b| (a, b)))
            .map(|(a, b)| k[(a, b)].abs())
            .fold(0.0, f64::max)
    }

    fn time_step(&self) -> f64 {
        self.world.time_step
    }
}

/// `ω` of a sampled oscillation from `q(n+s) + q(n−s) = 2 cos(ω s dt) q(n)`, fitted by least
/// squares (faer QR) over the whole record.
fn fitted_frequency(q: &[f64], stride: usize, dt: f64) -> f64 {
    let rows: Vec<usize> = (stride..q.len() - stride).collect();
    let design = Mat::from_fn(rows.len(), 1, |r, _| 2.0 * q[rows[r]]);
    let rhs = Mat::from_fn(rows.len(), 1, |r, _| {
        q[rows[r] + stride] + q[rows[r] - stride]
    });
    let cosine = design.qr().solve_lstsq(&rhs)[(0, 0)];
    cosine.clamp(-1.0, 1.0).acos() / (stride as f64 * dt)
}

pub fn run(report: &mut CaseReport) {
    let f = flower(false);
    let n = f.masses.len();
    let pair_force = f
        .contacts
        .iter()
        .find(|c| c.disks.1.is_some())
        .map_or(f64::NAN, |c| c.normal_force);
    report.notes.push(format!(
        "The flower: {} contacts ({} pairs, {} at the wall), pair overlap {PAIR_OVERLAP}σ, \
         pair force {pair_force:.4}, wall overlap {:.6}σ, dt = {:.4e}.",
        f.contacts.len(),
        f.contacts.iter().filter(|c| c.disks.1.is_some()).count(),
        f.contacts.iter().filter(|c| c.disks.1.is_none()).count(),
        f.contacts
            .iter()
            .find(|c| c.disks.1.is_none())
            .map_or(f64::NAN, |c| c.overlap),
        f.time_step()
    ));

    // (a) The static state and the assembly against the engine's forces.
    let zero = vec![0.0; n];
    let rest = engine_forces(&displaced(&f.world, &f.contacts, &zero), &f.config);
    let residual = rest.iter().map(|x| x.abs()).fold(0.0, f64::max) / pair_force;
    report.check(
        "largest residual force at the static state / F_p",
        0.0,
        residual,
        "equilibrium",
    );
    let h = STEP * f.config.system.disk_diameter;
    let mut differences = Mat::<f64>::zeros(n, n);
    for b in 0..n {
        let mut plus = zero.clone();
        plus[b] = h;
        let mut minus = zero.clone();
        minus[b] = -h;
        let fp = engine_forces(&displaced(&f.world, &f.contacts, &plus), &f.config);
        let fm = engine_forces(&displaced(&f.world, &f.contacts, &minus), &f.config);
        for a in 0..n {
            differences[(a, b)] = -(fp[a] - fm[a]) / (2.0 * h);
        }
    }
    let scale = f.largest_stiffness(&f.stiffness);
    let gap = |k: &Mat<f64>| {
        (0..n)
            .flat_map(|a| (0..n).map(move |b| (a, b)))
            .map(|(a, b)| (k[(a, b)] - differences[(a, b)]).abs())
            .fold(0.0, f64::max)
            / scale
    };
    report.check(
        "max |−∂F/∂u (engine, central differences) − K| / max |K|",
        0.0,
        gap(&f.stiffness),
        "assembly",
    );
    let without = stiffness_matrix(&f.contacts, n, false);
    let assembly_tolerance = report.spec.tolerance("assembly").value;
    report.check(
        "without the prestress terms K misses the engine by more than the assembly tolerance",
        assembly_tolerance,
        gap(&without),
        "prestress_matters",
    );

    // (b) Zero modes: none with friction; the spins and the rigid rotation without.
    let zero_tolerance = report.spec.tolerance("zero_eigenvalue").value;
    let largest = *f.eigenvalues.last().unwrap();
    let zeros = |values: &[f64]| {
        values
            .iter()
            .filter(|l| l.abs() <= zero_tolerance * values[values.len() - 1])
            .count()
    };
    report.check_true(
        format!(
            "frictional flower: no zero eigenvalue, all positive (found {}; the smallest is \
             {:.3e} λ_max)",
            zeros(&f.eigenvalues),
            f.eigenvalues[0] / largest
        ),
        zeros(&f.eigenvalues) == 0 && f.eigenvalues[0] > 0.0,
    );
    let free = flower(true);
    let free_largest = *free.eigenvalues.last().unwrap();
    let free_zeros = zeros(&free.eigenvalues);
    report.check_true(
        format!(
            "frictionless flower: 8 zero eigenvalues, the 7 spins and the rigid rotation \
             (found {free_zeros}; the next is {:.3e} λ_max)",
            free.eigenvalues[free_zeros.min(n - 1)] / free_largest
        ),
        free_zeros == 8,
    );
    let rotation: Vec<f64> = (0..7)
        .flat_map(|i| {
            let p = free.world.disks.position[i];
            [-p.y, p.x, 1.0]
        })
        .collect();
    let k_rot: Vec<f64> = (0..n)
        .map(|a| (0..n).map(|b| free.stiffness[(a, b)] * rotation[b]).sum())
        .collect();
    let quotient = rotation.iter().zip(&k_rot).map(|(x, y)| x * y).sum::<f64>()
        / rotation
            .iter()
            .zip(&free.masses)
            .map(|(x, m)| m * x * x)
            .sum::<f64>();
    report.check(
        "frictionless flower: Rayleigh quotient of the rigid rotation / λ_max",
        0.0,
        quotient / free_largest,
        "zero_eigenvalue",
    );

    // (c) Every mode alone in the engine.
    let dt = f.time_step();
    let integrator = largest * dt * dt / 24.0;
    report.check(
        "integrator frequency error of the stiffest mode, λ_max dt²/24, below the frequency \
         tolerance minus the nonlinear one",
        report.spec.tolerance("frequency").value
            - report.spec.tolerance("frequency_nonlinear").value,
        integrator,
        "integrator_bound",
    );
    let mut measured_points = Vec::new();
    let mut theory_points = Vec::new();
    let mut without_shift: f64 = 0.0;
    let (without_values, _) = normal_modes(&without, &f.masses);
    for (k, (&lambda, &lambda_without)) in f.eigenvalues.iter().zip(&without_values).enumerate() {
        let omega = lambda.sqrt();
        let verlet = 2.0 / dt * (omega * dt / 2.0).asin();
        let u0 = f.at_strain(&f.mode_shape(k));
        let period_steps = 2.0 * std::f64::consts::PI / (verlet * dt);
        let steps = (PERIODS * period_steps).ceil() as usize;
        let (us, _) = trajectory(
            &displaced(&f.world, &f.contacts, &u0),
            &f.world,
            &f.config,
            steps,
        );
        let q: Vec<f64> = us.iter().map(|u| f.project(k, u)).collect();
        let stride = ((period_steps / 8.0).round() as usize).max(1);
        let measured = fitted_frequency(&q, stride, dt);
        report.check(
            format!("mode {k}: ω measured against Verlet's ω_V = (2/dt) asin(√λ dt/2)"),
            verlet,
            measured,
            "frequency_nonlinear",
        );
        report.check(
            format!("mode {k}: ω measured against √λ"),
            omega,
            measured,
            "frequency",
        );
        without_shift = without_shift.max((lambda_without.sqrt() / omega - 1.0).abs());
        theory_points.push((k as f64, omega));
        measured_points.push((k as f64, measured));
    }
    report.check(
        "largest shift of √λ when the prestress terms are left out, against the frequency \
         tolerance",
        report.spec.tolerance("frequency").value,
        without_shift,
        "prestress_matters",
    );
    report.figures.push(Figure {
        file: "normal-modes.svg".into(),
        title: "Pressed seven-disk flower: mode frequencies, linear theory and the engine".into(),
        x_label: "mode (ascending λ)".into(),
        y_label: "ω".into(),
        log_x: false,
        log_y: false,
        series: vec![
            Series {
                label: "√λ of D = M^(−1/2) K M^(−1/2) (faer)".into(),
                points: theory_points,
                line: true,
            },
            Series {
                label: "engine: frequency of the mode's projection".into(),
                points: measured_points,
                line: false,
            },
        ],
    });

    // (d) Three modes at once, equal energies: the shares stay, nothing leaks.
    let excited = [0, n / 2, n - 1];
    let mut u0 = vec![0.0; n];
    for &k in &excited {
        // Equal energies ½ λ c²: amplitudes c ∝ 1/√λ.
        let c = 1.0 / f.eigenvalues[k].sqrt();
        for (a, x) in f.mode_shape(k).iter().enumerate() {
            u0[a] += c * x;
        }
    }
    let u0 = f.at_strain(&u0);
    let slowest = f.eigenvalues[excited[0]].sqrt();
    let steps = (PERIODS * 2.0 * std::f64::consts::PI / (slowest * dt)).ceil() as usize;
    let (us, vs) = trajectory(
        &displaced(&f.world, &f.contacts, &u0),
        &f.world,
        &f.config,
        steps,
    );
    let energy = |k: usize, u: &[f64], v: &[f64]| {
        let l = f.eigenvalues[k];
        let (q, p) = (f.project(k, u), f.project(k, v));
        0.5 * (p * p + l * (1.0 - l * dt * dt / 4.0) * q * q)
    };
    let start: Vec<f64> = (0..n).map(|k| energy(k, &us[0], &vs[0])).collect();
    let total: f64 = start.iter().sum();
    let (mut change, mut leak): (f64, f64) = (0.0, 0.0);
    for (u, v) in us.iter().zip(&vs) {
        for &k in &excited {
            change = change.max((energy(k, u, v) / start[k] - 1.0).abs());
        }
        let others: f64 = (0..n)
            .filter(|k| !excited.contains(k))
            .map(|k| energy(k, u, v))
            .sum();
        leak = leak.max(others / total);
    }
    report.check(
        "three modes at equal energy: largest relative change of an excited mode's energy",
        0.0,
        change,
        "mode_energy",
    );
    report.check(
        "three modes at equal energy: largest energy of the other 18 modes / total",
        0.0,
        leak,
        "mode_leak",
    );
}
