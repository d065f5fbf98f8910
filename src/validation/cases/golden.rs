//! Cases 11 and 12: determinism and the golden swirling runs.

use super::super::CaseReport;
use crate::analysis::order::{fractions, OrderAnalysis};
use crate::config::Config;
use crate::engine::checksum::state_checksum;
use crate::engine::state::{Disks, World};
use crate::engine::stats::StepEvents;
use crate::protocol::health::elastic_energy;
use crate::protocol::init::random_positions;
use crate::Vec2;
use serde_json::{json, Value};

/// Where a golden run starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GoldenStart {
    /// The configuration's random placement, at rest.
    Random,
    /// A state the paper-fidelity runs reached (an extended XYZ file in `tests/data/golden/`,
    /// positions, velocities and spins to 12 digits, taken at a whole cycle so that the
    /// container stands where it does at step 0). Tangential springs start at rest.
    Snapshot(&'static str),
}

/// One golden run: what it exercises, its configuration, its length and its start.
#[derive(Debug, Clone)]
pub struct GoldenRun {
    pub name: &'static str,
    pub exercises: &'static str,
    pub config: Config,
    pub steps: u64,
    pub start: GoldenStart,
}

const DRY_CLUSTER: &str = include_str!("../../../tests/data/golden/dry-cluster.xyz");
const WET_CLUSTER: &str = include_str!("../../../tests/data/golden/wet-cluster.xyz");

/// The golden runs.
pub fn golden_runs() -> Vec<GoldenRun> {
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
    let mut dry_cluster = Config::default();
    dry_cluster.drive.amplitude = 6.0;
    dry_cluster.drive.period = 100.0;
    dry_cluster.bottom.damping = 0.1;
    let mut wet_cluster = Config::default();
    wet_cluster.drive.amplitude = 9.5;
    wet_cluster.drive.period = 55.0;
    wet_cluster.bottom.damping = 0.1;
    wet_cluster.capillary.wet = true;
    let mut shaken = wet_cluster.clone();
    shaken.drive.period = 10.0;
    vec![
        GoldenRun {
            name: "dry-250",
            exercises: "the random start under a violent drive: first impacts, the wall",
            config: dry,
            steps: 4000,
            start: GoldenStart::Random,
        },
        GoldenRun {
            name: "wet-250",
            exercises: "the same with bridges",
            config: wet,
            steps: 4000,
            start: GoldenStart::Random,
        },
        GoldenRun {
            name: "small-wet-7",
            exercises: "seven wet disks in a small container for 20 000 steps",
            config: small,
            steps: 20_000,
            start: GoldenStart::Random,
        },
        GoldenRun {
            name: "dry-cluster",
            exercises: "the formed dry cluster of A = 6, P = 100 (paper fidelity, seed 1, cycle \
                        100) under its drive: lasting contacts, sliding, the wall, the drag",
            config: dry_cluster,
            steps: 8000,
            start: GoldenStart::Snapshot(DRY_CLUSTER),
        },
        GoldenRun {
            name: "wet-cluster",
            exercises: "the formed wet cluster of A = 9.5, P = 55 (paper fidelity, seed 1, \
                        cycle 100) under its drive: bridges holding, forming and rupturing",
            config: wet_cluster,
            steps: 8000,
            start: GoldenStart::Snapshot(WET_CLUSTER),
        },
        GoldenRun {
            name: "wet-cluster-shaken",
            exercises: "the same cluster with the drive suddenly at P = 10: the wall slams into \
                        it, contacts slide, bridges rupture",
            config: shaken,
            steps: 8000,
            start: GoldenStart::Snapshot(WET_CLUSTER),
        },
    ]
}

fn sig12(x: f64) -> String {
    format!("{x:.11e}")
}

/// A disk's state to 12 digits, with its partners at the end.
fn disk_state(world: &World, i: usize, contacts: &[usize], bridges: &[usize]) -> Value {
    let d = &world.disks;
    json!({
        "disk": i,
        "x": sig12(d.position[i].x), "y": sig12(d.position[i].y),
        "vx": sig12(d.velocity[i].x), "vy": sig12(d.velocity[i].y),
        "spin": sig12(d.spin[i]),
        "pair_contacts": contacts[i],
        "bridges": bridges[i],
        "wall_shear": sig12(d.wall_shear[i]),
    })
}

