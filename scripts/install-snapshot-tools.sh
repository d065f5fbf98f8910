#!/usr/bin/env bash
# The Python readers that swirl's snapshots are checked against: ASE (the acceptance test
# tests/acceptance/xyz.rs reads a snapshot with it when it is installed) and OVITO
# (scripts/check-ovito.py). Only PyPI is needed.
set -euo pipefail
python3 -m pip install --quiet ase ${1:-ovito}
