//! Independent references for the validation cases: closed forms from the literature and
//! accurate solutions of the contact ODEs by an adaptive solver (`ode_solvers`' DOP853,
//! rtol 1e-13), never the engine's own stepping.
//!
//! All impacts are written in the overlap `δ(t)` of one contact with effective mass `m`:
//! `m δ'' = −F`, `δ(0) = 0`, `δ'(0) = v`, with the repulsive normal force
//! `F = f(δ) (k δ + γ m δ')`, `f = sqrt(δ/d)` (Hertz) or 1 (linear), the engine's law
//! (`src/engine/contact/normal.rs`) with `δ' = −u_n`.

use crate::config::NormalLaw;
use ode_solvers::{Dop853, OutputType, System, Vector2};
use std::f64::consts::PI;

/// Relative tolerance of every ODE reference.
pub const ODE_RTOL: f64 = 1e-13;

/// One normal contact: the law and its parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NormalContact {
    pub law: NormalLaw,
    /// `k_n`
    pub stiffness: f64,
    /// `γ_n`
    pub damping: f64,
    /// `m_eff` (m/2 for a pair of equal disks, m for a disk on the wall).
    pub effective_mass: f64,
    /// The contact's diameter `d` in `sqrt(δ/d)`.
    pub diameter: f64,
    /// The force is held at zero instead of turning attractive.
    pub clamped: bool,
    /// Capillary attraction `C` acting through the whole contact (0 for dry disks).
    pub attraction: f64,
}

impl NormalContact {
    /// Repulsive force before clamping.
    fn raw_force(&self, overlap: f64, rate: f64) -> f64 {
        if overlap <= 0.0 {
            return 0.0;
        }
        let f = match self.law {
            NormalLaw::Hertz => (overlap / self.diameter).sqrt(),
            NormalLaw::Linear => 1.0,
        };
        f * (self.stiffness * overlap + self.damping * self.effective_mass * rate)
    }

    fn acceleration(&self, overlap: f64, rate: f64) -> f64 {
        let raw = self.raw_force(overlap, rate);
        let force = if self.clamped { raw.max(0.0) } else { raw };
        (self.attraction - force) / self.effective_mass
    }

    /// Where the contact ends: the overlap returns to zero, or (clamped, dry) the force
    /// `k δ + γ m δ'` reaches zero first.
    fn end_of_contact(&self, overlap: f64, rate: f64) -> f64 {
        if self.clamped && self.attraction == 0.0 {
            self.stiffness * overlap + self.damping * self.effective_mass * rate
        } else {
            overlap
        }
    }
}

/// The accurate outcome of one normal impact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImpactReference {
    /// Contact duration (first touch to the end of the force).
    pub duration: f64,
    /// `e = −δ'(t_end)/v` (the separation speed over the impact speed).
    pub restitution: f64,
    /// Largest overlap.
    pub max_overlap: f64,
    /// Separation speed at the end of contact, `−δ'(t_end)`.
    pub separation_speed: f64,
}

struct Rhs<'a> {
    contact: &'a NormalContact,
    event: Option<&'a dyn Fn(f64, f64) -> f64>,
    last: (f64, [f64; 2]),
    hit: Option<(f64, [f64; 2])>,
}

impl System<f64, Vector2<f64>> for Rhs<'_> {
    fn system(&self, _t: f64, y: &Vector2<f64>, dy: &mut Vector2<f64>) {
        dy[0] = y[1];
        dy[1] = self.contact.acceleration(y[0], y[1]);
    }

    fn solout(&mut self, t: f64, y: &Vector2<f64>, _dy: &Vector2<f64>) -> bool {
        let Some(event) = self.event else {
            return false;
        };
        if event(y[0], y[1]) <= 0.0 {
            self.hit = Some((t, [y[0], y[1]]));
            true
        } else {
            self.last = (t, [y[0], y[1]]);
            false
        }
    }
}

fn solver<'a>(
    rhs: Rhs<'a>,
    t0: f64,
    t1: f64,
    y0: [f64; 2],
    scale: f64,
) -> Dop853<f64, Vector2<f64>, Rhs<'a>> {
    let mut s = Dop853::from_param(
        rhs,
        t0,
        t1,
        t1 - t0,
        Vector2::new(y0[0], y0[1]),
        ODE_RTOL,
        1e-15 * scale,
        0.9,
        0.0,
        0.333,
        6.0,
        t1 - t0,
        0.0,
        1_000_000,
        1000,
        OutputType::Sparse,
    );
    s.set_output(OutputType::Sparse);
    s
}

