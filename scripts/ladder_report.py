#!/usr/bin/python3
"""The resolution ladder report (docs/coarsening.md): from a study directory whose cases differ in
coarse.coarsening (inputs/studies/resolution-ladder-*.toml), for each group (scenario) and metric:
the value at each lattice spacing a' = c a, the observed order of convergence p and the
Richardson-extrapolated value with its error estimate (from the three finest rungs), the coarsest
c whose value lies within the comparison layer's tolerance (docs/compare.md) of the c = 1 value and
of the extrapolated one, and the cost of each rung (wall seconds, steps, particle-steps).

usage: /usr/bin/python3 scripts/ladder_report.py STUDY_DIR -o OUT_DIR [--reference-c 1]
writes OUT_DIR/ladder.md (tables), OUT_DIR/ladder.csv (one row per group, metric, rung;
format delam-ladder version 1) and OUT_DIR/ladder.png (each metric against a', one panel per
metric, one line per group). OUT_DIR must not exist (nothing a user has is overwritten).
Exit 0 on success, 1 on an error (one line on stderr: "ladder_report: error: ...").
"""
import argparse
import csv
import json
import math
import os
import sys
import tempfile

FORMAT, VERSION = "delam-ladder", 1

# (key, label, unit, tolerance, kind): tolerance is the comparison layer's default (docs/compare.md)
# where it has one; None = the layer has no tolerance (inf): the metric is reported, not validated.
METRICS = [
    ("center_height_A", "centre height", "A", 3.0, "abs"),
    ("max_height_A", "max height", "A", 3.0, "abs"),
    ("delaminated_fraction", "delaminated fraction", "", 0.05, "abs"),
    ("profile_rmse_A", "profile RMSE vs reference rung (worst profile)", "A", 2.5, "zero"),
    ("profile_max_dh_A", "profile max abs(dh) vs reference rung", "A", 10.0, "zero"),
    ("ridge_count", "ridge count", "", 2, "abs"),
    ("total_ridge_length_nm", "total ridge length", "nm", None, "abs"),
    ("max_ridge_crest_A", "highest ridge crest", "A", 3.0, "abs"),
    ("mean_ridge_fwhm_nm", "mean ridge FWHM", "nm", None, "abs"),
    ("joined_particle_pairs", "joined particle pairs", "", 0, "abs"),
    ("nucleus_mu_nm", "nucleus wrinkle mu", "nm", 2.0, "abs"),
    ("nucleus_nu_nm", "nucleus wrinkle nu", "nm", 2.0, "abs"),
    ("nucleus_xi_nm", "nucleus wrinkle xi", "nm", 2.0, "abs"),
    ("trace_min_GPa", "stress trace min", "GPa", None, "abs"),
    ("trace_max_GPa", "stress trace max", "GPa", None, "abs"),
    ("e_improper_eV", "bending energy E_improper", "eV", None, "abs"),
]


def fail(msg):
    print(f"ladder_report: error: {msg}", file=sys.stderr)
    sys.exit(1)


def inside(base, rel):
    """A path read from the study directory stays inside it."""
    p = os.path.realpath(os.path.join(base, rel))
    if os.path.commonpath([p, os.path.realpath(base)]) != os.path.realpath(base):
        fail(f"{rel}: resolves outside the study directory {base}")
    return p


def load_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        return None


def number(v):
    return float(v) if isinstance(v, (int, float)) and v is not None else math.nan


def read_profiles(path):
    """{profile name: [(s_nm, h_A)]} of a measure directory's profiles.csv (one run)."""
    out = {}
    try:
        with open(path) as f:
            for row in csv.DictReader(f):
                h = [k for k in row if k.startswith("h_A:")]
                if not h:
                    continue
                try:
                    out.setdefault(row["profile"], []).append((float(row["s_nm"]), float(row[h[0]])))
                except ValueError:
                    pass
    except OSError:
        pass
    return out


def interp(xs, ys, x):
    if x < xs[0] or x > xs[-1]:
        return math.nan
    lo, hi = 0, len(xs) - 1
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if xs[mid] <= x:
            lo = mid
        else:
            hi = mid
    if xs[hi] == xs[lo]:
        return ys[lo]
    t = (x - xs[lo]) / (xs[hi] - xs[lo])
    return ys[lo] + t * (ys[hi] - ys[lo])


