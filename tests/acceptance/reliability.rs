//! Reliability: every bad input is a clear error (file, line, column, key) and never a
//! panic; checkpoints restart bit for bit and refuse what they cannot trust; a numerical
//! blow-up stops the run with a diagnosis; SIGINT, SIGTERM and SIGKILL never lose results.
//! `reports/reliability.md` tabulates what these tests try.

use proptest::prelude::*;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;
use swirl::config::Config;
use swirl::engine::state::Disks;
use swirl::io::xyz;
use swirl::protocol::checkpoint;
use swirl::protocol::init::random_positions;
use swirl::protocol::run::{run, Observer, RunControl, RunOutcome, RunProgress, Sample};

use crate::common;
use common::swirl;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("swirl-rel-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Bad configuration files, by kind: each error names file:line:column and the key.
#[test]
fn bad_configuration_files_name_file_line_column_and_key() {
    let dir = scratch("configs");
    let cases: &[(&str, &str, &str)] = &[
        // (file text, expected position, expected words)
        ("[drive]\nperod = 12\n", ":2:1:", "did you mean `period`"),
        ("sed = 3\n", ":1:1:", "did you mean `seed`"),
        ("[drive]\nperiod = \"fast\"\n", ":2:1:", "drive.period"),
        ("[system]\ndisks = 2.5\n", ":2:1:", "system.disks"),
        ("[drvie]\nperiod = 3\n", ":2:1:", "did you mean `[drive]`"),
        (
            "[particle]\nnormal_stiffness = -1e6\n",
            ":2:1:",
            "particle.normal_stiffness",
        ),
        ("[system]\ndisk_mass = 0\n", ":2:1:", "system.disk_mass"),
        ("[wall]\nfriction = -0.1\n", ":2:1:", "wall.friction"),
        ("[system]\ndisks = 0\n", ":2:1:", "system.disks"),
        (
            "[system]\ncontainer_radius = 0.4\n",
            ":2:1:",
            "cannot hold a disk",
        ),
        ("[drive]\nperiod = 0\n", ":2:1:", "drive.period"),
        ("[numerics]\ntime_step = 1e-3\n", ":2:1:", "above t_c/10"),
        (
            "[particle]\nnormal_damping = -5\n",
            ":2:1:",
            "particle.normal_damping",
        ),
        ("[bottom]\ndamping = -0.1\n", ":2:1:", "bottom.damping"),
        (
            "[protocol]\nsamples_per_cycle = 0\n",
            ":2:1:",
            "protocol.samples_per_cycle",
        ),
        ("[particle]\nnormal_damping = 1e6\n", ":2:1:", "overdamped"),
        ("[drive\nperiod = 1\n", ":1:", "TOML"),
    ];
    for (k, (text, position, words)) in cases.iter().enumerate() {
        let path = dir.join(format!("bad-{k}.toml"));
        std::fs::write(&path, text).unwrap();
        let o = swirl(&[
            "run",
            "--config",
            path.to_str().unwrap(),
            "--out",
            dir.to_str().unwrap(),
        ]);
        let err = stderr(&o);
        assert!(!o.status.success(), "{text:?} was accepted");
        assert!(!err.contains("panicked"), "{text:?}: {err}");
        assert!(
            err.contains(&format!("{}{position}", path.display())),
            "{text:?}: no position {position}: {err}"
        );
        assert!(err.contains(words), "{text:?}: no `{words}`: {err}");
    }
    // An explicit large time step is accepted when asked for.
    let path = dir.join("allowed.toml");
    std::fs::write(
        &path,
        "[numerics]\ntime_step = 1e-3\nallow_large_time_step = true\n",
    )
    .unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(Config::from_toml(&text, "allowed.toml").is_ok());
}

#[test]
fn bad_set_overrides_get_the_same_checks() {
    for (item, words) in [
        ("drive.perod=3", "did you mean `drive.period`"),
        ("A=-1", "drive.amplitude"),
        ("N=0", "system.disks"),
        ("P=fast", "drive.period"),
        ("numerics.time_step=0.01", "above t_c/10"),
        ("particle.friction=-1", "particle.friction"),
        ("novalue", "--set takes KEY=VALUE as one argument"),
    ] {
        let o = swirl(&["config", "--set", item]);
        let err = stderr(&o);
        assert!(!o.status.success(), "{item} accepted");
        assert!(err.contains(words), "{item}: {err}");
        assert!(!err.contains("panicked"), "{item}: {err}");
    }
    // A filling fraction random insertion cannot reach fails at once, with the reason.
    let o = swirl(&[
        "run",
        "--set",
        "N=600",
        "--out",
        scratch("dense").to_str().unwrap(),
    ]);
    assert!(stderr(&o).contains("above 0.547"), "{}", stderr(&o));
}

fn valid_config_text() -> String {
    Config::default().to_toml()
}

fn valid_xyz_text() -> String {
    let config = Config::default();
    let disks = Disks::at_rest(random_positions(&config).unwrap(), 1.0, 1.0);
    let world = config.world(disks);
    let orders = swirl::analysis::order::OrderAnalysis::default()
        .analyze(&world.disks.position, &config.order);
    xyz::write_frame(&world, &orders, swirl::config::Frame::Lab)
}

/// Mutations of a valid text: delete, insert or replace a run of characters.
fn mutate(text: &str, edits: &[(usize, u8, String)]) -> String {
    let mut chars: Vec<char> = text.chars().collect();
    for (at, kind, piece) in edits {
        if chars.is_empty() {
            break;
        }
        let at = at % chars.len();
        match kind % 3 {
            0 => {
                let end = (at + piece.len().max(1)).min(chars.len());
                chars.drain(at..end);
            }
            1 => {
                for (k, c) in piece.chars().enumerate() {
                    chars.insert(at + k, c);
                }
            }
            _ => {
                for (k, c) in piece.chars().enumerate() {
                    if at + k < chars.len() {
                        chars[at + k] = c;
                    }
                }
            }
        }
    }
    chars.into_iter().collect()
}

fn edits() -> impl Strategy<Value = Vec<(usize, u8, String)>> {
    prop::collection::vec(
        (
            any::<usize>(),
            any::<u8>(),
            prop_oneof![
                "[ -~]{0,6}",
                Just("=".to_string()),
                Just("\n".to_string()),
                Just("[".to_string()),
                Just("\"".to_string()),
                Just("-1e309".to_string()),
                Just("nan".to_string()),
                Just("1e-30".to_string()),
                Just("99999999999999999999".to_string()),
                "\\PC{0,3}",
            ],
        ),
        1..6,
    )
}

fn no_panic<T>(f: impl FnOnce() -> T + std::panic::UnwindSafe) -> bool {
    std::panic::catch_unwind(f).is_ok()
}

/// Number of generated inputs per fuzz test (reports/reliability.md adds them up): 3000, or
/// `SWIRL_FUZZ_CASES` (scripts/reliability-at-scale.sh runs 20 000 of each).
fn fuzz_cases() -> u32 {
    std::env::var("SWIRL_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(3000)
}

fn valid_sweep_text() -> String {
    std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/tiny-sweep.toml"
    ))
    .unwrap()
}

