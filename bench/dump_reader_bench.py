#!/usr/bin/python3
"""Dump-reader benchmark: delam vs MDAnalysis vs ase on ONE LAMMPS text dump, in one invocation.

Generates (with the real `lmp`, unless --dump is given) a 1,154,560-atom graphene sheet dump
(`write_dump all custom FILE id type x y z`, LAMMPS' default number format), then times, on the
same file and with a warm page cache:
  delam   build/bin/delam_bench_dump_reader FILE --repeat N   (parse frame + id-sorted Cartesian positions)
  MDAnalysis  Universe(FILE, format="LAMMPSDUMP") once, then u.trajectory[0] (one frame re-read) N times
  ase     ase.io.read(FILE, format="lammps-dump-text", index=-1)
and prints wall and CPU times, the ratios, the exact commands, versions and the machine.

    /usr/bin/python3 bench/dump_reader_bench.py --build build [--work DIR] [--repeat 5]
"""
import argparse
import json
import os
import platform
import shutil
import subprocess
import sys
import time
import warnings

warnings.filterwarnings("ignore")

GEN_DECK = """# delam dump-reader benchmark input: 410 x 704 rectangular graphene cells (armchair along x)
units metal
boundary p p p
atom_style atomic
variable a equal 1.42
lattice custom 1.0 a1 $(3*v_a) 0 0 a2 0 $(sqrt(3)*v_a) 0 a3 0 0 20 &
  basis 0 0 0 basis $(1/3) 0 0 basis 0.5 0.5 0 basis $(5/6) 0.5 0
region box block 0 410 0 704 -0.5 0.5
create_box 1 box
create_atoms 1 box
mass 1 12.011
variable zz atom 8*exp(-((x-870)^2+(y-870)^2)/(2*150^2))
set group all z v_zz
write_dump all custom {dump} id type x y z
"""


def timed(fn, repeat):
    walls, cpus, result = [], [], None
    for _ in range(repeat):
        w0, c0 = time.perf_counter(), time.process_time()
        result = fn()
        walls.append(time.perf_counter() - w0)
        cpus.append(time.process_time() - c0)
    return min(walls), min(cpus), result


def lammps_version(lmp):
    out = subprocess.run([lmp, "-h"], capture_output=True, text=True).stdout
    for line in out.splitlines():
        if "Large-scale Atomic/Molecular Massively Parallel Simulator" in line:
            return "LAMMPS " + line.split(" - ", 1)[1].strip()
    return "unknown"


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor()


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build", help="delam build directory (has bin/delam_bench_dump_reader)")
    ap.add_argument("--work", default="/tmp/delam-bench-dump", help="directory for the generated dump")
    ap.add_argument("--dump", help="use this dump instead of generating one")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--lmp", default=os.environ.get("DELAM_LMP", "lmp"))
    args = ap.parse_args()

    bench = os.path.join(args.build, "bin", "delam_bench_dump_reader")
    if not os.access(bench, os.X_OK):
        sys.exit(f"error: {bench} not found (build with -DDELAM_BUILD_BENCH=ON)")
    commands = []
    if args.dump:
        dump = args.dump
    else:
        os.makedirs(args.work, exist_ok=True)
        dump = os.path.join(args.work, "graphene_1155k.dump")
        if not os.path.exists(dump):
            deck = os.path.join(args.work, "in.generate")
            with open(deck, "w") as f:
                f.write(GEN_DECK.format(dump=os.path.basename(dump)))
            cmd = [args.lmp, "-in", "in.generate", "-log", "none", "-nocite", "-screen", "none"]
            commands.append(f"(cd {args.work} && {' '.join(cmd)})")
            subprocess.run(cmd, cwd=args.work, check=True)
    size_mb = os.path.getsize(dump) / 1e6
    with open(dump) as f:
        for _ in range(3):
            f.readline()
        n_atoms = int(f.readline())
    # Warm the page cache so that every reader parses from memory.
    with open(dump, "rb") as f:
        while f.read(1 << 24):
            pass

    rows = []
    for threads in (1, 2):
        cmd = [bench, dump, "--repeat", str(args.repeat), "--threads", str(threads)]
        commands.append(" ".join(cmd))
        out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
        r = json.loads(out)
        rows.append((f"delam ({threads} thread{'s' if threads > 1 else ''})", r["min_s"], r["cpu_min_s"], r["atoms"]))

    import MDAnalysis as mda
    import ase
    import ase.io
    import numpy as np

    commands.append(f'MDAnalysis.Universe("{dump}", format="LAMMPSDUMP", topology_format="LAMMPSDUMP"); '
                    f"u.trajectory[0] x {args.repeat}")
    w0, c0 = time.perf_counter(), time.process_time()
    u = mda.Universe(dump, format="LAMMPSDUMP", topology_format="LAMMPSDUMP")
    open_wall, open_cpu = time.perf_counter() - w0, time.process_time() - c0
    mda_wall, mda_cpu, _ = timed(lambda: u.trajectory[0], args.repeat)
    rows.append(("MDAnalysis (one frame)", mda_wall, mda_cpu, u.atoms.n_atoms))
    rows.append(("MDAnalysis (Universe open)", open_wall, open_cpu, u.atoms.n_atoms))

    ase_repeat = max(1, min(2, args.repeat))
    commands.append(f'ase.io.read("{dump}", format="lammps-dump-text", index=-1) x {ase_repeat}')
    ase_wall, ase_cpu, atoms = timed(lambda: ase.io.read(dump, format="lammps-dump-text", index=-1), ase_repeat)
    rows.append(("ase", ase_wall, ase_cpu, len(atoms)))

    delam_wall, delam_cpu = rows[0][1], rows[0][2]
    print("delam dump-reader benchmark")
    print(f"  file: {dump} ({n_atoms} atoms, {size_mb:.1f} MB, columns id type x y z, LAMMPS default %g format)")
    print(f"  machine: {cpu_model()}, {os.cpu_count()} cores, load average {os.getloadavg()[0]:.2f} at start")
    print(f"  versions: {lammps_version(args.lmp)}; Python {platform.python_version()}; MDAnalysis {mda.__version__};"
          f" ase {ase.__version__}; numpy {np.__version__}")
    print("  commands:")
    for c in commands:
        print(f"    {c}")
    print(f"  {'reader':30s} {'wall s (min)':>12s} {'CPU s':>8s} {'x delam wall':>13s} {'x delam CPU':>12s}")
    for name, wall, cpu, n in rows:
        assert n == n_atoms, (name, n)
        print(f"  {name:30s} {wall:12.3f} {cpu:8.3f} {wall / delam_wall:13.1f} {cpu / delam_cpu:12.1f}")
    ratio = mda_wall / delam_wall
    print(f"  MDAnalysis / delam (one frame, wall, 1 thread): {ratio:.1f}x  (target >= 10x: "
          f"{'met' if ratio >= 10 else 'NOT met'}); CPU time: {mda_cpu / delam_cpu:.1f}x")
    print(f"  ase / delam (wall, 1 thread): {ase_wall / delam_wall:.1f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main())
