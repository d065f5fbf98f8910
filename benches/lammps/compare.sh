#!/usr/bin/env bash
# Side-by-side speed of swirl and LAMMPS (serial) on the identical 250-disk systems.
#
#   benches/lammps/compare.sh [STEPS] [REPEATS]     (defaults: 50000 steps, 3 repeats)
#
# For each system (random start, clustered, pressed pile, and the two wet states, which
# LAMMPS runs dry: its nearest model, the same positions and contacts without bridges) swirl
# writes its starting state as
# a LAMMPS data file (`swirl bench --lammps-data`), then the two engines run the same number
# of steps from it, alternately, REPEATS times each; the table shows the fastest run of each
# (the least disturbed by other work on the machine) and their ratio. Needs `lmp` (Debian
# package lammps; scripts/install-bench-tools.sh lammps installs it).
set -euo pipefail
cd "$(dirname "$0")/../.."
steps=${1:-50000}
repeats=${2:-3}
command -v lmp >/dev/null || { echo "lmp not found: run scripts/install-bench-tools.sh lammps" >&2; exit 1; }
cargo build --release --quiet
swirl=target/release/swirl
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
dt=$($swirl config | sed -n 's/.*dt = \([^,]*\),.*/\1/p')
skin=$($swirl config | sed -n 's/^skin = //p')   # the same neighbour skin for both engines
# Every contact parameter and the container radius from swirl's configuration: key KEY of
# section [SECTION].
value() { $swirl config | awk -v s="[$1]" -v k="$2" '$0 == s {in_s = 1; next} /^\[/ {in_s = 0} in_s && $1 == k {print $3}'; }
contact=()
for side in particle wall; do
    prefix=$([ $side = wall ] && echo w || true)
    kn=$(value $side normal_stiffness); ratio=$(value $side tangential_stiffness_ratio)
    contact+=(-var "${prefix}kn" "$kn" -var "${prefix}kt" "$(awk -v a="$kn" -v b="$ratio" 'BEGIN{printf "%.17e", a * b}')"
              -var "${prefix}gn" "$(value $side normal_damping)" -var "${prefix}gt" "$(value $side tangential_damping)"
              -var "${prefix}mu" "$(value $side friction)")
done
contact+=(-var R "$(value system container_radius)")

json_field() { sed -n "s/.*\"$1\": \([-0-9.e+]*\).*/\1/p" | head -1; }

echo "| system | contacts per disk | swirl ns/particle-step | LAMMPS ns/particle-step | LAMMPS / swirl |"
echo "|---|---|---|---|---|"
for system in random-start clustered pressed-pile wet-cluster wet-maximum; do
    case $system in
        pressed-pile) A=0; P=120; gb=5; gx=-10 ;;
        wet-maximum) A=9.5; P=55; gb=0.1; gx=0 ;;
        *) A=7; P=120; gb=0.1; gx=0 ;;
    esac
    best_swirl=""; best_lmp=""; z=""
    for r in $(seq "$repeats"); do
        out=$($swirl bench --scenario "$system" --steps "$steps" --state-cache target/bench-states \
              --lammps-data "$work/$system.data" --json)
        ns=$(echo "$out" | json_field ns_per_particle_step)
        z=$(echo "$out" | json_field mean_contacts_per_disk)
        lmp -in benches/lammps/swirl.in -log none -screen "$work/lmp.out" \
            -var data "$work/$system.data" -var steps "$steps" -var dt "$dt" \
            -var A "$A" -var P "$P" -var gb "$gb" -var gx "$gx" -var skin "$skin" "${contact[@]}" > /dev/null
        loop=$(sed -n 's/^Loop time of \([0-9.e+-]*\) on 1 procs for \([0-9]*\) steps with \([0-9]*\) atoms.*/\1 \2 \3/p' "$work/lmp.out")
        lns=$(echo "$loop" | awk '{printf "%.3f", $1 * 1e9 / ($2 * $3)}')
        best_swirl=$(awk -v a="$ns" -v b="$best_swirl" 'BEGIN{print (b == "" || a < b) ? a : b}')
        best_lmp=$(awk -v a="$lns" -v b="$best_lmp" 'BEGIN{print (b == "" || a < b) ? a : b}')
    done
    awk -v s="$system" -v z="$z" -v a="$best_swirl" -v b="$best_lmp" \
        'BEGIN{printf "| %s | %.2f | %.2f | %.1f | %.1f× |\n", s, z, a, b, b / a}'
done
echo
echo "($steps steps per run, fastest of $repeats alternating runs each; $(nproc) cores, $(sed -n 's/^model name\s*: //p' /proc/cpuinfo | head -1); $(lmp -h | sed -n 's/^Large-scale Atomic.*- \(.*\)$/LAMMPS \1/p' | head -1))"