/// Run `run` under `config` (its own, or a changed one) and describe the end state for
/// review: step statistics summed over the run, energies, three disks by index and three
/// disks in contact (the one with most pair contacts, the first at the wall, the first
/// with most bridges), every number to 12 digits, and the state checksum.
pub fn golden_summary(run: &GoldenRun, config: &Config) -> Value {
    let (positions, velocities, spins) = match run.start {
        GoldenStart::Random => (
            random_positions(config).expect("golden runs place"),
            None,
            None,
        ),
        GoldenStart::Snapshot(text) => {
            let s = crate::io::xyz::read_frame(text).expect("the golden start reads");
            (s.positions, s.velocities, s.spins)
        }
    };
    let mut disks = Disks::at_rest(positions, 1.0, 1.0);
    if let Some(v) = velocities {
        disks.velocity = v;
    }
    if let Some(w) = spins {
        disks.spin = w;
    }
    let mut world = config.world(disks);
    let mut stepper = config.stepper();
    stepper.prepare(&mut world);
    let mut events = StepEvents::default();
    let (mut sliding, mut wall_contacts, mut wall_sliding) = (0u64, 0u64, 0u64);
    for _ in 0..run.steps {
        stepper.step(&mut world);
        let s = &stepper.stats;
        events.add(s);
        sliding += s.sliding as u64;
        wall_contacts += s.wall_contacts as u64;
        wall_sliding += s.wall_sliding as u64;
    }
    let d = &world.disks;
    let n = d.len();
    let centre: Vec2 = world.container.centre(world.time());
    let (mut contacts, mut bridges) = (vec![0usize; n], vec![0usize; n]);
    let pair = config.pair_model().spring_dashpot;
    let wall = config.wall_model().spring_dashpot;
    let mut elastic = 0.0;
    for e in &world.pairs.entries {
        let (i, j) = (e.lo as usize, e.hi as usize);
        let contact = 0.5 * (d.diameter[i] + d.diameter[j]);
        let overlap = contact - (d.position[i] - d.position[j]).norm();
        if overlap > 0.0 {
            contacts[i] += 1;
            contacts[j] += 1;
            let r_eff = 0.25 * d.diameter[i] * d.diameter[j] / contact;
            elastic += elastic_energy(&pair, overlap, contact, r_eff);
        }
        if e.history.bridge {
            bridges[i] += 1;
            bridges[j] += 1;
        }
    }
    let mut at_wall = None;
    for i in 0..n {
        let overlap =
            (d.position[i] - centre).norm() + 0.5 * d.diameter[i] - world.container.radius;
        if overlap > 0.0 {
            elastic += elastic_energy(&wall, overlap, d.diameter[i], 0.5 * d.diameter[i]);
            at_wall.get_or_insert(i);
        }
    }
    let most = |count: &[usize]| {
        (0..n)
            .filter(|&i| count[i] > 0)
            .fold(None, |best: Option<usize>, i| match best {
                Some(b) if count[b] >= count[i] => Some(b),
                _ => Some(i),
            })
    };
    let in_contact: Vec<Value> = [
        ("most pair contacts", most(&contacts)),
        ("first at the wall", at_wall),
        ("most bridges", most(&bridges)),
    ]
    .iter()
    .filter_map(|(why, i)| {
        i.map(|i| {
            let mut v = disk_state(&world, i, &contacts, &bridges);
            v["picked_as"] = json!(why);
            v
        })
    })
    .collect();
    let by_index: Vec<Value> = [0, n / 2, n - 1]
        .iter()
        .map(|&i| disk_state(&world, i, &contacts, &bridges))
        .collect();
    let f = fractions(&OrderAnalysis::default().analyze(&d.position, &config.order));
    json!({
        "steps": world.step,
        "time": sig12(world.time()),
        "container_centre": [sig12(centre.x), sig12(centre.y)],
        "at_the_end": {
            "contacts": stepper.stats.contacts,
            "sliding": stepper.stats.sliding,
            "wall_contacts": stepper.stats.wall_contacts,
            "wall_sliding": stepper.stats.wall_sliding,
            "bridges": stepper.stats.bridges,
        },
        "over_the_run": {
            "contacts_made": events.contacts_made,
            "contacts_broken": events.contacts_broken,
            "bridges_formed": events.bridges_formed,
            "bridges_ruptured": events.bridges_ruptured,
            "sliding_contact_steps": sliding,
            "wall_contact_steps": wall_contacts,
            "wall_sliding_steps": wall_sliding,
        },
        "energies": {
            "kinetic": sig12(d.kinetic_energy()),
            "rotational": sig12(d.rotational_energy()),
            "elastic_normal": sig12(elastic),
        },
        "disks_in_contact": in_contact,
        "disks_by_index": by_index,
        "f_hex": format!("{:.6}", f.hexagonal),
        "f_sq": format!("{:.6}", f.square),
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
    for run in golden_runs() {
        let summary = golden_summary(&run, &run.config);
        let committed = committed_snapshot(run.name);
        report.check_true(
            format!(
                "{}: state after {} steps equals the committed snapshot",
                run.name, run.steps
            ),
            committed.as_ref() == Some(&summary),
        );
        report.notes.push(format!(
            "{} ({}): {} steps, checksum {}, at the end {}, over the run {}",
            run.name,
            run.exercises,
            run.steps,
            summary["checksum"].as_str().unwrap_or("?"),
            summary["at_the_end"],
            summary["over_the_run"]
        ));
    }
    golden_mutations(report);
}

/// The parameters whose change of 1e-4 relative some golden must catch, as `--set` keys.
pub const MUTATED: [(&str, &str); 6] = [
    ("k_n", "particle.normal_stiffness"),
    ("μ", "particle.friction"),
    ("γ_n", "particle.normal_damping"),
    ("C", "capillary.strength"),
    ("r_crit", "capillary.rupture_distance"),
    ("γ_b", "bottom.damping"),
];

/// `config` with the parameter `key` of [`MUTATED`] multiplied by `1 + 1e-4`, and the time
/// step held at `config`'s (`t_c`, and so the default `dt`, depends on `k_n` and `γ_n`): a
/// change must be caught through its law, not through the time step.
pub fn mutated(config: &Config, key: &str) -> Config {
    let mut c = config.clone();
    c.numerics.time_step = Some(config.time_step());
    let x = match key {
        "particle.normal_stiffness" => &mut c.particle.normal_stiffness,
        "particle.friction" => &mut c.particle.friction,
        "particle.normal_damping" => &mut c.particle.normal_damping,
        "capillary.strength" => &mut c.capillary.strength,
        "capillary.rupture_distance" => &mut c.capillary.rupture_distance,
        "bottom.damping" => &mut c.bottom.damping,
        _ => panic!("not a mutated parameter: {key}"),
    };
    *x *= 1.0 + 1e-4;
    c
}

/// The dotted paths of the leaves where two summaries differ.
pub fn differing_fields(a: &Value, b: &Value, path: &str, out: &mut Vec<String>) {
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            for (k, v) in x {
                let p = if path.is_empty() {
                    k.clone()
                } else {
                    format!("{path}.{k}")
                };
                differing_fields(v, y.get(k).unwrap_or(&Value::Null), &p, out);
            }
        }
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => {
            for (k, (v, w)) in x.iter().zip(y).enumerate() {
                differing_fields(v, w, &format!("{path}[{k}]"), out);
            }
        }
        _ if a != b => out.push(path.to_string()),
        _ => {}
    }
}

