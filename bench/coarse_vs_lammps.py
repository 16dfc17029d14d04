#!/usr/bin/python3
"""Per-step speed of delam's coarse-grained dynamics against LAMMPS running the same model.

One invocation: for each sheet size, delam exports the model as a LAMMPS deck
(`delam coarse export-lammps`), LAMMPS runs it on 1 and 2 ranks (improper_style harmonic,
the paper's implementation, and the same quadruplets as dihedral_style harmonic), and
delam_bench_coarse_kernel times the native damped loop on 1 and 2 threads. Prints a table
of particle-steps per second, the ratios, and the exact commands, machine and versions.

usage: bench/coarse_vs_lammps.py [--build build] [--sizes 158,600] [--quick] [--repeat N]
                                 [--decks improper,dihedral] [--json FILE]

With --repeat N every measurement is made N times, interleaved (LAMMPS, then delam, N rounds), and
the table shows the medians; the per-core ratio is the median of the N per-round ratios, so a slow
round on a shared machine slows both sides of its own ratio.
"""
import argparse
import json
import os
import statistics
import platform
import re
import shutil
import subprocess
import sys
import tempfile

SCENARIO = """schema = 1
name = "bench-{size}nm"
[sheet]
size_nm = [{size}.0, {size}.0]
[[particles]]
center_nm = [-30.0, -31.0]
diameter_nm = 8.0
[[particles]]
center_nm = [30.0, 31.0]
diameter_nm = 8.0
"""


def run(cmd, cwd=None):
    print("  $ " + " ".join(cmd) + (f"   (in {cwd})" if cwd else ""), flush=True)
    out = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"command failed ({out.returncode}): {' '.join(cmd)}\n{out.stdout[-2000:]}\n{out.stderr[-2000:]}")
    return out.stdout