/// A checkpoint of a short run: its header line and its JSON body.
fn valid_checkpoint() -> (String, String) {
    let config = short_config();
    let progress = RunProgress::start(
        &config,
        Disks::at_rest(random_positions(&config).unwrap(), 1.0, 1.0),
        "r",
    );
    let bytes = checkpoint::encode(&progress);
    let text = String::from_utf8(bytes).unwrap();
    let (header, body) = text.split_once('\n').unwrap();
    (header.to_string(), body.to_string())
}

/// `body` behind a header that signs it, as a writer that produced it would.
fn signed(header: &str, body: &str) -> Vec<u8> {
    use sha2::{Digest, Sha256};
    let digest: String = Sha256::digest(body.as_bytes())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    let head = header.rsplit_once("sha256=").unwrap().0;
    format!("{head}sha256={digest}\n{body}").into_bytes()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(fuzz_cases()))]

    #[test]
    fn fuzzed_sweep_files_never_panic(e in edits()) {
        let text = mutate(&valid_sweep_text(), &e);
        let ok = no_panic(|| {
            if let Ok(file) = swirl::study::SweepFile::parse(&text, "fuzz.toml") {
                for fidelity in [swirl::study::Fidelity::Quick, swirl::study::Fidelity::Paper] {
                    let _ = file.plan(fidelity).points.len();
                }
            }
        });
        prop_assert!(ok, "panic on the sweep file {text:?}");
    }

    #[test]
    fn fuzzed_checkpoints_never_panic_and_are_refused_or_whole(e in edits(), resign in any::<bool>()) {
        let (header, body) = valid_checkpoint();
        let mutated = mutate(&body, &e);
        // Unsigned, a change is caught by the checksum; signed again, it reaches the JSON
        // reader and the consistency checks.
        let bytes = if resign {
            signed(&header, &mutated)
        } else {
            format!("{header}\n{mutated}").into_bytes()
        };
        let decoded = std::panic::catch_unwind(|| checkpoint::decode(&bytes));
        prop_assert!(decoded.is_ok(), "panic on a checkpoint mutation");
        match decoded.unwrap() {
            Ok(p) => {
                let d = &p.world.disks;
                let n = d.position.len();
                prop_assert!(
                    mutated == body || resign,
                    "an unsigned change was accepted"
                );
                prop_assert_eq!(n, p.config.system.disks);
                for len in [d.velocity.len(), d.spin.len(), d.angle.len(), d.diameter.len(), d.mass.len(), d.force.len(), d.torque.len(), d.wall_shear.len()] {
                    prop_assert_eq!(len, n, "a decoded checkpoint with arrays of unequal length");
                }
            }
            Err(message) => prop_assert!(!message.is_empty()),
        }
    }

    #[test]
    fn fuzzed_configuration_files_never_panic(e in edits()) {
        let text = mutate(&valid_config_text(), &e);
        let ok = no_panic(|| {
            if let Ok(c) = Config::from_toml(&text, "fuzz.toml") {
                // What validates must also be placeable or refused cleanly.
                if c.system.disks <= 2000 {
                    let _ = random_positions(&c).map(|p| p.len());
                }
                let _ = (c.time_step(), c.steps_per_cycle());
            } else if let Err(err) = Config::from_toml(&text, "fuzz.toml") {
                assert!(err.to_string().starts_with("fuzz.toml"));
            }
        });
        prop_assert!(ok, "panic on {text:?}");
    }

    #[test]
    fn fuzzed_set_overrides_never_panic(
        key in prop_oneof![
            Just("A".to_string()), Just("P".to_string()), Just("N".to_string()),
            Just("drive.period".to_string()), Just("numerics.time_step".to_string()),
            Just("output.snapshot_cycles".to_string()), Just("contact.normal_law".to_string()),
            "[a-z_.]{0,20}", "\\PC{0,8}",
        ],
        value in prop_oneof![
            "[ -~]{0,12}", "-?[0-9]{1,25}(\\.[0-9]{0,5})?(e-?[0-9]{1,3})?",
            Just("nan".to_string()), Just("inf".to_string()), Just("[1, -5]".to_string()),
            Just("{a = 1}".to_string()), "\\PC{0,6}",
        ],
        sep in prop_oneof![Just("="), Just(""), Just("=="), Just(" = ")],
    ) {
        let item = format!("{key}{sep}{value}");
        let ok = no_panic(|| {
            let _ = Config::default().with_overrides(std::slice::from_ref(&item)).map(|c| c.steps_per_cycle());
        });
        prop_assert!(ok, "panic on --set {item:?}");
    }

    #[test]
    fn fuzzed_xyz_snapshots_never_panic_and_errors_have_a_line(e in edits()) {
        let text = mutate(&valid_xyz_text(), &e);
        let read = || xyz::read_frame(&text).map(|s| s.positions.len()).map_err(|e| e.line);
        let ok = no_panic(read);
        let result = ok.then(read);
        prop_assert!(ok, "panic on an XYZ mutation");
        if let Some(Err(line)) = result {
            prop_assert!(line >= 1 && line <= text.lines().count().max(1) + 1, "line {line}");
        }
    }
}

