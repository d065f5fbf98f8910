#!/usr/bin/env python3
"""Open a swirl run folder's snapshot and trajectory with OVITO's Python module and check
that OVITO reads what swirl wrote: Radius, Velocity (3 components), Angular Velocity with
the spin in z, an integer class it can colour by, and every trajectory frame.

    swirl run --cycles 2 --trajectory 4 --out out
    python3 scripts/check-ovito.py out          # pip install ovito (scripts/install-snapshot-tools.sh)
"""
import glob
import os
import sys

from ovito.io import import_file


def columns(path):
    """swirl's own columns of the first disk of a frame, by name."""
    with open(path) as f:
        f.readline()
        header = f.readline()
        row = f.readline().split()
    spec = header.split("Properties=")[1].split()[0].split(":")
    names, col = {}, 0
    for name, _kind, count in zip(spec[0::3], spec[1::3], spec[2::3]):
        names[name] = [row[col + k] for k in range(int(count))]
        col += int(count)
    return names


def main(run_dir):
    snapshots = sorted(glob.glob(os.path.join(run_dir, "snapshot-cycle-*.xyz")))
    assert snapshots, f"no snapshot in {run_dir}"
    data = import_file(snapshots[-1]).compute(0)
    p = data.particles
    written = columns(snapshots[-1])
    checks = {
        "Radius": (p["Radius"][0], float(written["radius"][0])),
        "Velocity x": (p["Velocity"][0][0], float(written["velo"][0])),
        "Velocity y": (p["Velocity"][0][1], float(written["velo"][1])),
        "Angular Velocity z (spin)": (p["Angular Velocity"][0][2], float(written["omega"][2])),
        "Angular Velocity x": (p["Angular Velocity"][0][0], 0.0),
        "class (integer)": (int(p["class"][0]), int(written["class"][0])),
    }
    failed = False
    for name, (read, wrote) in checks.items():
        ok = read == wrote
        failed |= not ok
        print(f"{'ok  ' if ok else 'FAIL'} {name}: OVITO read {read!r}, swirl wrote {wrote!r}")
    trajectory = os.path.join(run_dir, "trajectory.xyz")
    if os.path.exists(trajectory):
        frames = import_file(trajectory).source.num_frames
        count = sum(1 for line in open(trajectory) if "Properties=" in line)
        ok = frames == count
        failed |= not ok
        print(f"{'ok  ' if ok else 'FAIL'} trajectory: OVITO sees {frames} frames of {count}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "out"))