/// Integrate without events from `(t0, y0)` to `t1`.
fn integrate_to(contact: &NormalContact, t0: f64, y0: [f64; 2], t1: f64, scale: f64) -> [f64; 2] {
    if t1 <= t0 {
        return y0;
    }
    let h = t1 - t0;
    if h <= 1e-9 * t0.abs() {
        // Too short for the solver's step control: a second-order Taylor step, whose error
        // (h³ times the jerk) is far below round-off at this h.
        let a = contact.acceleration(y0[0], y0[1]);
        return [y0[0] + h * y0[1] + 0.5 * h * h * a, y0[1] + h * a];
    }
    let rhs = Rhs {
        contact,
        event: None,
        last: (t0, y0),
        hit: None,
    };
    let mut s = solver(rhs, t0, t1, y0, scale);
    s.integrate().expect("the contact ODE integrates");
    let y = s.y_out().last().expect("at least one step");
    [y[0], y[1]]
}

/// Integrate from `(t0, y0)` until `event(δ, δ')` first drops to zero or below; the crossing
/// is then located by bisection, re-integrating from the last point before it, to a few
/// units of round-off in t. Returns the time and state just before the crossing.
fn integrate_until(
    contact: &NormalContact,
    t0: f64,
    y0: [f64; 2],
    t_max: f64,
    scale: f64,
    event: &dyn Fn(f64, f64) -> f64,
) -> Option<(f64, [f64; 2])> {
    let rhs = Rhs {
        contact,
        event: Some(event),
        last: (t0, y0),
        hit: None,
    };
    let mut s = solver(rhs, t0, t_max, y0, scale);
    s.integrate().expect("the contact ODE integrates");
    // The solver owns the system; read the bracket back through a second pass.
    let (x_out, y_out) = (s.x_out().clone(), s.y_out().clone());
    let mut before = (t0, y0);
    let mut after = None;
    for (t, y) in x_out.iter().zip(y_out.iter()) {
        if *t <= t0 {
            continue;
        }
        if event(y[0], y[1]) <= 0.0 {
            after = Some(*t);
            break;
        }
        before = (*t, [y[0], y[1]]);
    }
    let mut tb = after?;
    let (mut ta, mut ya) = before;
    for _ in 0..200 {
        let tm = 0.5 * (ta + tb);
        if tm <= ta || tm >= tb || tb - ta <= 1e-15 * tb.abs() {
            break;
        }
        let ym = integrate_to(contact, ta, ya, tm, scale);
        if event(ym[0], ym[1]) > 0.0 {
            ta = tm;
            ya = ym;
        } else {
            tb = tm;
        }
    }
    Some((ta, ya))
}

/// The accurate solution of one normal impact at speed `v`.
pub fn normal_impact(contact: &NormalContact, v: f64) -> ImpactReference {
    let scale = overlap_scale(contact, v);
    // Generous bound on the contact time: 50 times the undamped estimate.
    let t_max = 50.0 * scale / v.max(1e-300) + 1.0;
    let (t_peak, y_peak) = integrate_until(contact, 0.0, [0.0, v], t_max, scale, &|_, rate| rate)
        .expect("the overlap reaches a maximum");
    let end = |d: f64, r: f64| contact.end_of_contact(d, r);
    let (t_end, y_end) = integrate_until(contact, t_peak, y_peak, t_peak + t_max, scale, &end)
        .expect("the contact ends");
    ImpactReference {
        duration: t_end,
        restitution: -y_end[1] / v,
        max_overlap: y_peak[0],
        separation_speed: -y_end[1],
    }
}

/// A length scale of the overlap, for the solver's absolute tolerance.
fn overlap_scale(contact: &NormalContact, v: f64) -> f64 {
    match contact.law {
        NormalLaw::Hertz => {
            (contact.effective_mass * v * v * contact.diameter.sqrt() / contact.stiffness).powf(0.4)
        }
        NormalLaw::Linear => v * (contact.effective_mass / contact.stiffness).sqrt(),
    }
}

/// Which event ends a linear contact.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LinearEnding {
    /// The overlap returns to zero (the textbook form; the force turns attractive briefly).
    Overlap,
    /// The force vanishes first (clamped force; Schwager & Pöschel 2007).
    Force,
}

