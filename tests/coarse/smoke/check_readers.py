#!/usr/bin/python3
"""Check that ase and MDAnalysis (Debian's) read a LAMMPS data file and a text dump that delam
wrote, with the right atom count and positions.

usage: check_readers.py EXPECTED.csv [--data FILE.data --style STYLE] [--dump FILE.dump]
EXPECTED.csv: id,x,y,z per atom (A), the positions delam meant to write.
"""
import argparse
import sys
import warnings

import numpy as np

warnings.filterwarnings("ignore")


def fail(msg):
    print(f"FAIL: {msg}")
    sys.exit(1)


def compare(label, got_ids, got_xyz, expected, tol=1e-6):
    ids = expected[:, 0].astype(np.int64)
    if len(got_ids) != len(ids):
        fail(f"{label}: {len(got_ids)} atoms, expected {len(ids)}")
    order = np.argsort(got_ids)
    got_ids, got_xyz = np.asarray(got_ids)[order], np.asarray(got_xyz)[order]
    if not np.array_equal(got_ids, np.sort(ids)):
        fail(f"{label}: atom ids differ")
    want = expected[np.argsort(ids), 1:4]
    err = np.abs(got_xyz - want).max()
    if not err < tol:
        fail(f"{label}: positions differ by up to {err:.3g} A")
    print(f"ok: {label}: {len(ids)} atoms, max |dx| {err:.2e} A")


def box_lo_of_dump(path):
    with open(path) as f:
        lines = f.readlines()
    i = next(k for k, l in enumerate(lines) if l.startswith("ITEM: BOX BOUNDS"))
    return np.array([float(lines[i + 1 + d].split()[0]) for d in range(3)])


def main():
    p = argparse.ArgumentParser()
    p.add_argument("expected")
    p.add_argument("--data")
    p.add_argument("--style", default="molecular")
    p.add_argument("--dump")
    a = p.parse_args()
    expected = np.loadtxt(a.expected, delimiter=",", ndmin=2)

    import ase.io
    import MDAnalysis as mda

    if a.data:
        # ase maps LAMMPS type numbers to atomic numbers unless told: type 1 -> carbon.
        atoms = ase.io.read(a.data, format="lammps-data", style=a.style, Z_of_type={1: 6, 2: 14}, units="metal")
        compare("ase lammps-data", atoms.arrays["id"], atoms.get_positions(), expected)
        styles = {"molecular": "id resid type x y z", "full": "id resid type charge x y z", "atomic": "id type x y z"}
        u = mda.Universe(a.data, format="DATA", atom_style=styles[a.style])
        compare("MDAnalysis DATA", u.atoms.ids, u.atoms.positions.astype(float), expected, tol=1e-3)  # float32
    if a.dump:
        frames = ase.io.read(a.dump, format="lammps-dump-text", index=":")
        last = frames[-1]
        # ase sorts dump atoms by id (order=True) and does not keep the id column.
        ids = last.arrays["id"] if "id" in last.arrays else np.sort(expected[:, 0].astype(np.int64))
        compare("ase lammps-dump-text", ids, last.get_positions(), expected)
        u = mda.Universe(a.dump, format="LAMMPSDUMP")
        u.trajectory[-1]
        # MDAnalysis shifts dump coordinates so that the box starts at the origin.
        lo = box_lo_of_dump(a.dump)
        compare("MDAnalysis LAMMPSDUMP", u.atoms.ids, u.atoms.positions.astype(float) + lo, expected, tol=1e-3)


if __name__ == "__main__":
    main()
