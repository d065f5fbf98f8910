#!/usr/bin/env bash
# Installs what the performance comparisons need beyond the Rust toolchain, only what is
# asked for (all three by default):
#   valgrind  - instruction-count benches (iai-callgrind), with iai-callgrind-runner, the
#               runner binary matching the iai-callgrind crate version
#   callgrind - valgrind alone, for the regression gate (scripts/instruction-gate.sh)
#   lammps    - the peer engine of benches/lammps/compare.sh and of the physics cross-check
#               (tests/acceptance/lammps.rs, swirl cross-check)
# Usage: scripts/install-bench-tools.sh [valgrind] [callgrind] [lammps]   (sudo when not root)
set -euo pipefail
want=("$@")
[ ${#want[@]} -eq 0 ] && want=(valgrind lammps)
SUDO=""
if [ "$(id -u)" != 0 ]; then SUDO="sudo"; fi
packages=()
for tool in "${want[@]}"; do
    case "$tool" in
        valgrind | callgrind) command -v valgrind >/dev/null || packages+=(valgrind) ;;
        lammps) command -v lmp >/dev/null || packages+=(lammps) ;;
        *) echo "unknown tool '$tool' (valgrind, callgrind or lammps)" >&2; exit 2 ;;
    esac
done
if [ ${#packages[@]} -gt 0 ]; then
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${packages[@]}"
fi
if [[ " ${want[*]} " == *" valgrind "* ]]; then
    version=$(sed -n 's/^iai-callgrind = { version = "=\([0-9.]*\)".*/\1/p' "$(dirname "$0")/../Cargo.toml")
    if ! iai-callgrind-runner --version 2>/dev/null | grep -q "$version"; then
        cargo install --locked iai-callgrind-runner --version "$version"
    fi
fi