def lammps_rate(deck, steps, ranks, lmp):
    cmd = [lmp, "-in", "in.coarse.lmp", "-var", "chunk", str(steps), "-var", "maxsteps", str(steps), "-nocite",
           "-screen", "none", "-log", "bench.log"]
    if ranks > 1:
        cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(ranks)] + cmd
    run(cmd, cwd=deck)
    text = open(os.path.join(deck, "bench.log")).read()
    m = re.search(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", text)
    if not m:
        sys.exit(f"no Loop time in {deck}/bench.log")
    seconds, n_steps, atoms = float(m.group(1)), int(m.group(3)), int(m.group(4))
    mem = re.search(r"Per MPI rank memory allocation \(min/avg/max\) = [0-9.]+ \| ([0-9.]+) \|", text)
    per_rank_mb = float(mem.group(1)) if mem else float("nan")
    return atoms * n_steps / seconds, per_rank_mb * ranks * 1048576 / atoms


def to_dihedral(src, dst):
    """The deck with the same quadruplets as dihedral_style harmonic (K, d = +1, n = 1)."""
    shutil.copytree(src, dst)
    data = open(os.path.join(dst, "sheet.data")).read()
    data = data.replace(" impropers\n", " dihedrals\n").replace(" improper types\n", " dihedral types\n")
    data = data.replace("\nImpropers\n", "\nDihedrals\n")
    open(os.path.join(dst, "sheet.data"), "w").write(data)
    model = open(os.path.join(dst, "model.lmp")).read()
    model = model.replace("improper_style  harmonic", "dihedral_style  harmonic")
    model = re.sub(r"improper_coeff  1 (\S+) 180\.0", r"dihedral_coeff  1 \1 1 1", model)
    model = model.replace("ebond\nvariable        e_improper equal eimp", "ebond\nvariable        e_improper equal edihed")
    model = model.replace("pe/atom bond improper", "pe/atom bond dihedral").replace("ke bond improper", "ke bond dihedral")
    open(os.path.join(dst, "model.lmp"), "w").write(model)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--build", default="build")
    p.add_argument("--sizes", default="158,600", help="sheet sizes in nm (158: 115 k particles, 600: 1.66 M)")
    p.add_argument("--quick", action="store_true", help="fewer steps (noisier)")
    p.add_argument("--repeat", type=int, default=1, help="rounds per measurement; medians are reported")
    p.add_argument("--decks", default="improper,dihedral", help="LAMMPS decks to run: improper, dihedral")
    p.add_argument("--json", help="write every round's rates to this file")
    a = p.parse_args()
    decks = a.decks.split(",")
    if a.repeat < 1 or not decks or any(d not in ("improper", "dihedral") for d in decks) or "improper" not in decks:
        sys.exit("--repeat must be >= 1 and --decks a list of improper[,dihedral] (improper is the reference)")
    delam = os.path.abspath(os.path.join(a.build, "bin", "delam"))
    kernel = os.path.abspath(os.path.join(a.build, "bin", "delam_bench_coarse_kernel"))
    lmp = shutil.which("lmp") or sys.exit("lmp not found")
    print("machine:", platform.node(), platform.machine(), os.cpu_count(), "cores;",
          open("/proc/cpuinfo").read().split("model name")[1].split("\n")[0].strip(" :"))
    print("LAMMPS:", subprocess.run([lmp, "-h"], capture_output=True, text=True).stdout.split("\n")[1].strip())
    print("delam:", run([delam, "--version"]).strip())
    rows = []
    with tempfile.TemporaryDirectory(prefix="delam-bench-") as tmp:
        for size in [int(s) for s in a.sizes.split(",")]:
            scen = os.path.join(tmp, f"bench-{size}.toml")
            open(scen, "w").write(SCENARIO.format(size=size))
            deck = os.path.join(tmp, f"deck-{size}")
            run([delam, "coarse", "export-lammps", scen, "-o", deck])
            dihedral = deck + "-dihedral"
            to_dihedral(deck, dihedral)
            big = size > 300
            lsteps = (20 if a.quick else 60) if big else (200 if a.quick else 600)
            dsteps = (60 if a.quick else 200) if big else (600 if a.quick else 2000)
            rounds = []
            for k_round in range(a.repeat):
                print(f"  round {k_round + 1} of {a.repeat}, {size} nm", flush=True)
                r = {}
                r["lmp_improper_1"], r["lmp_bytes"] = lammps_rate(deck, lsteps, 1, lmp)
                r["lmp_improper_2"], _ = lammps_rate(deck, lsteps, 2, lmp)
                if "dihedral" in decks:
                    r["lmp_dihedral_1"], _ = lammps_rate(dihedral, lsteps, 1, lmp)
                    r["lmp_dihedral_2"], _ = lammps_rate(dihedral, lsteps, 2, lmp)
                k = json.loads(run([kernel, scen, str(dsteps), "2"]))
                r["particles"] = k["particles"]
                r["delam_1"] = k["particle_steps_per_s"]["1"]
                r["delam_2"] = k["particle_steps_per_s"]["2"]
                r["delam_bytes"] = k["bytes_per_particle"]
                r["ratio_improper"] = r["delam_1"] / r["lmp_improper_1"]
                if "dihedral" in decks:
                    r["ratio_dihedral"] = r["delam_1"] / r["lmp_dihedral_1"]
                r["threads_2_vs_1"] = r["delam_2"] / r["delam_1"]
                r["ratio_2_vs_2"] = r["delam_2"] / r["lmp_improper_2"]
                rounds.append(r)
            r = {key: statistics.median(x[key] for x in rounds) for key in rounds[0]}
            r["size_nm"] = size
            r["rounds"] = rounds
            if a.repeat > 1:
                print(f"  {size} nm, delam/improper per core in each round: "
                      + ", ".join(f"{x['ratio_improper']:.2f}x" for x in rounds), flush=True)
            rows.append(r)
    if a.json:
        with open(a.json, "w") as f:
            json.dump(rows, f, indent=1)
    print()
    print(f"medians of {a.repeat} round(s):" if a.repeat > 1 else "one round:")
    print("| particles | LAMMPS improper 1 / 2 ranks | LAMMPS dihedral 1 / 2 ranks | delam 1 / 2 threads "
          "| delam/improper per core | delam/dihedral per core | delam 2 vs 1 thread | delam 2 thr / LAMMPS 2 ranks "
          "| bytes/particle delam / LAMMPS |")
    print("|---|---|---|---|---|---|---|---|---|")
    M = 1e6
    for r in rows:
        dih = (f"{r['lmp_dihedral_1']/M:.2f} / {r['lmp_dihedral_2']/M:.2f} M/s" if "lmp_dihedral_1" in r else "not run")
        dih_ratio = f"{r['ratio_dihedral']:.2f}x" if "ratio_dihedral" in r else "-"
        print(f"| {r['particles']:,.0f} | {r['lmp_improper_1']/M:.2f} / {r['lmp_improper_2']/M:.2f} M/s "
              f"| {dih} | {r['delam_1']/M:.2f} / {r['delam_2']/M:.2f} M/s "
              f"| {r['ratio_improper']:.2f}x | {dih_ratio} "
              f"| {r['threads_2_vs_1']:.2f}x | {r['ratio_2_vs_2']:.2f}x "
              f"| {r['delam_bytes']:.0f} / {r['lmp_bytes']:.0f} |")

if __name__ == "__main__":
    main()
