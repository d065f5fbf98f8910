//! Case 14: the alternative reading of the Hertz factor, `sqrt(δ R_eff)`, against Hertz's
//! closed form and the contact ODE, for a pair and at the wall.

use super::super::impact::{run_impact, ImpactSetup, Target};
use super::super::reference::{hertz_elastic, normal_impact};
use super::super::CaseReport;
use crate::config::Config;
use crate::engine::contact::HertzScale;

const SPEEDS: [f64; 4] = [0.01, 0.1, 1.0, 3.0];

fn config(scale: HertzScale, damped: bool) -> Config {
    let mut c = Config::default();
    c.contact.hertz_scale = scale;
    if !damped {
        c.particle.normal_damping = 0.0;
        c.wall.normal_damping = 0.0;
    }
    c
}

pub fn run(report: &mut CaseReport) {
    for target in [Target::Disk, Target::Wall] {
        let name = match target {
            Target::Disk => "pair",
            Target::Wall => "wall",
        };
        let sigma = Config::default().system.disk_diameter;
        // R_eff written out here, independently of the engine's geometry builders.
        let r_eff = match target {
            Target::Disk => 0.25 * sigma,
            Target::Wall => 0.5 * sigma,
        };
        for v in SPEEDS {
            // Undamped: Hertz with K = k_n sqrt(R_eff), i.e. the closed form's d = 1/R_eff.
            let setup = ImpactSetup::new(&config(HertzScale::EffectiveRadius, false), target, v);
            let stiffness = match target {
                Target::Disk => setup.config.particle.normal_stiffness,
                Target::Wall => setup.config.wall.normal_stiffness,
            };
            let (duration, max_overlap) =
                hertz_elastic(stiffness, setup.effective_mass(), 1.0 / r_eff, v);
            let out = run_impact(&setup);
            report.check(
                format!("undamped t_c, sqrt(δ R_eff), {name}, v = {v}"),
                duration,
                out.duration,
                "duration",
            );
            report.check(
                format!("undamped δ_max, sqrt(δ R_eff), {name}, v = {v}"),
                max_overlap,
                out.max_overlap,
                "overlap",
            );

            // The paper's damping: the ODE with the same factor.
            let setup = ImpactSetup::new(&config(HertzScale::EffectiveRadius, true), target, v);
            let reference = normal_impact(&setup.normal_contact(), v);
            let out = run_impact(&setup);
            report.check(
                format!("damped e_n, sqrt(δ R_eff), {name}, v = {v}"),
                reference.restitution,
                out.normal_restitution,
                "restitution",
            );
            report.check(
                format!("damped t_c, sqrt(δ R_eff), {name}, v = {v}"),
                reference.duration,
                out.duration,
                "duration",
            );
            // The paper's reading at the same speed: the engine tells the readings apart.
            let paper = run_impact(&ImpactSetup::new(
                &config(HertzScale::Diameter, true),
                target,
                v,
            ));
            report.check(
                format!("|e_n(sqrt(δ R_eff)) − e_n(sqrt(δ/d))| resolved, {name}, v = {v}"),
                2e-4,
                (out.normal_restitution - paper.normal_restitution).abs(),
                "readings_resolved",
            );
            // Undamped, the durations scale as K^(−2/5): K changes by sqrt(R_eff d).
            let paper_elastic = run_impact(&ImpactSetup::new(
                &config(HertzScale::Diameter, false),
                target,
                v,
            ));
            let elastic = run_impact(&ImpactSetup::new(
                &config(HertzScale::EffectiveRadius, false),
                target,
                v,
            ));
            report.check(
                format!("undamped t_c(sqrt(δ R_eff)) / t_c(sqrt(δ/d)), {name}, v = {v}"),
                (r_eff * sigma).powf(-0.2),
                elastic.duration / paper_elastic.duration,
                "duration_ratio",
            );
        }
    }
}