def profile_rmse(ref, other):
    """Worst-profile RMS of h(other) - h(ref) and the largest |h(other) - h(ref)|, A, over the
    reference's samples both cover (the map's max |dh| tolerance, 10 A, is used for the latter)."""
    worst, peak = math.nan, math.nan
    for name, pts in ref.items():
        if name not in other or len(other[name]) < 2:
            continue
        o = sorted(other[name])
        xs, ys = [p[0] for p in o], [p[1] for p in o]
        d = [interp(xs, ys, s) - h for s, h in pts if not math.isnan(h)]
        d = [v for v in d if not math.isnan(v)]
        if d:
            r = math.sqrt(sum(v * v for v in d) / len(d))
            worst = r if math.isnan(worst) else max(worst, r)
            m = max(abs(v) for v in d)
            peak = m if math.isnan(peak) else max(peak, m)
    return worst, peak


def case_values(study, case):
    cdir = inside(study, os.path.join("cases", case["name"]))
    m = load_json(os.path.join(cdir, "measure-coarse", "metrics.json"))
    s = load_json(os.path.join(cdir, "coarse", "summary.json"))
    v = {k[0]: math.nan for k in METRICS}
    cost = {"wall_s": math.nan, "steps": math.nan, "particles": math.nan, "criterion": None,
            "lattice_A": math.nan}
    if s:
        cost["wall_s"] = number(s.get("wall_seconds"))
        cost["steps"] = number(s.get("steps"))
        cost["particles"] = number(s.get("lattice", {}).get("particles"))
        cost["criterion"] = s.get("criterion", {}).get("met")
        cost["simulated_ps"] = number(s.get("simulated_time_ps"))
        cost["lattice_A"] = number(s.get("parameters", {}).get("lattice_A"))
        v["e_improper_eV"] = number(s.get("energy_eV", {}).get("improper"))
    if m:
        for k in ("center_height_A", "max_height_A", "delaminated_fraction"):
            v[k] = number(m.get(k))
        ridges = m.get("ridges")
        if isinstance(ridges, list):
            v["ridge_count"] = len(ridges)
            v["total_ridge_length_nm"] = sum(number(r.get("length_nm")) for r in ridges)
            crest = [number(r.get("max_height_A")) for r in ridges]
            v["max_ridge_crest_A"] = max(crest) if crest else math.nan
            fw = [number(r.get("fwhm_nm")) for r in ridges]
            fw = [x for x in fw if not math.isnan(x)]
            v["mean_ridge_fwhm_nm"] = sum(fw) / len(fw) if fw else math.nan
        pairs = m.get("joined_particle_pairs")
        if isinstance(pairs, list):
            v["joined_particle_pairs"] = len(pairs)
        nuclei = m.get("nuclei") or []
        if nuclei:
            for k in ("mu_nm", "nu_nm", "xi_nm"):
                v["nucleus_" + k] = number(nuclei[0].get(k))
        st = m.get("stress")
        if isinstance(st, dict):
            v["trace_min_GPa"] = number(st.get("trace_min_GPa"))
            v["trace_max_GPa"] = number(st.get("trace_max_GPa"))
    profiles = read_profiles(os.path.join(cdir, "measure-coarse", "profiles.csv"))
    return v, cost, profiles, m is not None


def richardson(a, f):
    """Observed order and extrapolated value from the three finest rungs (a ascending, ratio r):
    p = ln((f3 - f2) / (f2 - f1)) / ln r, f_ext = f1 + (f1 - f2) / (r^p - 1), error |f_ext - f1|.
    None where the differences change sign or vanish (not in the asymptotic range)."""
    pts = [(x, y) for x, y in zip(a, f) if not math.isnan(y)]
    if len(pts) < 3:
        return None
    (a1, f1), (a2, f2), (a3, f3) = pts[:3]
    r = a2 / a1
    if abs(a3 / a2 - r) > 1e-6 * r:
        return None
    d21, d32 = f2 - f1, f3 - f2
    if d21 == 0 or d32 == 0 or (d21 > 0) != (d32 > 0):
        return None
    p = math.log(d32 / d21) / math.log(r)
    if not (0 < p < 10):
        return None
    ext = f1 + (f1 - f2) / (r ** p - 1)
    return p, ext, abs(ext - f1)


