#!/usr/bin/python3
"""Every data and dump file of `delam atomistic` read by ase and MDAnalysis (issue 3).

Usage: check_files.py DELAM SOURCE_DIR WORK_DIR
Generates and runs the tiny scenarios (model A open and periodic, model B open) with the delam
CLI, then reads start.data, final.data, final.dump and traj.dump with ase.io.read
(lammps-data / lammps-dump-text) and MDAnalysis (DATA / LAMMPSDUMP), and checks atom counts,
types and positions against the files' own text and against the lattice in setup.json.
Run with /usr/bin/python3 (Debian's python3-ase and python3-mdanalysis). Exit status 0 = pass.
"""
import json
import math
import os
import shutil
import subprocess
import sys
import warnings

import numpy as np

warnings.filterwarnings("ignore")  # MDAnalysis warns about missing masses/elements
import ase.data  # noqa: E402
import ase.io  # noqa: E402
import MDAnalysis as mda  # noqa: E402

FAILURES = []


def check(condition, what):
    print(("ok   " if condition else "FAIL ") + what)
    if not condition:
        FAILURES.append(what)


def raw_data(path):
    """(ids, types, positions) from the Atoms section of a LAMMPS data file, parsed by hand."""
    lines = open(path).read().split("\n")
    n = next(int(l.split()[0]) for l in lines[1:] if l.strip().endswith(" atoms"))
    start = next(i for i, l in enumerate(lines) if l.startswith("Atoms"))
    rows = [l.split("#")[0].split() for l in lines[start + 1:] if l.split("#")[0].strip()][:n]
    rows = sorted(rows, key=lambda r: int(r[0]))
    ids = np.array([int(r[0]) for r in rows])
    types = np.array([int(r[1]) for r in rows])
    x = np.array([[float(v) for v in r[2:5]] for r in rows])
    return ids, types, x


def raw_dump(path):
    """Frames of a LAMMPS text dump: list of (timestep, box lo, columns, rows)."""
    lines = open(path).read().split("\n")
    frames, i = [], 0
    while i < len(lines):
        if lines[i].startswith("ITEM: TIMESTEP"):
            step, n = int(lines[i + 1]), int(lines[i + 3])
            lo = [float(lines[i + 5 + k].split()[0]) for k in range(3)]
            cols = lines[i + 8].split()[2:]
            rows = np.array([[float(v) for v in l.split()] for l in lines[i + 9:i + 9 + n]])
            frames.append((step, np.array(lo), cols, rows))
            i += 9 + n
        else:
            i += 1
    return frames


def lattice_positions(setup):
    """The sheet atoms delam promises in setup.json: 4-atom armchair cells, id order (j, i, basis)."""
    d = setup["lattice"]["bond_length_A"]
    nx, ny = setup["lattice"]["cells"]
    ax, ay = 3 * d, math.sqrt(3) * d
    basis = [(0, 0), (d, 0), (1.5 * d, ay / 2), (2.5 * d, ay / 2)]
    if setup["boundary"] == "periodic":
        x0, y0 = -nx * ax / 2 + d / 4, -ny * ay / 2 + ay / 4
    else:
        y0 = -((ny - 1) * ay + ay / 2) / 2
    z = setup["start_height_A"]
    if setup["boundary"] == "periodic":
        return np.array([[x0 + i * ax + bx, y0 + j * ay + by, z] for j in range(ny) for i in range(nx) for bx, by in basis])
    # open: the tiling's one-bond atoms are dropped (zigzag edges along y, two corners)
    x0 = -(d + (nx - 1) * ax + 1.5 * d) / 2
    dropped = lambda i, j, k: (i == 0 and k == 0) or (i == nx - 1 and k == 3) or (i == 0 and j == 0 and k == 1) or \
        (i == nx - 1 and j == ny - 1 and k == 2)
    return np.array([[x0 + i * ax + basis[k][0], y0 + j * ay + basis[k][1], z]
                     for j in range(ny) for i in range(nx) for k in range(4) if not dropped(i, j, k)])