/// Closed form of a linear spring–dashpot impact (docs/VALIDATION.md §1):
/// `ω0² = k/m`, `b = γ/2`, `ω² = ω0² − b²`; ending at `δ = 0`: `t_c = π/ω`; ending at
/// `F = 0` the three branches of Schwager & Pöschel (2007); in both `e = exp(−b t_c)`.
/// Returns `(t_c, e)`.
pub fn linear_impact(
    stiffness: f64,
    damping: f64,
    effective_mass: f64,
    ending: LinearEnding,
) -> (f64, f64) {
    let omega0 = (stiffness / effective_mass).sqrt();
    let b = 0.5 * damping;
    let t_c = match ending {
        LinearEnding::Overlap => {
            let omega = (omega0 * omega0 - b * b).sqrt();
            PI / omega
        }
        LinearEnding::Force => {
            if b < omega0 / 2f64.sqrt() {
                let omega = (omega0 * omega0 - b * b).sqrt();
                (PI - (2.0 * b * omega / (omega * omega - b * b)).atan()) / omega
            } else if b < omega0 {
                let omega = (omega0 * omega0 - b * b).sqrt();
                (2.0 * b * omega / (b * b - omega * omega)).atan() / omega
            } else {
                let big = (b * b - omega0 * omega0).sqrt();
                ((b + big) / (b - big)).ln() / big
            }
        }
    };
    (t_c, (-b * t_c).exp())
}

/// Largest overlap of a linear underdamped impact at speed `v`:
/// `δ(t) = (v/ω) e^{−bt} sin ωt`, largest at `tan ωt* = ω/b`.
pub fn linear_max_overlap(stiffness: f64, damping: f64, effective_mass: f64, v: f64) -> f64 {
    let omega0 = (stiffness / effective_mass).sqrt();
    let b = 0.5 * damping;
    let omega = (omega0 * omega0 - b * b).sqrt();
    let t = (omega / b).atan() / omega;
    v / omega * (-b * t).exp() * (omega * t).sin()
}

/// Undamped Hertz impact (Hertz; docs/VALIDATION.md §2) with `K = k/sqrt(d)`:
/// `δ_max = (5 m v²/(4K))^{2/5}` and
/// `t_c = 2 sqrt(π) Γ(7/5)/Γ(9/10) · δ_max/v`. Returns `(t_c, δ_max)`.
pub fn hertz_elastic(stiffness: f64, effective_mass: f64, diameter: f64, v: f64) -> (f64, f64) {
    let big_k = stiffness / diameter.sqrt();
    let max_overlap = (5.0 * effective_mass * v * v / (4.0 * big_k)).powf(0.4);
    let factor = 2.0 * PI.sqrt() * libm::tgamma(1.4) / libm::tgamma(0.9);
    (factor * max_overlap / v, max_overlap)
}

/// The viscoelastic variable `η = β v^{1/5}` with `β = γ m^{3/5} k^{−3/5} d^{−1/5}`
/// (Schwager & Pöschel 2008; docs/VALIDATION.md §3).
pub fn viscoelastic_eta(
    stiffness: f64,
    damping: f64,
    effective_mass: f64,
    diameter: f64,
    v: f64,
) -> f64 {
    damping * effective_mass.powf(0.6) * stiffness.powf(-0.6) * diameter.powf(-0.2) * v.powf(0.2)
}

/// `C1 = Γ(3/5) sqrt(π) / (2^{1/5} 5^{2/5} Γ(21/10))` (Ramírez et al. 1999).
pub fn viscoelastic_c1() -> f64 {
    libm::tgamma(0.6) * PI.sqrt() / (2f64.powf(0.2) * 5f64.powf(0.4) * libm::tgamma(2.1))
}

/// Restitution of the damped Hertz contact from its series in `η^{1/2}`:
/// two terms (Ramírez, Pöschel, Brilliantov & Schwager 1999, `1 − C1 η + C2 η²`,
/// `C2 = 3 C1²/5`) or the longer series of docs/VALIDATION.md §3 (`h_6 = −0.5229`,
/// `h_8 = 0.34`, and for the clamped force `h_5 = 4/15`, `h_7 = −0.461`; the published
/// Schwager–Pöschel values are 0.267 and −0.523).
pub fn viscoelastic_series(eta: f64, clamped: bool, two_terms: bool) -> f64 {
    let c1 = viscoelastic_c1();
    let c2 = 0.6 * c1 * c1;
    let mut e = 1.0 - c1 * eta + c2 * eta * eta;
    if two_terms {
        return e;
    }
    e += -0.5229 * eta.powi(3) + 0.34 * eta.powi(4);
    if clamped {
        e += 4.0 / 15.0 * eta.powf(2.5) - 0.461 * eta.powf(3.5);
    }
    e
}

