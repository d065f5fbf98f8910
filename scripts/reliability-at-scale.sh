#!/usr/bin/env bash
# Reliability at scale, outside `cargo test` (reports/reliability.md, "At scale"):
#   - 20 000 fuzzed inputs of each of the five kinds (configuration files, --set overrides,
#     XYZ snapshots, sweep files, checkpoints): 100 000 in all, through the same property
#     tests `cargo test --release` runs 3000 of each;
#   - SIGKILL of a run at 20 seeded moments (the same test, 20 kills instead of 5), every
#     file complete after each kill and the final results byte for byte those of an
#     uninterrupted run;
#   - SIGKILL of a sweep at 20 seeded moments: the tiny test sweep killed again and again,
#     every summary.json that exists parsing after each kill, then run to its end; its
#     sweep.json must be byte for byte that of the uninterrupted sweep.
#
#   scripts/reliability-at-scale.sh [CASES] [KILLS]     (defaults 20000 and 20)
set -euo pipefail
cd "$(dirname "$0")/.."
cases=${1:-20000}
kills=${2:-20}
cargo build --release --quiet
start=$(date +%s)
echo "== fuzzing: $cases inputs of each of 5 kinds"
SWIRL_FUZZ_CASES=$cases cargo test --release --test acceptance reliability::fuzzed 2>&1 \
    | grep -E "^test |test result"
echo "== SIGKILL of a run at $kills seeded moments"
SWIRL_KILLS=$kills cargo test --release --quiet --test acceptance reliability::sigkill -- --nocapture 2>&1 \
    | grep -E "SIGKILL test|test result"
echo "== SIGKILL of a sweep at $kills seeded moments"
swirl=target/release/swirl
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# 30 cycles a point (about 20 s in all), so that every kill lands inside the sweep. `exec`,
# so that the background job's pid is swirl's own and the SIGKILL reaches it.
sweep() { exec "$swirl" sweep tests/data/tiny-sweep.toml --fidelity quick --cycles 30 --jobs 1 --checkpoint-every 1 --out "$1"; }
(sweep "$work/straight") > /dev/null 2>&1
state=24301
landed=0
for k in $(seq "$kills"); do
    state=$(( (state * 1103515245 + 12345) % 2147483648 ))
    delay_ms=$(( 100 + state % 700 ))
    sweep "$work/killed" > /dev/null 2>&1 &
    pid=$!
    [ "$(cat /proc/$pid/comm 2>/dev/null)" = swirl ] || sleep 0.05
    sleep "$(awk -v d="$delay_ms" 'BEGIN{printf "%.3f", d/1000}')"
    if kill -9 "$pid" 2>/dev/null; then
        landed=$((landed + 1))
    fi
    wait "$pid" 2>/dev/null || true
    for f in "$work"/killed/points/*/summary.json; do
        [ -e "$f" ] || continue
        python3 -c "import json,sys; json.load(open(sys.argv[1]))" "$f" \
            || { echo "kill $k: $f does not parse"; exit 1; }
    done
done
if pgrep -f "out $work/killed" > /dev/null; then echo "a killed sweep is still running"; exit 1; fi
(sweep "$work/killed") > /dev/null 2>&1
if cmp -s "$work/straight/sweep.json" "$work/killed/sweep.json"; then
    echo "sweep: $landed of $kills kills landed; sweep.json byte for byte that of the uninterrupted sweep"
else
    echo "sweep: sweep.json differs after $landed kills"; exit 1
fi
echo "== done in $(( $(date +%s) - start )) s"
