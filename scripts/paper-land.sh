#!/usr/bin/env bash
# Copy the finished points of a background sweep into the report and join its results.
#
#   scripts/paper-land.sh SWEEP [READINGS-ARGS...]
#
# From $SCRATCH/SWEEP (default target/records/SWEEP, where scripts/paper-queue.sh runs it)
# into reports/paper/paper/SWEEP: every finished point's folder (one with summary.json)
# without its frames (frames.txt: the order record keeps what reclassification needs), its
# pictures, checkpoint or lock; the sweep's plan.json, sweep.toml, refinement plan and
# contour (refinement.md, refinement-contour.csv) and shard results. Then `swirl merge` joins
# the shard results into results.csv and removes them, and
# `swirl sensitivity READINGS-ARGS --readings all` rewrites the sweep's readings/ folder;
# READINGS-ARGS are the folders read and any options (e.g. `reports/paper/paper/dry-maximum-fine
# reports/paper/paper/dry-damping-paper --maxima P:gamma_b`), by default the sweep's own folder.
# Unfinished points stay where they are.
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 1 ] || { sed -n 2,15p "$0"; exit 2; }
name=$1
shift
dst=reports/paper/paper/$name
[ $# -gt 0 ] || set -- "$dst"
scratch=${SCRATCH:-target/records}
src=$scratch/$name
[ -d "$src/points" ] || { echo "$src/points: no such sweep folder"; exit 2; }
cargo build --release --quiet
swirl=target/release/swirl
mkdir -p "$dst/points"
landed=0
for point in "$src"/points/*/; do
    point=${point%/}
    [ -f "$point/summary.json" ] || continue
    out=$dst/points/$(basename "$point")
    mkdir -p "$out"
    for f in "$point"/*; do
        case $(basename "$f") in
            frames.txt | *.png | checkpoint.swirl | .swirl-lock) ;;
            *) cp "$f" "$out/" ;;
        esac
    done
    landed=$((landed + 1))
done
for f in plan.json sweep.toml refinement.md refinement-contour.csv "$src"/results*.csv; do
    f=$(basename "$f")
    [ -f "$src/$f" ] && cp "$src/$f" "$dst/"
done
# An unfinished sweep merges what is finished and says which points are missing.
if ! why=$("$swirl" merge "$dst" 2>&1); then
    case $why in
        *"have no results yet"*) echo "$why" ;;
        *) echo "$why" >&2; exit 1 ;;
    esac
fi
rm -f "$dst"/results-shard-*.csv
"$swirl" sensitivity "$@" --readings all --out "$dst/readings"
echo "$dst: $landed finished points"