def masses_elements(path):
    """{type: element} from the `Masses` comments delam writes ("1 12.011 # C")."""
    elements, in_masses = {}, False
    for line in open(path):
        text = line.strip()
        if text.startswith("Masses"):
            in_masses = True
            continue
        if in_masses and text and text[0].isalpha():
            break
        if in_masses and text:
            fields, _, comment = text.partition("#")
            elements[int(fields.split()[0])] = comment.strip()
    return elements


def check_element_names(path, model_b, label):
    """start.data names its elements; ase's Z_of_type built from them gives C and Si (docs/commands/atomistic.md)."""
    elements = masses_elements(path)
    expected = {1: "C", 2: "Si"} if model_b else {1: "C"}
    check(elements == expected, f"{label}: Masses comments name the elements {elements} (expected {expected})")
    z_of_type = {t: ase.data.atomic_numbers[e] for t, e in elements.items() if e in ase.data.atomic_numbers}
    atoms = ase.io.read(path, format="lammps-data", style="atomic", Z_of_type=z_of_type, units="metal")
    symbols = set(atoms.get_chemical_symbols())
    check(symbols == set(expected.values()), f"{label}: ase with Z_of_type from the comments reads {sorted(symbols)}")


def check_data_file(path, setup, expect_total, label):
    ids, types, x = raw_data(path)
    check(len(ids) == expect_total, f"{label}: {len(ids)} atoms in the Atoms section (expected {expect_total})")
    atoms = ase.io.read(path, format="lammps-data", style="atomic", Z_of_type={1: 6, 2: 14}, units="metal")
    check(len(atoms) == expect_total, f"{label}: ase reads {len(atoms)} atoms")
    order = np.argsort(atoms.arrays["id"]) if "id" in atoms.arrays else np.arange(len(atoms))
    check(np.allclose(atoms.positions[order], x, atol=1e-6),
          f"{label}: ase positions equal the file's (max diff {np.abs(atoms.positions[order] - x).max():.2e} A)")
    z_expected = np.where(types == 1, 6, 14)
    check((atoms.numbers[order] == z_expected).all(), f"{label}: ase elements C (type 1) / Si (type 2)")
    u = mda.Universe(path, format="DATA", atom_style="id type x y z")
    check(len(u.atoms) == expect_total, f"{label}: MDAnalysis reads {len(u.atoms)} atoms")
    order = np.argsort(u.atoms.ids)
    check(np.allclose(u.atoms.positions[order], x, atol=1e-4),
          f"{label}: MDAnalysis positions equal the file's (float32; max diff "
          f"{np.abs(u.atoms.positions[order] - x).max():.2e} A)")
    check((u.atoms.types[order].astype(int) == types).all(), f"{label}: MDAnalysis types")
    return ids, types, x


def check_dump_file(path, expect_atoms, label, min_frames=1):
    frames = raw_dump(path)
    check(len(frames) >= min_frames, f"{label}: {len(frames)} frame(s) (at least {min_frames})")
    for step, lo, cols, rows in frames:
        check(cols[:5] == ["id", "type", "x", "y", "z"] and
              [f"c_stress[{k}]" for k in range(1, 7)] == cols[5:11],
              f"{label} step {step}: columns id type x y z c_stress[1..6] ({' '.join(cols)})")
        check(len(rows) == expect_atoms and (np.diff(rows[:, 0]) > 0).all(),
              f"{label} step {step}: {len(rows)} atoms sorted by id")
    images = ase.io.read(path, format="lammps-dump-text", index=":", specorder=["C", "Si"])
    check(len(images) == len(frames), f"{label}: ase reads {len(images)} frames")
    for atoms, (step, lo, cols, rows) in zip(images, frames):
        pos = rows[:, 2:5]
        check(len(atoms) == expect_atoms and np.allclose(atoms.positions, pos, atol=1e-6),
              f"{label} step {step}: ase positions equal the dump's (max diff "
              f"{np.abs(atoms.positions - pos).max():.2e} A)")
        check((atoms.get_chemical_symbols() == np.where(rows[:, 1] == 1, "C", "Si")).all(),
              f"{label} step {step}: ase symbols from specorder")
    u = mda.Universe(path, format="LAMMPSDUMP")
    check(len(u.atoms) == expect_atoms and len(u.trajectory) == len(frames),
          f"{label}: MDAnalysis reads {len(u.atoms)} atoms x {len(u.trajectory)} frames")
    for ts, (step, lo, cols, rows) in zip(u.trajectory, frames):
        order = np.argsort(u.atoms.ids)
        # MDAnalysis moves the origin to the box's lower corner: add it back
        pos = u.atoms.positions[order] + lo
        check(np.allclose(pos, rows[:, 2:5], atol=2e-4),
              f"{label} step {step}: MDAnalysis positions + box lower bound equal the dump's (max diff "
              f"{np.abs(pos - rows[:, 2:5]).max():.2e} A)")