/// Raises the stop flag at a chosen sample, as a signal handler would.
struct StopAt<'a> {
    samples: usize,
    at: usize,
    flag: &'a AtomicBool,
}

impl Observer for StopAt<'_> {
    fn sample(&mut self, _s: &Sample) -> std::io::Result<()> {
        self.samples += 1;
        if self.samples == self.at {
            self.flag.store(true, Ordering::Relaxed);
        }
        Ok(())
    }
}

fn short_config() -> Config {
    Config::default()
        .with_overrides(&[
            "P=10".into(),
            "cycles=2".into(),
            "protocol.samples_per_cycle=7".into(),
        ])
        .unwrap()
}

fn finish(progress: RunProgress) -> swirl::protocol::run::RunSummary {
    match run(
        progress,
        &mut swirl::protocol::run::Silent,
        RunControl::default(),
    )
    .unwrap()
    {
        RunOutcome::Finished(s) => *s,
        other => panic!("did not finish: {other:?}"),
    }
}

#[test]
fn stopped_and_resumed_run_ends_with_the_uninterrupted_checksum() {
    let config = short_config();
    let disks = || Disks::at_rest(random_positions(&config).unwrap(), 1.0, 1.0);
    let straight = finish(RunProgress::start(&config, disks(), "random"));
    // Stop at several places (mid-cycle and at a cycle end), through a checkpoint file's bytes.
    for at in [1, 3, 7, 10] {
        let flag = AtomicBool::new(false);
        let mut observer = StopAt {
            samples: 0,
            at,
            flag: &flag,
        };
        let control = RunControl {
            checkpoint_every: None,
            stop: Some(&flag),
        };
        let outcome = run(
            RunProgress::start(&config, disks(), "random"),
            &mut observer,
            control,
        )
        .unwrap();
        let RunOutcome::Interrupted(progress) = outcome else {
            panic!("not interrupted at {at}")
        };
        let restored = checkpoint::decode(&checkpoint::encode(&progress)).unwrap();
        assert_eq!(
            restored, *progress,
            "the checkpoint round trip changes nothing"
        );
        let resumed = finish(restored);
        assert_eq!(
            resumed.checksum, straight.checksum,
            "stopped at sample {at}"
        );
        assert_eq!(resumed.f_hex, straight.f_hex);
        assert_eq!(resumed.neighbor_rebuilds, straight.neighbor_rebuilds);
        assert_eq!(resumed.extremes, straight.extremes);
    }
}

