//! Cases 11 and 12: determinism and the golden swirling runs.

use super::super::CaseReport;
use crate::analysis::order::{fractions, OrderAnalysis};
use crate::config::Config;
use crate::engine::checksum::state_checksum;
use crate::engine::state::Disks;
use crate::protocol::init::random_positions;
use crate::Vec2;
use serde_json::{json, Value};

/// The golden runs: name, configuration, steps.
pub fn golden_runs() -> Vec<(&'static str, Config, u64)> {
    let mut dry = Config::default();
    dry.drive.period = 10.0; // violent: the wall moves at 4.4, so contacts happen at once
    let mut wet = dry.clone();
    wet.capillary.wet = true;
    let mut small = Config::default();
    small.system.disks = 7;
    small.system.container_radius = 2.5;
    small.drive.amplitude = 1.5;
    small.drive.period = 2.0;
    small.capillary.wet = true;
    vec![
        ("dry-250", dry, 4000),
        ("wet-250", wet, 4000),
        ("small-wet-7", small, 20_000),
    ]
}

fn sig12(x: f64) -> String {
    format!("{x:.11e}")
}

/// Run a golden case from its random start and describe the end state for review.
pub fn golden_summary(config: &Config, steps: u64) -> Value {
    let disks = Disks::at_rest(
        random_positions(config).expect("golden runs place"),
        1.0,
        1.0,
    );
    let mut world = config.world(disks);
    let mut stepper = config.stepper();
    stepper.prepare(&mut world);
    for _ in 0..steps {
        stepper.step(&mut world);
    }
    let d = &world.disks;
    let n = d.len();
    let picks = [0, n / 2, n - 1];
    let disks: Vec<Value> = picks
        .iter()
        .map(|&i| {
            json!({
                "disk": i,
                "x": sig12(d.position[i].x), "y": sig12(d.position[i].y),
                "vx": sig12(d.velocity[i].x), "vy": sig12(d.velocity[i].y),
                "spin": sig12(d.spin[i]),
            })
        })
        .collect();
    let f = fractions(&OrderAnalysis::default().analyze(&d.position, &config.order));
    let centre: Vec2 = world.container.centre(world.time());
    json!({
        "steps": world.step,
        "time": sig12(world.time()),
        "container_centre": [sig12(centre.x), sig12(centre.y)],
        "disks": disks,
        "contacts": stepper.stats.contacts,
        "wall_contacts": stepper.stats.wall_contacts,
        "bridges": stepper.stats.bridges,
        "f_hex": format!("{:.6}", f.hexagonal),
        "f_sq": format!("{:.6}", f.square),
        "kinetic_energy": sig12(d.kinetic_energy()),
        "rotational_energy": sig12(d.rotational_energy()),
        "checksum": state_checksum(&world),
    })
}

/// The committed snapshot of a golden run (`tests/acceptance/snapshots/`), as JSON.
pub fn committed_snapshot(name: &str) -> Option<Value> {
    let path = format!(
        "{}/tests/acceptance/snapshots/acceptance__validation_golden__golden_{}.snap",
        env!("CARGO_MANIFEST_DIR"),
        name.replace('-', "_")
    );
    let text = std::fs::read_to_string(path).ok()?;
    // insta: a header between two `---` lines, then the snapshot.
    let body = text.splitn(3, "---").nth(2)?;
    serde_json::from_str(body.trim()).ok()
}

pub fn golden(report: &mut CaseReport) {
    for (name, config, steps) in golden_runs() {
        let summary = golden_summary(&config, steps);
        let committed = committed_snapshot(name);
        report.check_true(
            format!("{name}: state after {steps} steps equals the committed snapshot"),
            committed.as_ref() == Some(&summary),
        );
        report.notes.push(format!(
            "{name}: {steps} steps, checksum {}, contacts {}, bridges {}, f_hex {}",
            summary["checksum"].as_str().unwrap_or("?"),
            summary["contacts"],
            summary["bridges"],
            summary["f_hex"].as_str().unwrap_or("?")
        ));
    }
}

pub fn determinism(report: &mut CaseReport) {
    let (name, config, steps) = golden_runs().remove(1);
    let first = golden_summary(&config, steps)["checksum"].clone();
    let again = golden_summary(&config, steps)["checksum"].clone();
    report.check_true(
        format!("{name}: two runs, one after the other, give the same checksum"),
        first == again,
    );
    let handles: Vec<_> = (0..2)
        .map(|_| {
            let c = config.clone();
            std::thread::spawn(move || golden_summary(&c, steps)["checksum"].clone())
        })
        .collect();
    let parallel: Vec<Value> = handles
        .into_iter()
        .map(|h| h.join().expect("thread"))
        .collect();
    report.check_true(
        format!("{name}: two runs on two threads at once give the same checksum"),
        parallel.iter().all(|c| *c == first),
    );
    let mut thin = config.clone();
    thin.numerics.skin = 0.05;
    let mut thick = config.clone();
    thick.numerics.skin = 0.8;
    report.check_true(
        format!("{name}: Verlet skins 0.05 and 0.8 give the same checksum"),
        golden_summary(&thin, steps)["checksum"] == first
            && golden_summary(&thick, steps)["checksum"] == first,
    );
    report.notes.push(format!(
        "Build profile: this report was generated by a {} build; CI runs the golden tests in both debug and release.",
        if cfg!(debug_assertions) { "debug" } else { "release" }
    ));
}
