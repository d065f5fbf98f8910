#!/usr/bin/env bash
# Order records for committed paper-fidelity points that were run before points kept them.
#
#   scripts/paper-records.sh [--jobs J] SWEEP...      # SWEEP: a name in validation/paper/
#   scripts/paper-records.sh --no-run SWEEP...        # only compare and copy what the scratch
#                                                     # folder already holds (e.g. from shards)
#
# Each sweep is rerun at this revision into a scratch folder ($SCRATCH/SWEEP, default
# target/records/SWEEP; finished points there are kept, interrupted ones continue), each
# point's checksum is compared with the committed results.csv, and only where they agree (the
# same trajectory, bit for bit) is the point's order-record.bin copied into
# reports/paper/paper/SWEEP/points/POINT/, with its small files (summary, configuration, time
# series, snapshots) where the committed folder lacks them. A point whose checksum differs is reported and left without a record.
set -uo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)
run=1
if [ "${1:-}" = "--jobs" ]; then jobs=$2; shift 2; fi
if [ "${1:-}" = "--no-run" ]; then run=0; shift; fi
[ $# -gt 0 ] || { sed -n 2,12p "$0"; exit 2; }
if [ -z "${SWIRL:-}" ]; then
    cargo build --release --quiet || exit 1
    SWIRL=target/release/swirl
fi
scratch=${SCRATCH:-target/records}
status=0
for name in "$@"; do
    committed=reports/paper/paper/$name
    [ -f "$committed/results.csv" ] || { echo "$committed/results.csv: no committed results"; status=1; continue; }
    if [ $run = 1 ]; then
        "$SWIRL" sweep "validation/paper/$name.toml" --fidelity paper --jobs "$jobs" \
            --checkpoint-every 10 --out "$scratch/$name" || { status=1; continue; }
    fi
    tail -n +2 "$committed/results.csv" | while IFS=, read -r _ point rest; do
        sum=${rest##*,}
        new=$scratch/$name/points/$point
        got=$(sed -n 's/.*"checksum": "\([0-9a-f]*\)".*/\1/p' "$new/summary.json" 2>/dev/null)
        if [ -z "$got" ] && [ $run = 0 ]; then
            continue
        fi
        if [ "$got" != "$sum" ]; then
            echo "$name/$point: checksum ${got:-missing} differs from the committed $sum; no record"
            continue
        fi
        [ -f "$new/order-record.bin" ] || { echo "$name/$point: no record in $new"; continue; }
        mkdir -p "$committed/points/$point"
        cp "$new/order-record.bin" "$committed/points/$point/"
        for f in summary.json config.toml timeseries.csv "$new"/*.xyz; do
            f=$(basename "$f")
            [ -e "$committed/points/$point/$f" ] || cp "$new/$f" "$committed/points/$point/"
        done
        echo "$name/$point: checksum agrees; record $(stat -c %s "$new/order-record.bin") bytes"
    done
done
exit $status
