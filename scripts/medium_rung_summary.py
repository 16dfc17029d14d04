#!/usr/bin/python3
"""Summary table of the medium rung (scripts/medium-rung.sh summary): per model and boundary the
measured structure, the open-minus-periodic difference of each model, the comparison scores and
verdicts, and the wall times and LAMMPS atom-step rates. Reads only the outputs of `delam
measure`, `delam compare`, the study manifest and the LAMMPS logs; writes OUT/summary.md and
prints it.

usage: scripts/medium_rung_summary.py OUT
"""
import json
import os
import re
import sys

out = sys.argv[1]
cga = os.path.join(out, "cg-A")
models = [
    ("A", lambda bc: os.path.join(out, "cases", bc, "measure-A", "metrics.json")),
    ("coarse (paper)", lambda bc: os.path.join(out, "cases", bc, "measure-coarse", "metrics.json")),
    ("coarse (cal. A, lj), approach 0.001", lambda bc: os.path.join(cga, f"measure-cgA-{bc}", "metrics.json")),
    ("coarse (cal. A, lj), approach 0.0085", lambda bc: os.path.join(cga, f"measure-cgApress-{bc}", "metrics.json")),
]


def load(path):
    try:
        with open(path) as f:
            return json.load(f)
    except FileNotFoundError:
        return None


def fmt(v, spec=".2f"):
    if v is None:
        return "-"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(fmt(x, spec) for x in v) + "]"
    return format(v, spec)


def scalars(m):
    """The scalar structure of one run (metrics.json of delam measure); units in the names."""
    ridges = m.get("ridges") or []
    line = [r for r in ridges if abs(((r.get("angle_deg") or 0.0) + 90) % 180 - 90) < 20]
    main = max(line, key=lambda r: r["max_height_A"]) if line else None
    return {
        "z_conformed_A": m.get("z_conformed_A"),
        "center_height_A": m.get("center_height_A"),
        "max_height_A": m.get("max_height_A"),
        "delaminated_fraction": m.get("delaminated_fraction"),
        "ridges": len(ridges),
        "line_ridge_height_A": main["max_height_A"] if main else None,
        "line_ridge_fwhm_nm": main["fwhm_nm"] if main else None,
        "edge_contraction_nm": m.get("edge_contraction_nm"),
        "attached_fraction": (m.get("attachment") or {}).get("attached_fraction"),
    }


lines = []
p = lines.append
keys = ["z_conformed_A", "center_height_A", "max_height_A", "delaminated_fraction", "ridges",
        "line_ridge_height_A", "line_ridge_fwhm_nm", "edge_contraction_nm", "attached_fraction"]
p("## Structure (delam measure, h = z - z_conformed, threshold 2 A)\n")
p("| model | boundary | " + " | ".join(keys) + " |")
p("|" + "---|" * (len(keys) + 2))
table = {}
for name, path in models:
    for bc in ("open", "periodic"):
        m = load(path(bc))
        if m is None:
            p(f"| {name} | {bc} | " + " | ".join("not run" for _ in keys) + " |")
            continue
        s = scalars(m)
        table[(name, bc)] = s
        p(f"| {name} | {bc} | " + " | ".join(
            fmt(s[k], "d" if k == "ridges" else ".3f") for k in keys) + " |")

p("\n## Open minus periodic, per model\n")
diff_keys = ["center_height_A", "max_height_A", "delaminated_fraction", "ridges",
             "line_ridge_height_A", "line_ridge_fwhm_nm"]
p("| model | " + " | ".join(diff_keys) + " |")
p("|" + "---|" * (len(diff_keys) + 1))
for name, _ in models:
    o, q = table.get((name, "open")), table.get((name, "periodic"))
    if not o or not q:
        p(f"| {name} | " + " | ".join("-" for _ in diff_keys) + " |")
        continue
    cells = []
    for k in diff_keys:
        cells.append("-" if o[k] is None or q[k] is None else fmt(o[k] - q[k], "+.3f"))
    p(f"| {name} | " + " | ".join(cells) + " |")

p("\n## Comparisons (delam compare; first run the reference; default tolerances)\n")
p("| comparison | pair | RMSE A | max abs dh A | Pearson r | profile RMSE A (along / across) | verdict | failed checks |")
p("|---|---|---|---|---|---|---|---|")
comps = []
cdir = os.path.join(out, "comparisons")
if os.path.isdir(cdir):
    comps += [(c, os.path.join(cdir, c)) for c in sorted(os.listdir(cdir)) if c != "logs"]
ccga = os.path.join(cga, "compare")
if os.path.isdir(ccga):
    comps += [("cg-A/" + c, os.path.join(ccga, c)) for c in sorted(os.listdir(ccga))]
for name, d in comps:
    sc = load(os.path.join(d, "scores.json"))
    if sc is None:
        p(f"| {name} | - | - | - | - | - | not run | - |")
        continue
    for pair in sc["pairs"]:
        f = pair["field"]
        prof = {x["name"]: x["rmse_A"] for x in pair["profiles"]}
        profs = " / ".join(fmt(v) for v in prof.values())
        failed = [c["name"].replace("metrics.", "").replace("height.", "")
                  for c in pair["checks"] if not c["pass"]]
        p(f"| {name} | {pair['other']} vs {pair['reference']} | {fmt(f['rmse_A'])} | "
          f"{fmt(f['max_abs_dh_A'])} | {fmt(f['pearson_r'], '.3f')} | {profs} | "
          f"{'PASS' if pair['pass'] else 'FAIL'} | {', '.join(failed) or '-'} |")


def lammps_rate(log):
    """Sum of atoms x steps over the summed loop time of every run in a LAMMPS log."""
    steps = seconds = 0.0
    try:
        text = open(log).read()
    except FileNotFoundError:
        return None
    for t, procs, n, atoms in re.findall(
            r"Loop time of ([\d.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", text):
        steps += int(n) * int(atoms)
        seconds += float(t)
    last = re.findall(r"Total wall time: (\d+):(\d+):(\d+)", text)
    wall = None
    if last:
        h, mi, se = map(int, last[-1])
        wall = 3600 * h + 60 * mi + se
    return (steps / seconds if seconds else None, wall, int(procs) if seconds else None)


p("\n## Wall times and LAMMPS rates\n")
p("| run | wall (s) | ranks | atom-steps/s (LAMMPS loops) |")
p("|---|---|---|---|")
man = load(os.path.join(out, "manifest.json"))
for bc in ("open", "periodic"):
    for model in ("A", "coarse"):
        wall = None
        if man:
            for case in man.get("cases", []):
                for st in case.get("steps", []):
                    if st.get("id") == f"{bc}/{model}/run":
                        wall = st.get("wall_s")
        r = lammps_rate(os.path.join(out, "cases", bc, model, "log.lammps")) if model == "A" else None
        p(f"| {model} {bc} | {fmt(wall, '.0f')} | {r[2] if r else 1} | {fmt(r[0], '.3g') if r else '-'} |")
    for v in ("cgA", "cgApress"):
        r = lammps_rate(os.path.join(cga, f"{v}-{bc}", "log.lammps"))
        p(f"| {v} {bc} (LAMMPS deck) | {fmt(r[1], '.0f') if r else '-'} | {r[2] if r else '-'} | "
          f"{fmt(r[0], '.3g') if r else '-'} |")

text = "\n".join(lines) + "\n"
with open(os.path.join(out, "summary.md"), "w") as f:
    f.write(text)
print(text)
