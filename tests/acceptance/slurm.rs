//! `swirl sweep --slurm` on a real Slurm: the job array runs and the merged results equal a
//! local sweep's. Needs `sbatch` and a running cluster, so it is ignored by default; start a
//! single-node one with `scripts/slurm-localhost.sh`, then run
//! `cargo test --release --test acceptance slurm:: -- --ignored --nocapture` (`.ci/run` does this when it
//! finds Slurm running).

use crate::common;

use common::{results_physics as physics, swirl};
use std::process::Command;

const TINY: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/tiny-sweep.toml");

fn show(what: &str, o: &std::process::Output) {
    println!(
        "$ {what}\n{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(o.status.success(), "{what} failed");
}

#[test]
#[ignore = "needs a running Slurm (scripts/slurm-localhost.sh)"]
fn a_slurm_job_array_gives_the_local_sweep_results() {
    let base = std::env::temp_dir().join(format!("swirl-slurm-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&base);
    let (local, cluster) = (base.join("local"), base.join("cluster"));
    let (l, c) = (local.to_str().unwrap(), cluster.to_str().unwrap());

    show(
        "sinfo",
        &Command::new("sinfo").output().expect("sinfo runs"),
    );
    show(
        &format!("swirl sweep {TINY} --fidelity quick --out {l}"),
        &swirl(&["sweep", TINY, "--fidelity", "quick", "--out", l]),
    );
    show(
        &format!("swirl sweep {TINY} --fidelity quick --slurm 3 --out {c}"),
        &swirl(&[
            "sweep",
            TINY,
            "--fidelity",
            "quick",
            "--slurm",
            "3",
            "--out",
            c,
        ]),
    );
    let script = cluster.join("sweep.sbatch");
    println!(
        "$ cat {}\n{}",
        script.display(),
        std::fs::read_to_string(&script).unwrap()
    );
    show(
        &format!("sbatch --wait {}", script.display()),
        &Command::new("sbatch")
            .arg("--wait")
            .arg(&script)
            .output()
            .expect("sbatch runs"),
    );
    let mut logs: Vec<_> = std::fs::read_dir(cluster.join("slurm"))
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .collect();
    logs.sort();
    assert_eq!(logs.len(), 3, "one log per array task: {logs:?}");
    for log in &logs {
        println!(
            "--- {}\n{}",
            log.display(),
            std::fs::read_to_string(log).unwrap()
        );
    }
    show(&format!("swirl merge {c}"), &swirl(&["merge", c]));
    let (ours, theirs) = (physics(&local), physics(&cluster));
    assert_eq!(ours.len(), 6);
    assert_eq!(
        ours, theirs,
        "merged Slurm results differ from the local sweep"
    );
    println!(
        "local and merged Slurm results are equal in every column but wall time ({} points; \
         checksums {} … {})",
        ours.len(),
        &ours[0].checksum[..12],
        &ours[5].checksum[..12]
    );
}
