#!/usr/bin/env bash
# Installs what the performance comparisons need beyond the Rust toolchain:
#   valgrind  - instruction-count benches (iai-callgrind)
#   lammps    - the peer engine of benches/lammps/compare.sh
#   iai-callgrind-runner - the runner binary matching the iai-callgrind crate version
# Usage: scripts/install-bench-tools.sh   (uses sudo when not root)
set -euo pipefail
SUDO=""
if [ "$(id -u)" != 0 ]; then SUDO="sudo"; fi
if ! command -v valgrind >/dev/null || ! command -v lmp >/dev/null; then
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq valgrind lammps
fi
version=$(sed -n 's/^iai-callgrind = { version = "=\([0-9.]*\)".*/\1/p' "$(dirname "$0")/../Cargo.toml")
if ! iai-callgrind-runner --version 2>/dev/null | grep -q "$version"; then
    cargo install --locked iai-callgrind-runner --version "$version"
fi