/// Plant each change of [`MUTATED`] in every golden run and record which goldens and fields
/// it moves; each must move at least one golden.
pub fn golden_mutations(report: &mut CaseReport) {
    let runs = golden_runs();
    // What a planted change is judged against: the committed snapshot, as the golden tests
    // would judge it (a golden without one counts as moved by nothing).
    let committed: Vec<Value> = runs
        .iter()
        .map(|r| committed_snapshot(r.name).unwrap_or(Value::Null))
        .collect();
    for (symbol, key) in MUTATED {
        let mut caught = Vec::new();
        for (run, base) in runs.iter().zip(&committed) {
            if base.is_null() {
                continue;
            }
            let summary = golden_summary(run, &mutated(&run.config, key));
            let mut fields = Vec::new();
            differing_fields(base, &summary, "", &mut fields);
            if !fields.is_empty() {
                let shown: Vec<&str> = fields.iter().take(3).map(String::as_str).collect();
                caught.push(format!(
                    "{} ({} fields: {}{})",
                    run.name,
                    fields.len(),
                    shown.join(", "),
                    if fields.len() > 3 { ", …" } else { "" }
                ));
            }
        }
        report.notes.push(format!(
            "{symbol} ({key}) × (1 + 1e-4) moves: {}",
            if caught.is_empty() {
                "no golden".to_string()
            } else {
                caught.join("; ")
            }
        ));
        report.check_true(
            format!("{symbol} ({key}) × (1 + 1e-4) changes at least one golden snapshot"),
            !caught.is_empty(),
        );
    }
}

pub fn determinism(report: &mut CaseReport) {
    let run = golden_runs().remove(1);
    let (name, config) = (run.name, run.config.clone());
    let first = golden_summary(&run, &config)["checksum"].clone();
    let again = golden_summary(&run, &config)["checksum"].clone();
    report.check_true(
        format!("{name}: two runs, one after the other, give the same checksum"),
        first == again,
    );
    let handles: Vec<_> = (0..2)
        .map(|_| {
            let (r, c) = (run.clone(), config.clone());
            std::thread::spawn(move || golden_summary(&r, &c)["checksum"].clone())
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
        golden_summary(&run, &thin)["checksum"] == first
            && golden_summary(&run, &thick)["checksum"] == first,
    );
    report.notes.push(format!(
        "Build profile: this report was generated by a {} build; CI runs the golden tests in both debug and release.",
        if cfg!(debug_assertions) { "debug" } else { "release" }
    ));
}
