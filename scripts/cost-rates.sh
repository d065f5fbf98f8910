#!/usr/bin/env bash
# The rates of the cost model (src/study/point.rs, NS_PER_PARTICLE_STEP_DRY and _WET),
# measured as a sweep runs: two calibration points side by side, one per core, each a whole
# `swirl run` (sampling, q6, snapshots included):
#   dry: the default state point (A = 7, P = 120), 10 cycles from its random start;
#   wet: the paper's wet maximum (A = 9.5, P = 55), 10 cycles from its random start (the
#        bridged cluster forms in the first three cycles, so the rate is mostly the
#        cluster's).
# Run it on a quiet machine (nothing else on either core). It prints each point's
# nanoseconds per particle-step from its summary.json. reports/performance.md, "Cost model",
# has the values the model uses and the check of the model against a sweep that is not
# these points.
set -euo pipefail
cd "$(dirname "$0")/.."
target="${CARGO_TARGET_DIR:-target}"
cargo build --release --quiet
swirl="$target/release/swirl"
out=$(mktemp -d)
"$swirl" run --cycles 10 --quiet --out "$out/dry" >/dev/null &
dry=$!
"$swirl" run --set wet=true --set A=9.5 --set P=55 --cycles 10 --quiet --out "$out/wet" >/dev/null &
wet=$!
wait "$dry" "$wet"
for kind in dry wet; do
    python3 -c 'import json, sys
s = json.load(open(sys.argv[1]))
print("%s: %.2f ns per particle-step, %.1f s" % (sys.argv[2], s["ns_per_particle_step"], s["wall_time_seconds"]))' \
        "$out/$kind/summary.json" "$kind"
done
rm -rf "$out"
