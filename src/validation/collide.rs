//! `swirl collide`: one engine impact beside its references: the ODE of the normal law,
//! the closed form where one exists (linear law, undamped Hertz), and for oblique wall
//! impacts the rigid-body impulse theory with Coulomb friction.

use crate::config::{Config, NormalLaw};
use crate::validation::impact::{law_name, run_impact, ImpactSetup, Target};
use crate::validation::reference::{
    hertz_elastic, linear_impact, linear_max_overlap, normal_impact, rigid_oblique, LinearEnding,
};

/// One impact to measure: against the wall or a resting disk, normal speed `speed`, angle of
/// incidence `angle_deg` in [0, 90), initial spin, and the touch's phase within a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CollideRequest {
    pub wall: bool,
    pub speed: f64,
    pub angle_deg: f64,
    pub spin: f64,
    pub phase: f64,
}

/// The measured impact with its references: as JSON (`report`) and as the text table.
#[derive(Debug, Clone)]
pub struct Collision {
    pub report: serde_json::Value,
    pub table: String,
}

macro_rules! table_line {
    ($table:expr, $($arg:tt)*) => {{
        use std::fmt::Write as _;
        writeln!($table, $($arg)*).expect("writing to a String");
    }};
}

/// Run the impact of `request` with `config`'s laws and compare it with its references.
/// A request out of range is an error naming the argument.
pub fn collide(config: &Config, request: &CollideRequest) -> Result<Collision, String> {
    if !(request.speed.is_finite() && request.speed > 0.0) {
        return Err(format!(
            "--speed: must be a finite number > 0, got {}",
            request.speed
        ));
    }
    if !(request.angle_deg.is_finite() && (0.0..90.0).contains(&request.angle_deg)) {
        return Err(format!(
            "--angle: must be in [0, 90) degrees, got {}",
            request.angle_deg
        ));
    }
    if !request.spin.is_finite() {
        return Err(format!("--spin: must be finite, got {}", request.spin));
    }
    if !(0.0..1.0).contains(&request.phase) {
        return Err(format!("--phase: must be in [0, 1), got {}", request.phase));
    }
    let target = if request.wall {
        Target::Wall
    } else {
        Target::Disk
    };
    let mut setup = ImpactSetup::new(config, target, request.speed);
    setup.angle_deg = request.angle_deg;
    setup.spin = request.spin;
    setup.phase = request.phase;
    let out = run_impact(&setup);
    if !out.duration.is_finite() {
        return Err("the contact did not end within 100 time units".into());
    }
    let contact = setup.normal_contact();
    let ode = normal_impact(&contact, request.speed);
    let closed_form = match (contact.law, contact.damping == 0.0) {
        (NormalLaw::Linear, _) => {
            let ending = if contact.clamped {
                LinearEnding::Force
            } else {
                LinearEnding::Overlap
            };
            let (t_c, e) = linear_impact(
                contact.stiffness,
                contact.damping,
                contact.effective_mass,
                ending,
            );
            let d = linear_max_overlap(
                contact.stiffness,
                contact.damping,
                contact.effective_mass,
                request.speed,
            );
            Some((t_c, e, Some(d)))
        }
        (NormalLaw::Hertz, true) => {
            let (t_c, d) = hertz_elastic(
                contact.stiffness,
                contact.effective_mass,
                contact.diameter,
                request.speed,
            );
            Some((t_c, 1.0, Some(d)))
        }
        _ => None,
    };
    let radius = 0.5 * config.system.disk_diameter;
    let v_t = request.speed * request.angle_deg.to_radians().tan();
    let tangential_reference = (request.wall && (v_t != 0.0 || request.spin != 0.0)).then(|| {
        let (v_t_after, spin_after, slip_after) = rigid_oblique(
            request.speed,
            v_t,
            request.spin,
            radius,
            ode.restitution,
            config.wall.friction,
            0.0,
        );
        serde_json::json!({
            "theory": "rigid-body impulse theory with Coulomb friction, beta_t = 0, e_n from the ODE",
            "tangential_velocity_after": v_t_after,
            "spin_after": spin_after,
            "slip_after": slip_after,
        })
    });
    let report = serde_json::json!({
        "law": law_name(contact.law),
        "clamped": contact.clamped,
        "target": if request.wall { "wall" } else { "disk" },
        "speed": request.speed,
        "angle_deg": request.angle_deg,
        "spin": request.spin,
        "time_step": out.time_step,
        "measured": out,
        "reference_ode": {
            "solver": "ode_solvers DOP853, rtol 1e-13",
            "duration": ode.duration,
            "normal_restitution": ode.restitution,
            "max_overlap": ode.max_overlap,
        },
        "reference_closed_form": closed_form.map(|(t_c, e, d)| serde_json::json!({
            "duration": t_c, "normal_restitution": e, "max_overlap": d,
        })),
        "reference_tangential": tangential_reference,
    });
    let mut table = String::new();
    table_line!(
        table,
        "{} impact, {} law{}, v_n = {}, angle {}°, spin {}, dt = {:.4e} ({} steps in contact)",
        if request.wall {
            "disk–wall"
        } else {
            "disk–disk"
        },
        law_name(contact.law),
        if contact.clamped { " (clamped)" } else { "" },
        request.speed,
        request.angle_deg,
        request.spin,
        out.time_step,
        out.contact_steps
    );
    table_line!(
        table,
        "{:<28} {:>16} {:>16} {:>16}",
        "quantity",
        "engine",
        "ODE",
        "closed form"
    );
    let cf = |k: usize| -> String {
        match closed_form {
            Some((t, e, d)) => match k {
                0 => format!("{t:.9e}"),
                1 => format!("{e:.9}"),
                _ => d.map_or("-".into(), |d| format!("{d:.9e}")),
            },
            None => "-".into(),
        }
    };
    table_line!(
        table,
        "{:<28} {:>16.9e} {:>16.9e} {:>16}",
        "contact duration",
        out.duration,
        ode.duration,
        cf(0)
    );
    table_line!(
        table,
        "{:<28} {:>16.9} {:>16.9} {:>16}",
        "normal restitution e_n",
        out.normal_restitution,
        ode.restitution,
        cf(1)
    );
    table_line!(
        table,
        "{:<28} {:>16.9e} {:>16.9e} {:>16}",
        "largest overlap",
        out.max_overlap,
        ode.max_overlap,
        cf(2)
    );
    if let Some(t) = &tangential_reference {
        let v_ref = t["tangential_velocity_after"].as_f64().unwrap_or(f64::NAN);
        table_line!(
            table,
            "{:<28} {:>16.9} {:>16} {:>16.9}",
            "tangential velocity after",
            out.tangential_velocity_after,
            "-",
            v_ref
        );
        if let Some(e_t) = out.tangential_restitution {
            table_line!(
                table,
                "{:<28} {:>16.9} {:>16} {:>16.9}",
                "tangential restitution e_t",
                e_t,
                "-",
                v_ref / v_t
            );
        }
        table_line!(
            table,
            "{:<28} {:>16.9} {:>16} {:>16.9}",
            "rebound spin",
            out.spin_after,
            "-",
            t["spin_after"].as_f64().unwrap_or(f64::NAN)
        );
        table_line!(
            table,
            "{:<28} {:>16.9} {:>16} {:>16.9}",
            "contact-point slip after",
            out.slip_after,
            "-",
            t["slip_after"].as_f64().unwrap_or(f64::NAN)
        );
        table_line!(table, "(tangential closed form: rigid-body impulse theory with β_t = 0; the compliant DEM contact rebounds tangentially, β_t ≈ 0.89, see reports/validation)");
    } else {
        table_line!(table, "{:<28} {:>16.9}", "rebound spin", out.spin_after);
    }
    table_line!(
        table,
        "{:<28} {:>16.9e} -> {:.9e}",
        "kinetic energy",
        out.energy_before,
        out.energy_after
    );
    Ok(Collision { report, table })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn request() -> CollideRequest {
        CollideRequest {
            wall: true,
            speed: 1.0,
            angle_deg: 0.0,
            spin: 0.0,
            phase: 0.0,
        }
    }

    #[test]
    fn requests_out_of_range_name_their_argument() {
        let c = Config::default();
        for (bad, name) in [
            (
                CollideRequest {
                    speed: -1.0,
                    ..request()
                },
                "--speed",
            ),
            (
                CollideRequest {
                    angle_deg: 90.0,
                    ..request()
                },
                "--angle",
            ),
            (
                CollideRequest {
                    spin: f64::NAN,
                    ..request()
                },
                "--spin",
            ),
            (
                CollideRequest {
                    phase: 1.0,
                    ..request()
                },
                "--phase",
            ),
        ] {
            let err = collide(&c, &bad).unwrap_err();
            assert!(err.starts_with(name), "{err}");
        }
    }

    #[test]
    fn an_oblique_wall_impact_reports_the_impulse_theory_beside_the_ode() {
        let c = Config::default();
        let r = CollideRequest {
            angle_deg: 30.0,
            ..request()
        };
        let out = collide(&c, &r).unwrap();
        assert!(out.report["reference_tangential"].is_object());
        let e = out.report["measured"]["normal_restitution"]
            .as_f64()
            .unwrap();
        let ode = out.report["reference_ode"]["normal_restitution"]
            .as_f64()
            .unwrap();
        // Case 04's bound on e_n for a wall impact resolved by at least 50 steps (this one
        // has 289): the velocity-Verlet error of e, 2e-4.
        assert!((e - ode).abs() < 2e-4, "engine {e}, ODE {ode}");
        assert!(out.table.contains("tangential restitution e_t"));
    }
}
