#!/usr/bin/env bash
# Instruction-count benches: scripts/instruction-counts.sh [extra cargo bench args]
# Installs valgrind and iai-callgrind-runner if missing (not LAMMPS), prepares the five benchmark states
# natively into target/bench-states, then runs the callgrind benches.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-bench-tools.sh valgrind
for s in random-start clustered wet-cluster pressed-pile wet-maximum; do
    cargo run --release --quiet -- bench --scenario "$s" --steps 1 --state-cache target/bench-states > /dev/null
done
cargo bench --bench instructions "$@"
