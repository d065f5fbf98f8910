#!/usr/bin/env bash
# The paper-fidelity evidence of reports/paper/README.md (100 cycles averaged over the last 80,
# dt = t_c/50 unless a file varies it, three seeds), in the order the verdicts need it, then the
# verdict tables under the three classification rules.
#
#   scripts/paper-evidence.sh [JOBS] [SWEEP...]
#   scripts/paper-evidence.sh --estimate [SWEEP...]   # what each costs and what is left; runs nothing
#
# (The estimate counts the first four sweeps below in full: their results.csv is committed,
# their points are not, so they would run again.)
# With SWEEP names (validation/paper/SWEEP.toml) only those run, in that order; two copies of
# the script with JOBS = 1 on different sweeps keep both cores busy when a sweep has a single
# point.
#
# Finished points are kept and interrupted ones continue from their checkpoints (every 10
# cycles), so the script can be stopped (Ctrl-C, SIGTERM) and started again at any time. The
# whole list is about 30 core-hours (the sum of the sweeps' `--estimate`); each sweep prints
# its estimate before it starts. The points' small files (summary, checkpoint, snapshots) are
# committed, so a fresh checkout keeps what is finished; the first four sweeps (dry-maximum,
# wet-maximum, wet-readings, wet-snapshots) ran before that and would run again in full.
# A sweep's rule tables (its rules/ and readings/ folders) are rewritten only where every
# point's frames or order record are here; the frames are not committed, the records are.
set -uo pipefail
cd "$(dirname "$0")/.."
if [ -z "${SWIRL:-}" ]; then
    cargo build --release --quiet || exit 1
    SWIRL=target/release/swirl
fi
out=reports/paper/paper
all="dry-maximum wet-maximum wet-readings wet-snapshots wet-at-dry-maximum convergence
     dry-disordered wet-long dry-snapshots wet-readings-weak wet-damping-paper dry-at-wet-maximum
     dry-snapshots-fig5 dry-maximum-fine wet-surface dry-damping-paper dry-filling-paper wet-band
     wet-damping-seeds"
if [ "${1:-}" = "--estimate" ]; then
    shift
    for name in ${*:-$all}; do
        "$SWIRL" sweep "validation/paper/$name.toml" --fidelity paper --estimate --out "$out/$name" ||
            exit 1
    done | tee /dev/stderr | sed -n 's/.*still to run (about \([0-9.]*\) core-hours)$/\1/p' |
        awk '{ left += $1 } END { printf "still to run in all: about %.1f core-hours\n", left }'
    exit
fi
jobs=${1:-$(nproc)}
shift $(( $# > 0 ? 1 : 0 ))
sweeps=${*:-$all}
rules() {
    "$SWIRL" sensitivity "$@" --cutoffs 1.2 --windows 0.03,0.07 --min-neighbors 3 \
        --hexagonal-min-neighbors 3,6 --square-exactly-four false,true
}
# The points of sweep folder $1 with neither frames nor an order record here (a fresh
# checkout has the records, where they were made, not the frames): their rule tables are kept
# as committed, not rewritten.
frames_missing() {
    tail -n +2 "$1/results.csv" 2>/dev/null | cut -d, -f2 | while read -r point; do
        [ -s "$1/points/$point/frames.txt" ] || [ -s "$1/points/$point/order-record.bin" ] ||
            echo "$point"
    done
}
status=0
for name in $sweeps; do
    # Each sweep's output is appended to its folder's run.log, which is committed with it.
    mkdir -p "$out/$name"
    "$SWIRL" sweep "validation/paper/$name.toml" --fidelity paper --jobs "$jobs" \
        --checkpoint-every 10 --out "$out/$name" 2>&1 | tee -a "$out/$name/run.log" || status=1
    "$SWIRL" plot "$out/$name" 2>&1 | tee -a "$out/$name/run.log" || status=1
    # The sweep's points under every rule, kept in its folder: the frames they are computed
    # from stay in the points' folders, which are not committed.
    if [ -z "$(frames_missing "$out/$name")" ]; then
        rules "$out/$name" --out "$out/$name/rules" 2>&1 | tee -a "$out/$name/run.log" || status=1
        # The five readings of the paper's classification text (docs/MODEL.md).
        "$SWIRL" sensitivity "$out/$name" --readings all --out "$out/$name/readings" 2>&1 |
            tee -a "$out/$name/run.log" || status=1
    else
        echo "keeping $out/$name/rules: some points have neither frames nor an order record here"
    fi
done
[ "$sweeps" = "$all" ] || exit $status
# Every finished point under the default rule and the earlier ±0.03 and ±0.07 rules (and the
# five mixtures of their parts): reports/paper/paper/rules/{README.md,points.csv,states.csv}.
dirs=()
for name in $sweeps; do
    [ -f "$out/$name/results.csv" ] || continue
    if [ -n "$(frames_missing "$out/$name")" ]; then
        echo "keeping $out/rules: $name's frames are not all here"
        exit $status
    fi
    dirs+=("$out/$name")
done
rules "${dirs[@]}" --out "$out/rules" || status=1
exit $status
