#!/usr/bin/env bash
# Every figure of the paper: one sweep per preset in validation/paper/, then the figures, the
# classification sensitivity table, and nothing else. Finished points are kept, so running
# the script again after an interruption only runs what is missing.
#
#   scripts/paper-figures.sh [quick|paper] [JOBS] [PRESET...]
#
# With PRESET names (validation/paper/PRESET.toml) only those run. Each sweep's points under
# the default rule and the earlier ±0.03 and ±0.07 rules (and their mixtures) go to its
# folder's rules/, from the points' frames, which are not committed.
#
# quick: about 3.6 core-hours; paper: the paper's protocol, about 155 core-hours (the sum of
# each sweep's `--estimate`; use `swirl sweep --slurm` on a cluster for that, see README.md).
# Outputs: reports/paper/FIDELITY/.
set -uo pipefail
fidelity=${1:-quick}
jobs=${2:-$(nproc)}
cd "$(dirname "$0")/.."
if [ -z "${SWIRL:-}" ]; then
    cargo build --release --quiet || exit 1
    SWIRL=target/release/swirl
fi
out=reports/paper/$fidelity
all="dry-diagram wet-diagram dry-damping wet-damping dry-snapshots wet-snapshots dry-filling seeds"
shift $(( $# > 1 ? 2 : $# ))
presets=${*:-$all}
status=0
for name in $presets; do
    "$SWIRL" sweep "validation/paper/$name.toml" --fidelity "$fidelity" --jobs "$jobs" \
        --checkpoint-every 2 --out "$out/$name" || status=1
    "$SWIRL" plot "$out/$name" || status=1
    "$SWIRL" sensitivity "$out/$name" --cutoffs 1.2 --windows 0.03,0.07 --min-neighbors 3 \
        --hexagonal-min-neighbors 3,6 --square-exactly-four false,true \
        --out "$out/$name/rules" || status=1
done
[ "$presets" = "$all" ] || exit $status
"$SWIRL" sensitivity "$out"/dry-* "$out"/wet-* --out "$out/sensitivity" || status=1
exit $status