def fmt(x, d=4):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "-"
    if isinstance(x, float) and x == int(x) and abs(x) < 1e6:
        return str(int(x))
    return f"{x:.{d}g}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("study")
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--reference-c", type=float, default=1.0)
    o = ap.parse_args()
    if os.path.lexists(o.output):
        fail(f"{o.output}: exists; choose another -o (nothing is overwritten)")
    man = load_json(os.path.join(o.study, "manifest.json"))
    if not man or "cases" not in man:
        fail(f"{o.study}/manifest.json: not a study directory (no readable manifest.json)")
    groups = {}
    for case in man["cases"]:
        c = None
        for a in case.get("axes", []):
            if a.get("key") == "coarse.coarsening":
                try:
                    c = float(a.get("value"))
                except (TypeError, ValueError):
                    fail(f"case {case.get('name')}: coarse.coarsening = {a.get('value')!r}")
        if c is None:
            continue
        groups.setdefault(case.get("group") or man.get("study", {}).get("name", "study"), []).append((c, case))
    if not groups:
        fail(f"{o.study}: no case has a coarse.coarsening axis (not a resolution ladder)")

    rows, md, panels = [], [], {}
    md.append(f"# Resolution ladder: {man.get('study', {}).get('name', '')}\n")
    md.append(f"study directory `{os.path.abspath(o.study)}`; reference rung c = {o.reference_c:g}; "
              "tolerances are the comparison layer's defaults (docs/compare.md), '-' where it has none.\n")
    for g, cases in groups.items():
        cases.sort(key=lambda t: t[0])
        rungs = []
        for c, case in cases:
            v, cost, prof, measured = case_values(o.study, case)
            rungs.append({"c": c, "case": case["name"], "v": v, "cost": cost, "profiles": prof,
                          "measured": measured, "status": case.get("status")})
        ref = next((r for r in rungs if abs(r["c"] - o.reference_c) < 1e-9 and r["measured"]), None)
        for r in rungs:
            r["v"]["profile_rmse_A"], r["v"]["profile_max_dh_A"] = (
                profile_rmse(ref["profiles"], r["profiles"]) if ref else (math.nan, math.nan))
        # a' = c a from each run's summary (5 c A, the default a, for a rung that did not run)
        a = [r["cost"]["lattice_A"] if not math.isnan(r["cost"]["lattice_A"]) else 5.0 * r["c"]
             for r in rungs]
        md.append(f"\n## {g}\n")
        md.append("| rung | c | a' (A) | particles | steps | criterion | wall (s) | particle-steps | status |")
        md.append("|---|---:|---:|---:|---:|---|---:|---:|---|")
        for r, ai in zip(rungs, a):
            k = r["cost"]
            ps = k["steps"] * k["particles"]
            md.append(f"| {r['case']} | {r['c']:g} | {ai:g} | {fmt(k['particles'])} | {fmt(k['steps'])} | "
                      f"{k['criterion']} | {fmt(k['wall_s'], 3)} | {fmt(ps, 3)} | {r['status']} |")
        md.append("")
        head = "| metric | " + " | ".join(f"c = {r['c']:g}" for r in rungs) + \
               " | order p | Richardson (err) | tolerance | coarsest c within tol of c=1 | and of Richardson |"
        md.append(head)
        md.append("|---|" + "---:|" * len(rungs) + "---:|---:|---:|---:|---:|")
        for key, label, unit, tol, kind in METRICS:
            f = [r["v"][key] for r in rungs]
            if all(math.isnan(x) for x in f):
                continue
            rich = richardson(a, f) if kind == "abs" else None
            coarsest, coarsest_r = "-", "-"
            if tol is not None and ref is not None:
                f1 = ref["v"][key]
                target = 0.0 if kind == "zero" else f1
                ok = [r["c"] for r in rungs if r["c"] >= o.reference_c and not math.isnan(r["v"][key])
                      and abs(r["v"][key] - target) <= tol + 1e-12]
                # coarsest c such that every rung from the reference up to it is within tolerance
                best = None
                for r in rungs:
                    if r["c"] < o.reference_c:
                        continue
                    if r["c"] in ok:
                        best = r["c"]
                    else:
                        break
                coarsest = fmt(best) if best is not None else "none"
                if rich is not None:
                    best_r = None
                    for r in rungs:
                        if r["c"] < o.reference_c:
                            continue
                        if abs(r["v"][key] - rich[1]) <= tol + 1e-12:
                            best_r = r["c"]
                        else:
                            break
                    coarsest_r = fmt(best_r) if best_r is not None else "none"
            u = f" ({unit})" if unit else ""
            md.append(f"| {label}{u} | " + " | ".join(fmt(x) for x in f) +
                      f" | {fmt(rich[0], 3) if rich else 'n/a'} | "
                      f"{(fmt(rich[1]) + ' (' + fmt(rich[2], 2) + ')') if rich else 'n/a'} | "
                      f"{fmt(float(tol)) if tol is not None else '-'} | {coarsest} | {coarsest_r} |")
            for r, ai in zip(rungs, a):
                rows.append([g, key, f"{r['c']:g}", f"{ai:g}", "" if math.isnan(r["v"][key]) else repr(r["v"][key]),
                             "" if math.isnan(r["cost"]["wall_s"]) else repr(r["cost"]["wall_s"]),
                             "" if math.isnan(r["cost"]["steps"]) else int(r["cost"]["steps"]),
                             "" if math.isnan(r["cost"]["particles"]) else int(r["cost"]["particles"])])
            panels.setdefault(key, (label, unit, [], tol, kind))[2].append((g, a, f, rich))
        md.append("")

    parent = os.path.dirname(os.path.abspath(o.output))
    tmp = tempfile.mkdtemp(prefix=".ladder-", dir=parent)
    with open(os.path.join(tmp, "ladder.md"), "w") as fh:
        fh.write("\n".join(md) + "\n")
    with open(os.path.join(tmp, "ladder.csv"), "w", newline="") as fh:
        fh.write(f"# format {FORMAT} version {VERSION}\n")
        w = csv.writer(fh)
        w.writerow(["group", "metric", "coarsening", "lattice_A", "value", "wall_s", "steps", "particles"])
        w.writerows(rows)
    plot(panels, list(groups), os.path.join(tmp, "ladder.png"))
    os.rename(tmp, o.output)
    print(f"ladder report written to {o.output} (ladder.md, ladder.csv, ladder.png)")


