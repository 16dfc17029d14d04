#!/usr/bin/python3
"""Read LAMMPS dumps with MDAnalysis and ase, for delam's reader cross-validation tests.

    reference_readers.py SPEC.json OUT.json
SPEC: [{"file": ..., "reader": "mdanalysis"|"ase", "convention": MDAnalysis lammps_coordinate_convention,
        "unwrap": bool, "frame": int}]
OUT: [{"ids": [...], "positions": [[x, y, z], ...]}] sorted by atom id, same order as SPEC.
"""
import json
import sys
import warnings

warnings.filterwarnings("ignore")
import numpy as np


def read_mda(item):
    import MDAnalysis as mda
    u = mda.Universe(item["file"], format="LAMMPSDUMP", topology_format="LAMMPSDUMP",
                     lammps_coordinate_convention=item.get("convention", "auto"),
                     unwrap_images=item.get("unwrap", False))
    u.trajectory[item.get("frame", -1)]
    # DumpReader sorts positions by id; the topology keeps the order of the first frame.
    ids = np.sort(u.atoms.ids.astype(int))
    return ids, u.trajectory.ts.positions.astype(float)


def read_ase(item):
    import ase.io
    atoms = ase.io.read(item["file"], format="lammps-dump-text", index=item.get("frame", -1))
    n = len(atoms)
    return np.arange(1, n + 1), atoms.get_positions()


def main():
    spec = json.load(open(sys.argv[1]))
    out = []
    for item in spec:
        ids, pos = (read_mda if item["reader"] == "mdanalysis" else read_ase)(item)
        out.append({"ids": [int(i) for i in ids], "positions": pos.tolist()})
    json.dump(out, open(sys.argv[2], "w"))


if __name__ == "__main__":
    main()
