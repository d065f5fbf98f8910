#!/usr/bin/env bash
# Run a queue of paper-fidelity sweep slices in the background, a few at a time, niced.
#
#   scripts/paper-queue.sh QUEUE [WORKERS]     # WORKERS: default the number of cores
#   scripts/paper-queue.sh --resume [WORKERS]  # after the machine stopped the queue: the
#                                              # slices it was running, then those left
#   ... --until TIME                           # with either: start a slice only if it ends
#                                              # before TIME by the cost model
#
# QUEUE holds one slice per line, run in order as workers free up:
#
#   SWEEP K N          # shard K of N of validation/paper/SWEEP.toml (N = its point count
#                      # runs one point per line, so the workers never wait for each other)
#   SWEEP refine K N   # shard K of N of the refinement's current round (--refine; the round
#                      # and its point count: swirl sweep SWEEP.toml --refine --estimate)
#   SWEEP records K N  # shard K of N rerun for the order records of committed points that
#                      # have none: the committed points are not copied in, and
#                      # scripts/paper-records.sh --no-run SWEEP then checks each rerun's
#                      # checksum and copies its record
#   # a comment        # and blank lines are skipped
#
# Every slice runs with --fidelity paper --jobs 1 --checkpoint-every 10 into
# $SCRATCH/SWEEP (default target/records/SWEEP), with a copy of the binary taken at the start
# ($SCRATCH/swirl.bin), so that rebuilding the project does not change a running study.
# Before the first slice of a sweep runs, the points already committed under
# reports/paper/paper/SWEEP/points/ are copied into its scratch folder: they count as
# finished and are not run again. An interrupted point continues from its checkpoint when
# the same command runs again. The log is $SCRATCH/queue.log; scripts/paper-land.sh SWEEP
# copies the finished points into the report.
#
# --resume rebuilds the queue from the scratch folder of a queue that was stopped (a reboot,
# a killed shell): first every slice whose last line in the log is its start (it was running;
# its point continues from its checkpoint), then the lines still in $SCRATCH/queue.pending.
# A slice that ended with an error is not retried; the log says which.
#
# --until TIME (what `date -d` reads: "15:30", "2026-12-24 15:30") suits a machine or an
# allocation that ends at a known time: a worker takes the first pending slice whose cost by
# the cost model (`swirl sweep ... --estimate`: its core-hours still to run, one core each)
# ends before TIME, and stops when none does, so no point is left half run when the machine
# goes. The slices that did not fit stay in $SCRATCH/queue.pending for a later --resume.
set -uo pipefail
cd "$(dirname "$0")/.."
deadline=
positional=()
while [ $# -gt 0 ]; do
    case $1 in
        --until)
            [ $# -ge 2 ] && deadline=$(date -d "$2" +%s 2>/dev/null) || {
                echo "--until: want a time that date -d reads (\"15:30\", \"2026-12-24 15:30\"), got '${2:-}'"
                exit 2
            }
            shift 2 ;;
        *) positional+=("$1"); shift ;;
    esac
