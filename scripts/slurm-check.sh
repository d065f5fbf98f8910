#!/usr/bin/env bash
# Start a single-node Slurm on this machine and run the job-array test against it; the
# log (commands, the sbatch script, each array task's output, the comparison) goes to
# reports/paper/slurm.log.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/slurm-localhost.sh
cargo test --release --test acceptance slurm:: -- --ignored --nocapture 2>&1 | tee reports/paper/slurm.log
