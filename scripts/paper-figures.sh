#!/usr/bin/env bash
# Every figure of the paper: one sweep per preset in validation/paper/, then the figures, the
# classification sensitivity table, and nothing else. Finished points are kept, so running
# the script again after an interruption only runs what is missing.
#
#   scripts/paper-figures.sh [quick|paper] [JOBS]
#
# quick: about an hour on 2 cores; paper: the paper's protocol, about 95 core-hours (use
# `swirl sweep --slurm` on a cluster for that, see README.md). Outputs: reports/paper/FIDELITY/.
set -uo pipefail
fidelity=${1:-quick}
jobs=${2:-$(nproc)}
cd "$(dirname "$0")/.."
if [ -z "${SWIRL:-}" ]; then
    cargo build --release --quiet || exit 1
    SWIRL=target/release/swirl
fi
out=reports/paper/$fidelity
presets="dry-diagram wet-diagram dry-damping wet-damping dry-snapshots wet-snapshots dry-filling seeds"
status=0
for name in $presets; do
    "$SWIRL" sweep "validation/paper/$name.toml" --fidelity "$fidelity" --jobs "$jobs" \
        --checkpoint-every 2 --out "$out/$name" || status=1
done
for name in $presets; do
    "$SWIRL" plot "$out/$name" || status=1
done
"$SWIRL" sensitivity "$out"/dry-* "$out"/wet-* --out "$out/sensitivity" || status=1
exit $status