def readme_snippet(source):
    """The python block of docs/commands/atomistic.md on reading delam's atomistic files with ase
    and MDAnalysis."""
    text = open(os.path.join(source, "docs", "commands", "atomistic.md")).read()
    start = text.index("```python", text.index("Reading them with ase and MDAnalysis")) + len("```python")
    return text[start:text.index("```", start)]


def check_readme_snippet(source, run, setup, name):
    """Run the docs' snippet on this run directory: it must give the file's elements and
    coordinates (the dump origin shift undone)."""
    scope = {}
    exec(readme_snippet(source).replace("DIR/", run + "/"), scope)
    _, types, _ = raw_data(os.path.join(run, "start.data"))
    check((scope["atoms"].numbers == np.where(types == 1, 6, 14)).all(),
          f"{name}: docs snippet: ase elements C / Si")
    step, lo, cols, rows = raw_dump(os.path.join(run, "traj.dump"))[-1]
    check(np.allclose(scope["x"], rows[:, 2:5], atol=2e-4),
          f"{name}: docs snippet: MDAnalysis + box_lo gives the dump's coordinates (max diff "
          f"{np.abs(scope['x'] - rows[:, 2:5]).max():.2e} A)")


def run_case(delam, source, work, name):
    scenario = os.path.join(source, "inputs", f"atomistic-{name}.toml")
    run = os.path.join(work, name)
    shutil.rmtree(run, ignore_errors=True)
    for argv in ([delam, "atomistic", "generate", scenario, "-o", run], [delam, "atomistic", "run", run, "-q"]):
        p = subprocess.run(argv, capture_output=True, text=True)
        check(p.returncode == 0, f"{name}: {' '.join(argv[1:3])} exits 0" + ("" if p.returncode == 0 else f": {p.stderr.strip()}"))
        if p.returncode != 0:
            return
    setup = json.load(open(os.path.join(run, "setup.json")))
    manifest = json.load(open(os.path.join(run, "run.json")))
    check(manifest["status"] == "complete", f"{name}: run.json status {manifest['status']}")
    total, sheet = setup["atoms"]["total"], setup["atoms"]["sheet"]
    ids, types, x = check_data_file(os.path.join(run, manifest["outputs"]["start_data"]), setup, total, f"{name} start.data")
    check_element_names(os.path.join(run, manifest["outputs"]["start_data"]), name.startswith("B"), f"{name} start.data")
    lattice = lattice_positions(setup)
    check(np.allclose(x[:sheet], lattice, atol=1e-9),
          f"{name} start.data: sheet atoms are the armchair lattice of setup.json (max diff "
          f"{np.abs(x[:sheet] - lattice).max():.2e} A)")
    check((types[:sheet] == 1).all() and (types[sheet:] == 2).all(), f"{name} start.data: C first, then Si")
    check_data_file(os.path.join(run, manifest["outputs"]["final_data"]), setup, total, f"{name} final.data")
    check_dump_file(os.path.join(run, manifest["outputs"]["final_dump"]), sheet, f"{name} final.dump")
    check_dump_file(os.path.join(run, manifest["outputs"]["trajectory_dump"]), sheet, f"{name} traj.dump", min_frames=2)
    check_readme_snippet(source, run, setup, name)


def main():
    if len(sys.argv) != 4:
        print(__doc__)
        return 2
    delam, source, work = sys.argv[1:]
    os.makedirs(work, exist_ok=True)
    for name in ("A-tiny", "A-tiny-periodic", "B-tiny"):
        run_case(delam, source, work, name)
    print(f"{len(FAILURES)} failure(s)")
    return 1 if FAILURES else 0


if __name__ == "__main__":
    sys.exit(main())
