#!/usr/bin/env bash
# Every committed snapshot of reports/paper/paper under the four instantaneous readings of the
# classification (docs/MODEL.md): fractions, hexagonal clusters and the radial profile about the
# disks' centroid (5 rings), one row per snapshot and reading.
#
#   scripts/snapshot-readings.sh [OUT.csv]      # default reports/paper/paper/snapshot-readings.csv
#
# The verdicts' pictures under every reading (validation/paper/criteria.md, "Every verdict under
# every reading") are read from this table. It runs nothing but `swirl analyze`.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ -z "${SWIRL:-}" ]; then
    cargo build --release --quiet
    SWIRL=target/release/swirl
fi
out=${1:-reports/paper/paper/snapshot-readings.csv}
readings="coordination q6-value nearest two-stage"
tmp=$(mktemp)
trap 'rm -f "$tmp"' EXIT
echo "sweep,point,cycle,reading,disks,hexagonal,square,disordered,largest_hexagonal_cluster,hexagonal_clusters_of_3_or_more,ring_f_hex,ring_non_rigid_speed,drive_speed" > "$tmp"
for file in reports/paper/paper/*/points/*/snapshot-cycle-*.xyz; do
    dir=$(dirname "$file")
    point=$(basename "$dir")
    sweep=$(basename "$(dirname "$(dirname "$dir")")")
    cycle=$(basename "$file" .xyz)
    cycle=$((10#${cycle#snapshot-cycle-}))
    # The drive speed A ω = 2π A / P from the point's configuration (its [drive] section).
    speed=$(awk -F' *= *' '/^\[/{s=$0} s=="[drive]" && $1=="amplitude"{a=$2} s=="[drive]" && $1=="period"{p=$2}
        END{printf "%.6f", 2*3.141592653589793*a/p}' "$dir/config.toml")
    for reading in $readings; do
        fractions=$("$SWIRL" analyze "$file" --reading "$reading" | head -n 1)
        clusters=$("$SWIRL" analyze "$file" --reading "$reading" --clusters | grep "^hexagonal," || true)
        radial=$("$SWIRL" analyze "$file" --reading "$reading" --radial 5 --about cluster | grep -v '^#' | tail -n +2)
        echo "$fractions" | sed -n 's/^# \([0-9]*\) disks: .*(\([0-9]*\) hexagonal).*(\([0-9]*\) square), \([0-9]*\) disordered$/\1 \2 \3 \4/p' |
            while read -r n h s d; do
                largest=$(echo "$clusters" | cut -d, -f4)
                ge3=$(echo "$clusters" | cut -d, -f5 | tr ' ' '\n' | awk '$1 >= 3' | wc -l)
                rings=$(echo "$radial" | cut -d, -f5 | paste -sd' ')
                speeds=$(echo "$radial" | cut -d, -f8 | paste -sd' ')
                echo "$sweep,$point,$cycle,$reading,$n,$h,$s,$d,${largest:-0},$ge3,$rings,$speeds,$speed"
            done
    done
done >> "$tmp"
chmod 644 "$tmp"
mv "$tmp" "$out"
echo "wrote $out ($(($(wc -l < "$out") - 1)) rows)"