#[test]
fn damaged_or_foreign_checkpoints_are_refused_with_a_reason() {
    let config = short_config();
    let progress = RunProgress::start(
        &config,
        Disks::at_rest(random_positions(&config).unwrap(), 1.0, 1.0),
        "r",
    );
    let good = checkpoint::encode(&progress);
    let mut flipped = good.clone();
    let k = flipped.len() / 2;
    flipped[k] ^= 0x01;
    let truncated = &good[..good.len() * 2 / 3];
    let header_end = good.iter().position(|&b| b == b'\n').unwrap();
    let mut other_version = b"swirl-checkpoint-v1 swirl=0.0.1 sha256=00".to_vec();
    other_version.extend_from_slice(&good[header_end..]);
    // A well-formed checkpoint whose world's drive period disagrees with its configuration:
    // two sources of truth that differ.
    let mut two_periods = progress.clone();
    two_periods.world.container.period *= 2.0;
    let two_periods = checkpoint::encode(&two_periods);
    for (bytes, words) in [
        (&two_periods[..], "container or time step differs"),
        (&flipped[..], "corrupted"),
        (truncated, "corrupted"),
        (&other_version[..], "swirl 0.0.1"),
        (&b"{\"json\": 1}"[..], "not a swirl checkpoint"),
        (&b""[..], "not a swirl checkpoint"),
    ] {
        let err = checkpoint::decode(bytes).unwrap_err();
        assert!(err.contains(words), "{err}");
    }
}

