#!/usr/bin/env bash
# The kernel regression gate: instructions per step of the five benchmark systems
# (src/bench/scenario.rs), counted by callgrind, against the reviewed baseline in
# benches/instruction-baseline.csv.
#
#   scripts/instruction-gate.sh            print the table of changes; fail on a rise
#   scripts/instruction-gate.sh --accept   write the counts of this tree as the new baseline
#
# A system's count is the instructions of the swirl binary itself (the C library's memset
# and the like are left out: they differ between CPUs of one architecture) in
# `swirl bench --scenario S --no-split`, for STEPS_LONG steps less STEPS_SHORT steps,
# divided by the difference: loading the prepared state cancels. For one build the count is
# exact and repeats to the instruction, whatever else the machine is doing, so the
# threshold is not a noise allowance: it is the size of rise this project calls a
# regression (THRESHOLD_PERCENT, 1 %). Any change beyond ±0.1 % is shown; a rise beyond
# the threshold fails unless the baseline is accepted with --accept and the new
# benches/instruction-baseline.csv is committed with the change, the way a golden snapshot
# is reviewed (reports/performance.md, "Regression gate").
set -euo pipefail
cd "$(dirname "$0")/.."
THRESHOLD_PERCENT=1.0
STEPS_SHORT=100
STEPS_LONG=400
BASELINE=benches/instruction-baseline.csv
SYSTEMS=(random-start clustered wet-cluster pressed-pile wet-maximum)
accept=0
case "${1:-}" in
    --accept) accept=1 ;;
    "") ;;
    *) echo "usage: scripts/instruction-gate.sh [--accept]" >&2; exit 2 ;;
esac
command -v valgrind >/dev/null || scripts/install-bench-tools.sh callgrind
target="${CARGO_TARGET_DIR:-target}"
cargo build --release --quiet
swirl="$target/release/swirl"
states="$target/bench-states"

# Instructions executed in the swirl binary itself, from a callgrind output file: the self
# cost of every function of that object (a cost line right after a `calls=` line is the
# inclusive cost of a call and is not counted again).
own_instructions() {
    python3 - "$1" "$(basename "$swirl")" <<'EOF'
import sys
path, binary = sys.argv[1], sys.argv[2]
objects, current, total, after_call = {}, None, 0, False

def name_of(body):
    """An object named in full, or by the number of an earlier `ob=`/`cob=` line."""
    if body.startswith("("):
        key, _, name = body.partition(")")
        name = name.strip()
        if name:
            objects[key] = name
        return objects.get(key, "")
    return body

for line in open(path, errors="replace"):
    if line.startswith("ob="):
        current = name_of(line[3:].strip())
        continue
    if line.startswith("cob="):
        name_of(line[4:].strip())
        continue
    if line.startswith("calls="):
        after_call = True
        continue
    if line[:1].isdigit() or line[:1] in "+-*":
        fields = line.split()
        if not after_call and len(fields) >= 2 and current and current.endswith("/" + binary):
            total += int(fields[1])
        after_call = False
print(total)
EOF
}

count() {
    local system=$1 steps=$2 out
    out=$(mktemp)
    valgrind --tool=callgrind --callgrind-out-file="$out" "$swirl" bench --scenario "$system" \
        --steps "$steps" --no-split --state-cache "$states" >/dev/null 2>&1
    own_instructions "$out"
    rm -f "$out"
}

declare -A now
for s in "${SYSTEMS[@]}"; do
    # Prepared natively (under valgrind the wet states would take most of an hour).
    "$swirl" bench --scenario "$s" --steps 1 --no-split --state-cache "$states" >/dev/null
    short=$(count "$s" "$STEPS_SHORT")
    long=$(count "$s" "$STEPS_LONG")
    now[$s]=$(( (long - short) / (STEPS_LONG - STEPS_SHORT) ))
done

if [ "$accept" = 1 ]; then
    {
        echo "system,instructions_per_step"
        for s in "${SYSTEMS[@]}"; do echo "$s,${now[$s]}"; done
    } > "$BASELINE"
    echo "wrote $BASELINE:"
    cat "$BASELINE"
    exit 0
fi

[ -f "$BASELINE" ] || { echo "no baseline $BASELINE: run scripts/instruction-gate.sh --accept" >&2; exit 2; }
failed=0
printf '%-14s %14s %14s %9s\n' system baseline now change
for s in "${SYSTEMS[@]}"; do
    base=$(awk -F, -v s="$s" '$1 == s {print $2}' "$BASELINE")
    if [ -z "$base" ]; then
        printf '%-14s %14s %14s %9s\n' "$s" "-" "${now[$s]}" "new"
        failed=1
        continue
    fi
    change=$(awk -v a="$base" -v b="${now[$s]}" 'BEGIN {printf "%+.2f", 100 * (b - a) / a}')
    verdict=""
    if awk -v c="$change" -v t="$THRESHOLD_PERCENT" 'BEGIN {exit !(c > t)}'; then
        verdict="  REGRESSION (more than +$THRESHOLD_PERCENT %)"
        failed=1
    elif awk -v c="$change" 'BEGIN {exit !(c < -0.1 || c > 0.1)}'; then
        verdict="  changed"
    fi
    printf '%-14s %14s %14s %8s%%%s\n' "$s" "$base" "${now[$s]}" "$change" "$verdict"
done
if [ "$failed" = 1 ]; then
    echo "instruction gate: FAILED. If the rise is intended, run scripts/instruction-gate.sh --accept and commit $BASELINE with the change." >&2
    exit 1
fi
echo "instruction gate: passed (no rise above +$THRESHOLD_PERCENT %)"
