#!/usr/bin/env python3
"""Open a swirl run folder's snapshot and trajectory with OVITO's Python module and check
that OVITO reads what swirl wrote: Position, Radius, Velocity (3 components), Angular
Velocity with the spin in z, an integer class it can colour by, the frame the positions are
in (the `frame` key, which OVITO keeps as an attribute), every trajectory frame, and, for a
run written in the container's frame, the container's outline (`container.xyz`): a ring of
markers at the container's radius about the origin.

    swirl run --cycles 2 --trajectory 4 --out out
    swirl run --cycles 2 --set output.frame=container --out out-container
    python3 scripts/check-ovito.py out out-container   # scripts/install-snapshot-tools.sh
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
    key = header_keys(snapshots[-1])
    checks = {
        "Position x": (p["Position"][0][0], float(written["pos"][0])),
        "Position y": (p["Position"][0][1], float(written["pos"][1])),
        "frame (attribute)": (data.attributes.get("frame"), key["frame"]),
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
    outline = os.path.join(run_dir, "container.xyz")
    if os.path.exists(outline):
        ring = import_file(outline).compute(0).particles
        radius = float(header_keys(outline)["container_radius"])
        distances = [(x * x + y * y) ** 0.5 for x, y, _ in ring["Position"]]
        # The ring is written to six decimals: each marker within 1e-6 of the radius.
        ok = len(distances) > 0 and all(abs(d - radius) < 1e-6 for d in distances)
        failed |= not ok
        print(
            f"{'ok  ' if ok else 'FAIL'} container outline: {len(distances)} markers at "
            f"{min(distances):.6f}-{max(distances):.6f} from the origin, radius {radius}"
        )
    return 1 if failed else 0


def header_keys(path):
    """The key=value pairs of a frame's comment line (quoted values unquoted)."""
    import shlex

    with open(path) as f:
        f.readline()
        header = f.readline()
    return dict(item.split("=", 1) for item in shlex.split(header) if "=" in item)


if __name__ == "__main__":
    folders = sys.argv[1:] or ["out"]
    sys.exit(max(main(folder) for folder in folders))