done
set -- "${positional[@]+"${positional[@]}"}"
[ $# -ge 1 ] || { sed -n 2,42p "$0"; exit 2; }
queue_file=$1
workers=${2:-$(nproc)}
scratch=${SCRATCH:-target/records}
log=$scratch/queue.log
pending=$scratch/queue.pending
if [ "$queue_file" = --resume ]; then
    [ -f "$log" ] && [ -f "$pending" ] || {
        echo "--resume: no stopped queue in $scratch (want $log and $pending)"
        exit 2
    }
    # The slices whose last line in the log is their start, in the order they started: a
    # log line reads "TIME start|end SWEEP [refine |records ]K/N[ (exit RC)]".
    queue_file=$scratch/queue.resumed
    {
        sed -nE 's/^[^ ]+ (start|end) (.*[^ ]) ([0-9]+)\/([0-9]+)( \(exit [0-9]+\))?$/\1 \2 \3 \4/p' "$log" |
            awk '{ key = $0; sub(/^[a-z]+ /, "", key); last[key] = $1; if (!(key in first)) order[++n] = key; first[key] = 1 }
                 END { for (i = 1; i <= n; i++) if (last[order[i]] == "start") print order[i] }'
        cat "$pending"
    } > "$queue_file"
    echo "resuming $(wc -l < "$queue_file") slices ($queue_file)"
fi
[ -f "$queue_file" ] || { echo "$queue_file: no such queue file"; exit 2; }
mkdir -p "$scratch"
cargo build --release --quiet || exit 1
cp target/release/swirl "$scratch/swirl.bin"
swirl=$scratch/swirl.bin
grep -vE '^[[:space:]]*(#|$)' "$queue_file" > "$pending"

# Copy the committed points of SWEEP into its scratch folder, once.
seed_scratch() {
    local name=$1 point
    [ -d "reports/paper/paper/$name/points" ] || return 0
    for point in reports/paper/paper/"$name"/points/*/; do
        point=${point%/}
        [ -f "$point/summary.json" ] || continue
        local dest=$scratch/$name/points/$(basename "$point")
        [ -f "$dest/summary.json" ] && continue
        mkdir -p "$dest" && cp "$point"/* "$dest/"
    done
}

# The sweep options of a queue line: sets name, k, n, refine, seed and kind; false when the
# line is not "SWEEP [refine|records] K N" of a sweep file that exists.
parse_slice() {
    local rest
    read -r name k n rest <<<"$1"
    refine= seed=1 kind=
    case $k in
        refine) refine=--refine kind="refine " k=$n n=$rest ;;
        records) seed=0 kind="records " k=$n n=$rest ;;
    esac
    [ -f "validation/paper/$name.toml" ] && [ -n "$n" ]
}

# Whether a queue line ends before the deadline (always, without one) by the cost model.
fits_deadline() {
    [ -n "$deadline" ] || return 0
    local name k n refine seed kind hours
    parse_slice "$1" || return 0
    # The committed points count as finished in the estimate, as they will in the run.
    [ $seed = 1 ] && ( flock 8; seed_scratch "$name" ) 8>"$scratch/seed.lock"
    hours=$("$swirl" sweep "validation/paper/$name.toml" $refine --fidelity paper \
        --shard "$k/$n" --out "$scratch/$name" --estimate 2>/dev/null |
        sed -nE -e 's/.*about ([0-9.]+) core-hours still to run.*/\1/p' \
            -e 's/.*still to run \(about ([0-9.]+) core-hours\).*/\1/p' | tail -n 1)
    [ -n "$hours" ] || return 0
    awk -v h="$hours" -v now="$(date +%s)" -v end="$deadline" 'BEGIN { exit !(now + h * 3600 <= end) }'
}

# Take the first pending line (with --until, the first that ends before it), under a lock;
# empty when none is left.
next_slice() {
    (
        flock 9
        local i=0 line
        while IFS= read -r line; do
            i=$((i + 1))
            if fits_deadline "$line"; then
                printf '%s\n' "$line"
                sed -i "${i}d" "$pending"
                exit 0
            fi
        done < "$pending"
        [ -s "$pending" ] && echo "$(date -u +%FT%TZ) a worker stops: no pending slice ends before $(date -u -d "@$deadline" +%FT%TZ) by the cost model" >>"$log"
        exit 0
    ) 9>"$pending.lock"
}

worker() {
    local line name k n refine seed kind
    while line=$(next_slice) && [ -n "$line" ]; do
        if ! parse_slice "$line"; then
            echo "$(date -u +%FT%TZ) skipped: '$line' (want: SWEEP [refine|records] K N)" >>"$log"
            continue
        fi
        [ $seed = 1 ] && ( flock 8; seed_scratch "$name" ) 8>"$scratch/seed.lock"
        echo "$(date -u +%FT%TZ) start $name $kind$k/$n" >>"$log"
        nice -n 10 "$swirl" sweep "validation/paper/$name.toml" $refine --fidelity paper \
            --jobs 1 --checkpoint-every 10 --shard "$k/$n" --out "$scratch/$name" >>"$log" 2>&1
        local rc=$?
        echo "$(date -u +%FT%TZ) end $name $kind$k/$n (exit $rc)" >>"$log"
    done
}

for _ in $(seq "$workers"); do
    worker &
done
wait