fn wait_for(child: &mut std::process::Child, limit: Duration) -> Option<std::process::ExitStatus> {
    let start = std::time::Instant::now();
    while start.elapsed() < limit {
        if let Some(status) = child.try_wait().unwrap() {
            return Some(status);
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    None
}

fn run_args(out: &Path) -> Vec<String> {
    [
        "run",
        "--set",
        "P=10",
        "--cycles",
        "4",
        "--checkpoint-every",
        "1",
        "--quiet",
        "--out",
    ]
    .iter()
    .map(|s| s.to_string())
    .chain([out.display().to_string()])
    .collect()
}

/// The next session of a run that may have been killed: resume from its checkpoint if it
/// has one, else start it again, replacing what the killed start left.
fn session_args(dir: &Path) -> Vec<String> {
    if dir.join(checkpoint::FILE_NAME).exists() {
        ["run", "--resume", &dir.display().to_string(), "--quiet"]
            .iter()
            .map(|s| s.to_string())
            .collect()
    } else {
        let mut args = run_args(dir);
        args.push("--replace".into());
        args
    }
}

/// The run of [`run_args`] without interruption, in scratch folder `name`: its folder and
/// checksum, what an interrupted run must end with.
fn uninterrupted_run(name: &str) -> (PathBuf, String) {
    let dir = scratch(name);
    let o = Command::new(env!("CARGO_BIN_EXE_swirl"))
        .args(run_args(&dir))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let checksum = checksum_of(&o.stdout);
    (dir, checksum)
}

fn checksum_of(stdout: &[u8]) -> String {
    String::from_utf8_lossy(stdout)
        .lines()
        .find_map(|l| l.strip_prefix("checksum ").map(str::to_owned))
        .expect("a checksum line")
}

/// Every file a run leaves behind is complete and readable.
fn check_files_complete(dir: &Path) {
    let columns = swirl::protocol::run_folder::SERIES_HEADER
        .split(',')
        .count();
    for entry in std::fs::read_dir(dir).unwrap().flatten() {
        let path = entry.path();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        if name.ends_with(".partial") {
            continue; // a write the kill interrupted; never read, removed by the next run
        }
        if name == swirl::io::folder_lock::FILE_NAME {
            continue; // the killed holder's lock file, released by the system, taken over next
        }
        let bytes = std::fs::read(&path).unwrap();
        match path.extension().and_then(|e| e.to_str()) {
            Some("json") => {
                serde_json::from_slice::<serde_json::Value>(&bytes)
                    .unwrap_or_else(|e| panic!("{name}: {e}"));
            }
            Some("csv") => {
                let text = String::from_utf8(bytes).unwrap();
                assert!(text.ends_with('\n'), "{name} ends mid-line");
                for line in text.lines() {
                    assert_eq!(line.split(',').count(), columns, "{name}: {line}");
                }
            }
            Some("xyz") => {
                let text = String::from_utf8(bytes).unwrap();
                assert_eq!(
                    xyz::read_frame(&text).unwrap().positions.len(),
                    250,
                    "{name}"
                );
            }
            Some("png") => {
                assert!(tiny_skia::Pixmap::decode_png(&bytes).is_ok(), "{name}");
            }
            Some("swirl") => {
                checkpoint::decode(&bytes).unwrap_or_else(|e| panic!("{name}: {e}"));
            }
            Some("toml") => {
                let text = String::from_utf8(bytes).unwrap();
                Config::from_toml(&text, &name).unwrap();
            }
            Some("md") => {
                // The folder's description of its files: written whole, the same every run.
                assert_eq!(
                    String::from_utf8(bytes).unwrap(),
                    swirl::protocol::run_folder::COLUMNS_MD,
                    "{name}"
                );
            }
            _ => panic!("unexpected file {name}"),
        }
    }
}

#[test]
fn sigint_and_sigterm_stop_with_a_checkpoint_and_the_resumed_run_matches() {
    let (straight_dir, straight) = uninterrupted_run("term-straight");

    for signal in ["INT", "TERM"] {
        let dir = scratch(&format!("signal-{signal}"));
        let child = Command::new(env!("CARGO_BIN_EXE_swirl"))
            .args(run_args(&dir))
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        std::thread::sleep(Duration::from_millis(700));
        send_signal(child.id(), signal);
        let o = child.wait_with_output().unwrap();
        assert!(
            !o.status.success(),
            "the run ended before SIG{signal} arrived"
        );
        let err = stderr(&o);
        assert!(err.contains("continue with: swirl run --resume"), "{err}");
        check_files_complete(&dir);
        let o = swirl(&["run", "--resume", dir.to_str().unwrap(), "--quiet"]);
        assert!(o.status.success(), "{}", stderr(&o));
        assert_eq!(checksum_of(&o.stdout), straight, "SIG{signal}");
        assert_eq!(
            std::fs::read(dir.join("timeseries.csv")).unwrap(),
            std::fs::read(straight_dir.join("timeseries.csv")).unwrap()
        );
    }
}

/// Send a signal by name with the `kill` command (no unsafe libc call in the tests).
fn send_signal(pid: u32, signal: &str) {
    let status = Command::new("kill")
        .args([format!("-{signal}"), pid.to_string()])
        .status()
        .unwrap();
    assert!(status.success());
}

/// Number of SIGKILLs the test below sends (reports/reliability.md).
/// SIGKILLs of the run (5, or `SWIRL_KILLS`: scripts/reliability-at-scale.sh runs 20).
fn kills_wanted() -> usize {
    std::env::var("SWIRL_KILLS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(5)
}

#[test]
fn sigkill_at_random_moments_loses_nothing() {
    let (straight_dir, straight) = uninterrupted_run("kill-straight");

    let dir = scratch("kill");
    // Kill moments from a fixed seed, spread over the run (about 2-3 s on 2 cores).
    let mut state: u64 = 0x5eed;
    let mut delays = Vec::new();
    for _ in 0..kills_wanted() {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        delays.push(150 + (state >> 33) % 900);
    }
    let mut kills = 0;
    let mut finished = None;
    for delay in delays {
        let mut child = Command::new(env!("CARGO_BIN_EXE_swirl"))
            .args(session_args(&dir))
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        match wait_for(&mut child, Duration::from_millis(delay)) {
            Some(_) => {
                finished = Some(child.wait_with_output().unwrap());
                break;
            }
            None => {
                child.kill().unwrap(); // SIGKILL
                child.wait().unwrap();
                kills += 1;
                check_files_complete(&dir);
            }
        }
    }
    assert!(
        kills >= 3,
        "only {kills} kills landed before the run finished"
    );
    eprintln!("SIGKILL test: {kills} kills landed, every file complete after each");
    let o = match finished {
        Some(o) => o,
        None => Command::new(env!("CARGO_BIN_EXE_swirl"))
            .args(session_args(&dir))
            .output()
            .unwrap(),
    };
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(checksum_of(&o.stdout), straight, "after {kills} kills");
    check_files_complete(&dir);
    for name in [
        "timeseries.csv",
        "snapshot-cycle-0001.xyz",
        "snapshot-cycle-0004.xyz",
    ] {
        assert_eq!(
            std::fs::read(dir.join(name)).unwrap(),
            std::fs::read(straight_dir.join(name)).unwrap(),
            "{name}"
        );
    }
}

/// The step at which a run stopped, from its error message.
fn stopped_at(err: &str) -> u64 {
    let rest = err
        .split("stopped at step ")
        .nth(1)
        .unwrap_or_else(|| panic!("{err}"));
    rest.split_whitespace().next().unwrap().parse().unwrap()
}

#[test]
fn a_blow_up_stops_the_run_with_step_disk_and_cause_and_keeps_the_last_good_state() {
    for (sets, words, within) in [
        // Soft contacts under violent driving: resolved, but overlaps beyond the
        // pair-additive limit (2 − √3)/2 of a diameter; the message gives the approach speed
        // the law needs for it.
        (
            vec![
                "P=10",
                "particle.normal_stiffness=2000",
                "wall.normal_stiffness=2000",
            ],
            vec!["numerics.max_overlap", "too soft", "head-on approach at"],
            u64::MAX,
        ),
        // A time step far above t_c/10, allowed on purpose: the first contacts are not
        // resolved (ω·dt beyond 2/√6), so the run stops at once, long before any value is
        // infinite (the first wall contact comes at step 2 of seed 1).
        (
            vec![
                "P=10",
                "numerics.time_step=0.004",
                "numerics.allow_large_time_step=true",
            ],
            vec!["ω·dt", "blowing up", "time step is too large"],
            10,
        ),
    ] {
        let dir = scratch("blowup");
        let mut args = vec![
            "run",
            "--cycles",
            "2",
            "--quiet",
            "--out",
            dir.to_str().unwrap(),
        ];
        for s in &sets {
            args.extend(["--set", s]);
        }
        let o = swirl(&args);
        let err = stderr(&o);
        assert!(!o.status.success(), "{sets:?} ran to the end");
        assert!(!err.contains("panicked"), "{err}");
        assert!(err.contains("disk "), "{err}");
        for w in &words {
            assert!(err.contains(w), "{sets:?}: no `{w}` in: {err}");
        }
        assert!(stopped_at(&err) <= within, "{err}");
        assert!(
            err.contains("time step") || err.contains("stiffness"),
            "no cause: {err}"
        );
        let last = std::fs::read_to_string(dir.join("last-good-state.xyz")).unwrap();
        assert_eq!(xyz::read_frame(&last).unwrap().positions.len(), 250);
    }
}

#[test]
fn a_violent_but_resolved_drive_runs_past_overlaps_of_five_per_cent() {
    // A = 7, P = 5 (the container at 8.8 disk diameters per time unit): the Hertz law
    // presses disks 5.8 % of a diameter deep, which the earlier fixed limit of 5 % stopped
    // at step 215 410. Resolved (ω·dt ≈ 0.04) and below the pair-additive limit, it runs.
    let dir = scratch("violent");
    let o = swirl(&[
        "run",
        "--set",
        "P=5",
        "--cycles",
        "3",
        "--quiet",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    let deepest = summary["extremes"]["max_pair_overlap"].as_f64().unwrap();
    assert!(
        deepest > 0.05,
        "the drive no longer tests the limit: {deepest}"
    );
}

#[test]
fn resume_refuses_another_configuration() {
    let dir = scratch("refuse");
    let o = swirl(&[
        "run",
        "--set",
        "P=10",
        "--cycles",
        "1",
        "--checkpoint-every",
        "1",
        "--quiet",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = swirl(&["run", "--resume", dir.to_str().unwrap(), "--set", "P=12"]);
    assert!(
        stderr(&o).contains("`drive.period` differs"),
        "{}",
        stderr(&o)
    );
    let o = swirl(&["run", "--resume", scratch("empty").to_str().unwrap()]);
    assert!(
        stderr(&o).contains("--resume needs the output folder"),
        "{}",
        stderr(&o)
    );
}

/// One process per run folder: while a run holds its folder, a second run into it or a
/// --resume of it is refused naming the holder's pid; once the holder is SIGKILLed (its lock
/// released with it) --resume takes the folder over, says whose it was, and ends with the
/// uninterrupted run's checksum.
#[test]
fn a_folder_in_use_is_refused_naming_its_holder_and_a_killed_holder_is_taken_over() {
    let (_, straight) = uninterrupted_run("lock-straight");

    let dir = scratch("lock");
    let mut child = Command::new(env!("CARGO_BIN_EXE_swirl"))
        .args(run_args(&dir))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // The first checkpoint: the run is under way and resumable.
    let start = std::time::Instant::now();
    while !dir.join(checkpoint::FILE_NAME).exists() {
        assert!(start.elapsed() < Duration::from_secs(120), "no checkpoint");
        std::thread::sleep(Duration::from_millis(20));
    }
    let holder = format!("pid {}", child.id());
    let d = dir.to_str().unwrap();
    for args in [
        vec!["run", "--resume", d, "--quiet"],
        vec!["run", "--out", d, "--cycles", "1", "--quiet", "--replace"],
    ] {
        let o = swirl(&args);
        let err = stderr(&o);
        if child.try_wait().unwrap().is_some() {
            panic!("the run ended before the second process tried; lengthen it");
        }
        assert!(
            !o.status.success(),
            "{args:?} went ahead beside a running run"
        );
        assert!(
            err.contains("is in use by") && err.contains(&holder),
            "{err}"
        );
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    let o = swirl(&["run", "--resume", d, "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("taking it over") && err.contains(&holder),
        "{err}"
    );
    assert_eq!(checksum_of(&o.stdout), straight);
    assert!(!dir.join(swirl::io::folder_lock::FILE_NAME).exists());
}

/// `swirl run --out DIR` into a folder that holds another run is refused (its files would
/// mix with the new run's); `--replace` removes that run's files, and only those.
#[test]
fn a_run_into_a_folder_holding_another_is_refused_unless_replaced() {
    let dir = scratch("replace");
    let d = dir.to_str().unwrap();
    let first = [
        "run", "--set", "P=10", "--cycles", "2", "--quiet", "--out", d,
    ];
    let o = swirl(&first);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.join("snapshot-cycle-0002.xyz").exists());
    std::fs::write(dir.join("notes.txt"), "mine\n").unwrap();
    let second = [
        "run", "--set", "P=10", "--cycles", "1", "--quiet", "--out", d,
    ];
    let o = swirl(&second);
    assert!(!o.status.success(), "a second run went into the folder");
    let err = stderr(&o);
    assert!(
        err.contains("holds another run") && err.contains("--replace"),
        "{err}"
    );
    // The new run's configuration may be the old run's own config.toml: it is read before
    // the old run's files go.
    let config = dir.join("config.toml").display().to_string();
    let mut replaced = second.to_vec();
    replaced.extend(["--replace", "--config", &config]);
    let o = swirl(&replaced);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        !dir.join("snapshot-cycle-0002.xyz").exists(),
        "the old run's snapshot stayed"
    );
    assert!(dir.join("snapshot-cycle-0001.xyz").exists());
    assert_eq!(
        std::fs::read_to_string(dir.join("notes.txt")).unwrap(),
        "mine\n"
    );
}

/// Two `swirl sweep` processes on one folder (a sweep started twice, a job array given one
/// folder) share its points: each point is run by exactly one of them, the other keeps it,
/// and both end with every result.
#[test]
fn two_sweeps_on_one_folder_run_each_point_once() {
    let dir = scratch("two-sweeps");
    let out = dir.join("sweep");
    let args = [
        "sweep",
        "--vary",
        "P=10,12,14,16",
        "--cycles",
        "1",
        "--jobs",
        "1",
        "--out",
        out.to_str().unwrap(),
    ];
    let spawn = || {
        Command::new(env!("CARGO_BIN_EXE_swirl"))
            .args(args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap()
    };
    let (a, b) = (spawn(), spawn());
    let (a, b) = (a.wait_with_output().unwrap(), b.wait_with_output().unwrap());
    assert!(a.status.success(), "{}", stderr(&a));
    assert!(b.status.success(), "{}", stderr(&b));
    let (ea, eb) = (stderr(&a), stderr(&b));
    for p in ["P=10", "P=12", "P=14", "P=16"] {
        let ran = |e: &str| e.contains(&format!("finished {p}:"));
        let kept = |e: &str| e.contains(&format!("kept {p}:"));
        assert!(
            (ran(&ea) && kept(&eb)) || (ran(&eb) && kept(&ea)),
            "{p} was not run by exactly one process:\n{ea}\n---\n{eb}"
        );
    }
    assert_eq!(common::results_physics(&out).len(), 4);
}

/// A full disk: a run on a 512 KiB tmpfs fills it when it writes its last snapshot (after
/// checkpoints at cycles 1–3: about 360 KiB are in use then, the snapshot's PNG needs 215 KiB
/// more). It stops with a message naming the file and the cause and how to go on, leaves no
/// temporary file, and once space is freed `--resume` ends with the uninterrupted run's
/// checksum and files. Needs to mount a tmpfs (root); elsewhere it says it skipped.
#[test]
fn a_run_stopped_by_a_full_disk_names_the_file_and_resumes_once_space_is_freed() {
    let (straight_dir, straight) = uninterrupted_run("full-straight");

    let mount = scratch("full-disk");
    let mounted = Command::new("mount")
        .args(["-t", "tmpfs", "-o", "size=512k", "tmpfs"])
        .arg(&mount)
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    if !mounted {
        common::skipped("the full-disk test: cannot mount a tmpfs here (it needs root)");
        return;
    }
    let dir = mount.join("run");
    let result = std::panic::catch_unwind(|| {
        let o = Command::new(env!("CARGO_BIN_EXE_swirl"))
            .args(run_args(&dir))
            .output()
            .unwrap();
        assert!(!o.status.success(), "the run fitted in 512 KiB");
        let err = stderr(&o);
        assert!(
            err.contains("could not write")
                && err.contains(&format!("{}/snapshot-cycle-0004", dir.display()))
                && err.contains("No space left on device")
                && err.contains("continue with: swirl run --resume"),
            "{err}"
        );
        for entry in std::fs::read_dir(&dir).unwrap().flatten() {
            let name = entry.file_name().to_string_lossy().into_owned();
            assert!(!name.ends_with(".partial"), "{name} left behind");
        }
        check_files_complete(&dir);
        let grown = Command::new("mount")
            .args(["-o", "remount,size=4m"])
            .arg(&mount)
            .status()
            .unwrap();
        assert!(grown.success());
        let o = swirl(&["run", "--resume", dir.to_str().unwrap(), "--quiet"]);
        assert!(o.status.success(), "{}", stderr(&o));
        assert_eq!(checksum_of(&o.stdout), straight);
        for name in [
            "timeseries.csv",
            "snapshot-cycle-0004.xyz",
            "snapshot-cycle-0004.png",
        ] {
            assert_eq!(
                std::fs::read(dir.join(name)).unwrap(),
                std::fs::read(straight_dir.join(name)).unwrap(),
                "{name}"
            );
        }
    });
    let _ = Command::new("umount").arg(&mount).status();
    if let Err(panic) = result {
        std::panic::resume_unwind(panic);
    }
}