def plot(panels, group_order, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    keys = [k for k in panels if any(sum(not math.isnan(y) for y in f) >= 2 for _, _, f, _ in panels[k][2])]
    # shaded band: the comparison layer's tolerance around the finest rung (none where it has none)
    n = max(1, len(keys))
    cols = 3
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.2 * rows), squeeze=False)
    # one colour per group (scenario) in every panel
    colour = {g: f"C{i % 10}" for i, g in enumerate(group_order)}
    for ax in axes.flat[n:]:
        ax.axis("off")
    for ax, key in zip(axes.flat, keys):
        label, unit, series, tol, kind = panels[key]
        for g, a, f, rich in series:
            pts = [(x, y) for x, y in zip(a, f) if not math.isnan(y)]
            if len(pts) < 2:
                continue
            line, = ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", label=g, color=colour[g])
            if tol is not None:
                # the comparison tolerance around the finest rung, so that the scale is honest
                ref = 0.0 if kind == "zero" else pts[0][1]
                ax.axhspan(ref - tol, ref + tol, color=line.get_color(), alpha=0.08)
                ax.plot([], [], color=line.get_color(), alpha=0.3, lw=6,
                        label=f"{g}: finest rung +- tolerance {tol:g}")
            if rich:
                ax.errorbar([0.0], [rich[1]], yerr=[rich[2]], fmt="s", color=line.get_color(),
                            capsize=3, mfc="none")
        ax.set_title(label, fontsize=9)
        ax.set_xlabel("lattice spacing a' (A); open square: Richardson at a' = 0", fontsize=7)
        ax.set_ylabel(unit or "-", fontsize=8)
        ax.set_xlim(left=-1)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    if not keys:
        axes.flat[0].text(0.5, 0.5, "no metric measured on two rungs", ha="center")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


if __name__ == "__main__":
    main()
