#!/usr/bin/python3
"""What still moves in a LAMMPS trajectory of a relaxing sheet (docs/validation/medium-rung.md).

usage: scripts/atomistic_motion.py TRAJ.dump [--from-step N] [--contact-z A] [--json FILE]

Reads the dump with ase (format lammps-dump-text; the columns id x y z are needed) and, for each
pair of consecutive frames, prints:
  step         the later frame's timestep
  max_disp     largest atom displacement relative to the sheet's centre of mass, A (what the
               deck's relaxation criterion measures, here over the dump interval)
  rot_mdeg     rigid rotation about z between the frames (Kabsch fit of the xy positions),
               millidegrees; a frictionless wall lets the whole sheet turn
  max_nonrigid largest displacement left after removing that rigid motion, A
  moving       atoms moving more than half of max_nonrigid, and their bounding box (x, y, A) and
               mean |dz| (A): where the motion is
  contact      fraction of atoms below --contact-z (A; default 2.0, the lowest-atom test of the
               protocol's contact stage)
Frames must hold the same atoms (sorted by id here). Exit status 2 on a dump without id x y z.
"""
import argparse
import json
import sys

import numpy as np
from ase.io import read


def kabsch_2d(p, q):
    """Rotation angle (rad) of the best rigid fit q ~ R p + t of two centred xy point sets."""
    h = p.T @ q
    return np.arctan2(h[0, 1] - h[1, 0], h[0, 0] + h[1, 1])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dump")
    ap.add_argument("--from-step", type=int, default=0, help="skip frames before this timestep")
    ap.add_argument("--contact-z", type=float, default=2.0, help="contact height, A")
    ap.add_argument("--json", help="also write the rows to this JSON file")
    a = ap.parse_args()

    frames = read(a.dump, format="lammps-dump-text", index=":")
    with open(a.dump) as f:
        steps = []
        line = f.readline()
        while line:
            if line.startswith("ITEM: TIMESTEP"):
                steps.append(int(f.readline()))
            line = f.readline()
    if len(steps) != len(frames):
        print(f"{a.dump}: {len(frames)} frames read but {len(steps)} TIMESTEP items", file=sys.stderr)
        return 2
    rows = []
    prev = None
    for step, atoms in zip(steps, frames):
        if step < a.from_step:
            continue
        x = atoms.get_positions()
        if prev is not None:
            p = prev - prev.mean(axis=0)
            q = x - x.mean(axis=0)
            disp = np.linalg.norm(q - p, axis=1)
            theta = kabsch_2d(p[:, :2], q[:, :2])
            c, s = np.cos(theta), np.sin(theta)
            p_rot = p.copy()
            p_rot[:, 0] = c * p[:, 0] - s * p[:, 1]
            p_rot[:, 1] = s * p[:, 0] + c * p[:, 1]
            resid = np.linalg.norm(q - p_rot, axis=1)
            big = resid > 0.5 * resid.max()
            row = {
                "step": step,
                "max_disp_A": float(disp.max()),
                "rotation_mdeg": float(np.degrees(theta) * 1e3),
                "max_nonrigid_A": float(resid.max()),
                "moving_atoms": int(big.sum()),
                "moving_x_A": [float(x[big, 0].min()), float(x[big, 0].max())],
                "moving_y_A": [float(x[big, 1].min()), float(x[big, 1].max())],
                "moving_mean_abs_dz_A": float(np.abs(q[big, 2] - p[big, 2]).mean()),
                "contact_fraction": float((x[:, 2] < a.contact_z).mean()),
            }
            rows.append(row)
            print(f"step {step:7d}  max_disp {row['max_disp_A']:.3f}  rot {row['rotation_mdeg']:+.2f} mdeg  "
                  f"max_nonrigid {row['max_nonrigid_A']:.3f}  moving {row['moving_atoms']:5d} atoms "
                  f"x {row['moving_x_A'][0]:.0f}..{row['moving_x_A'][1]:.0f} y {row['moving_y_A'][0]:.0f}.."
                  f"{row['moving_y_A'][1]:.0f} |dz| {row['moving_mean_abs_dz_A']:.3f}  "
                  f"contact {row['contact_fraction']:.3f}")
        prev = x
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"format": "delam-atomistic-motion", "version": 1, "dump": a.dump, "rows": rows}, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