/// Rigid-body impulse theory of a disk (`I = m r²/2`) hitting a flat wall (docs/VALIDATION.md
/// §4.1, Walton 1993): incoming normal speed `v_n`, tangential velocity `v_t`, spin `ω0`,
/// normal restitution `e_n`, friction `μ`, tangential restitution `β_t` of the contact
/// point. Returns `(v_t', ω', u')` with the slip `u = v_t + ω r`.
pub fn rigid_oblique(
    v_n: f64,
    v_t: f64,
    spin: f64,
    radius: f64,
    e_n: f64,
    mu: f64,
    beta_t: f64,
) -> (f64, f64, f64) {
    let u0 = v_t + spin * radius;
    let impulse_limit = mu * (1.0 + e_n) * v_n;
    if u0.abs() <= 3.0 * impulse_limit / (1.0 + beta_t) {
        (
            v_t - (1.0 + beta_t) * u0 / 3.0,
            spin - 2.0 * (1.0 + beta_t) * u0 / (3.0 * radius),
            -beta_t * u0,
        )
    } else {
        rigid_sliding(v_n, v_t, spin, radius, e_n, mu)
    }
}

/// The gross-sliding branch of impulse theory alone (the contact slides for the whole
/// impact): `v_t' = v_t − s μ(1 + e_n)v_n`, `ω' = ω0 − 2sμ(1 + e_n)v_n/r`, `s = sign u0`.
/// Returns `(v_t', ω', u')`.
pub fn rigid_sliding(
    v_n: f64,
    v_t: f64,
    spin: f64,
    radius: f64,
    e_n: f64,
    mu: f64,
) -> (f64, f64, f64) {
    let u0 = v_t + spin * radius;
    let s = u0.signum();
    let j = mu * (1.0 + e_n) * v_n;
    (v_t - s * j, spin - 2.0 * s * j / radius, u0 - 3.0 * s * j)
}

/// The exact outcome of the synchronized contact (`k_t = k_n/3`, `γ_t = γ_n/3`;
/// docs/VALIDATION.md §4.2): `u'/u0 = max(−e_n, 1 − 3μ(1 + e_n)/tan θ)`, for an impact without
/// spin at incidence `θ` from the normal. Returns `u'/u0`.
pub fn synchronized_slip_ratio(angle: f64, e_n: f64, mu: f64) -> f64 {
    (-e_n).max(1.0 - 3.0 * mu * (1.0 + e_n) / angle.tan())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hertz(m: f64, gamma: f64, clamped: bool) -> NormalContact {
        NormalContact {
            law: NormalLaw::Hertz,
            stiffness: 1e6,
            damping: gamma,
            effective_mass: m,
            diameter: 1.0,
            clamped,
            attraction: 0.0,
        }
    }

    #[test]
    fn ode_reproduces_the_tabulated_viscoelastic_restitution() {
        // docs/VALIDATION.md §3, quoted to 7 decimals: half a unit of the 7th decimal.
        let r = normal_impact(&hertz(0.5, 60.0, false), 1.0);
        assert!((r.restitution - 0.9886093).abs() < 5e-8, "{r:?}");
        let r = normal_impact(&hertz(0.5, 60.0, true), 1.0);
        assert!((r.restitution - 0.9886118).abs() < 5e-8, "{r:?}");
        let r = normal_impact(&hertz(1.0, 60.0, true), 10.0);
        assert!((r.restitution - 0.9729192).abs() < 5e-8, "{r:?}");
    }

    #[test]
    fn ode_reproduces_hertz_closed_form() {
        for v in [1e-3, 1.0, 10.0] {
            let r = normal_impact(&hertz(0.5, 0.0, false), v);
            let (t_c, d_max) = hertz_elastic(1e6, 0.5, 1.0, v);
            assert!((r.duration / t_c - 1.0).abs() < 1e-10, "{v} {r:?} {t_c}");
            assert!((r.max_overlap / d_max - 1.0).abs() < 1e-10);
            assert!((r.restitution - 1.0).abs() < 1e-10);
        }
    }

    #[test]
    fn ode_reproduces_linear_closed_forms() {
        let mut c = hertz(0.5, 60.0, false);
        c.law = NormalLaw::Linear;
        let r = normal_impact(&c, 1.0);
        let (t_c, e) = linear_impact(1e6, 60.0, 0.5, LinearEnding::Overlap);
        assert!((r.duration / t_c - 1.0).abs() < 1e-10);
        assert!((r.restitution - e).abs() < 1e-10);
        c.clamped = true;
        let r = normal_impact(&c, 1.0);
        let (t_c, e) = linear_impact(1e6, 60.0, 0.5, LinearEnding::Force);
        assert!((r.duration / t_c - 1.0).abs() < 1e-10, "{r:?} {t_c}");
        assert!((r.restitution - e).abs() < 1e-10);
        // docs/VALIDATION.md §1 numbers, quoted to 8 digits.
        assert!((e - 0.93635746).abs() < 5e-9);
    }
}
