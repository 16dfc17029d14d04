#!/usr/bin/python3
"""Study-level figures of `delam report` (matplotlib, Agg backend).

    study_plots.py DIR/manifest.json DIR OUT_DIR

Reads the study manifest, the case scenarios and the outputs of `delam measure` / `delam
compare`, writes PNGs into OUT_DIR and prints one line per figure: "figure: NAME<TAB>CAPTION".
Figures are made only where the axes allow:
  - open against periodic (any comparison across cases): the height profiles parallel and
    perpendicular to the particle pair (along x and y for particles on x), one row per pair of
    cases (e.g. per spacing), both runs measured on the reference case's grid;
  - centre height against particle spacing s per layer count n, and against s / n^(1/4) (the
    collapse), when the cases span at least two spacings;
  - the ridges-per-particle histogram over every measured run;
  - for nucleus pairs (cases with two nuclei at >= 2 tip separations R): the paper's Fig. 2 (b),
    (d), (e): join / avoid in the (X/Y, R) plane, the wrinkle extension xi = sqrt(mu^2 + nu^2)
    and the aspect ratio mu/nu against R, one series per X/Y. X and Y as in the paper: the tip
    offsets perpendicular to and along the nuclei, R = sqrt(X^2 + Y^2).
"""
import csv
import json
import math
import os
import sys
import tomllib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def find_key(obj, key):
    if isinstance(obj, dict):
        if key in obj:
            return obj[key]
        for v in obj.values():
            r = find_key(v, key)
            if r is not None:
                return r
    return None


def read_profiles(path):
    """profiles.csv -> {profile: (s, [h_ref...], [h_other...])}, run labels."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    head = rows[0]
    hcols = [i for i, h in enumerate(head) if h.startswith("h_A:")]
    labels = [head[i][4:] for i in hcols]
    out = {}
    for r in rows[1:]:
        name = r[0]
        s, hs = out.setdefault(name, ([], [[] for _ in hcols]))
        s.append(float(r[1]))
        for k, i in enumerate(hcols):
            hs[k].append(float(r[i]) if r[i] not in ("", "nan") else math.nan)
    return out, labels


def spacing_nm(scenario_file):
    """(smallest particle spacing in nm or None, layer count n, series key) of a case scenario.

    The series key is the scenario without what a centre-height-vs-spacing series varies: the
    particles, the layer count, the mass (the paper's 10-layer sheet needs its own) and the name.
    Cases with the same key are one series, whichever study group they come from (the paper's
    Fig. 5 files put each n in its own group, and the collapse needs them on one figure)."""
    with open(scenario_file, "rb") as f:
        sc = tomllib.load(f)
    ps = [p["center_nm"] for p in sc.get("particles", [])]
    d = [math.dist(a, b) for i, a in enumerate(ps) for b in ps[:i]]
    base = {k: v for k, v in sc.items() if k not in ("particles", "name")}
    base["sheet"] = {k: v for k, v in sc.get("sheet", {}).items() if k != "layers"}
    base["coarse"] = {k: v for k, v in sc.get("coarse", {}).items() if k != "mass"}
    key = json.dumps(base, sort_keys=True, default=str)
    return (min(d) if d else None), int(sc.get("sheet", {}).get("layers", 1)), key


def nucleus_pair_geometry(scenario_file):
    """(X, Y, R) in nm of a scenario with exactly two nuclei, else None.

    The paper (Fig. 2a; X is the analogue of the lateral notch offset of Fender et al.) measures
    X between the nucleus tips perpendicular to the nuclei and Y along them; R = sqrt(X^2 + Y^2).
    The direction is the first nucleus's (from -> to); its tip is `to_nm`.
    """
    with open(scenario_file, "rb") as f:
        sc = tomllib.load(f)
    nuclei = sc.get("nuclei", [])
    if len(nuclei) != 2:
        return None
    (fx, fy), (tx, ty) = nuclei[0]["from_nm"], nuclei[0]["to_nm"]
    length = math.hypot(tx - fx, ty - fy)
    if length == 0:
        return None
    ux, uy = (tx - fx) / length, (ty - fy) / length
    dx, dy = nuclei[1]["to_nm"][0] - tx, nuclei[1]["to_nm"][1] - ty
    along = abs(dx * ux + dy * uy)
    across = abs(-dx * uy + dy * ux)
    return across, along, math.hypot(across, along)


def nucleus_pair_points(m, study_dir):
    """{(group, model): [point]} with point = dict(X, Y, R, xi, mu_over_nu, joined, case)."""
    out = {}
    for case in m["cases"]:
        scen = os.path.join(study_dir, case["scenario"])
        if not os.path.exists(scen):
            continue
        geom = nucleus_pair_geometry(scen)
        if geom is None:
            continue
        X, Y, R = geom
        for model in case["models"]:
            mf = os.path.join(study_dir, "cases", case["name"], f"measure-{model}", "metrics.json")
            if not os.path.exists(mf):
                continue
            met = load_metrics(mf)
            if met is None:
                continue
            nuclei = met.get("nuclei")
            # null when the sheet is not attached (metrics.json attachment.not_meaningful)
            if not isinstance(nuclei, list) or len(nuclei) != 2:
                continue
            grown = nuclei_grown(os.path.join(os.path.dirname(mf), "nuclei.csv"), nuclei)
            # A wrinkle that did not grow beyond its nucleus has mu = nu = xi = 0: no shape to plot.
            xi = [n["xi_nm"] for n, g in zip(nuclei, grown) if g and isinstance(n.get("xi_nm"), (int, float))]
            ratio = [n["mu_nm"] / n["nu_nm"] for n, g in zip(nuclei, grown)
                     if g and isinstance(n.get("mu_nm"), (int, float)) and isinstance(n.get("nu_nm"), (int, float)) and n["nu_nm"] > 0]
            out.setdefault((case.get("group", ""), model), []).append({
                "X": X, "Y": Y, "R": R, "case": case["name"], "grown": any(grown),
                "xi": xi, "mu_over_nu": ratio, "joined": bool(met.get("nuclei_joined")),
            })
    return out


def nuclei_grown(csv_file, nuclei):
    """Per nucleus: did a wrinkle grow beyond its end (nuclei.csv `grown`; else xi > 0)."""
    if os.path.exists(csv_file):
        with open(csv_file, newline="") as f:
            rows = list(csv.DictReader(f))
        if len(rows) == len(nuclei) and all("grown" in r for r in rows):
            return [r["grown"] == "1" for r in rows]
    return [isinstance(n.get("xi_nm"), (int, float)) and n["xi_nm"] > 0 for n in nuclei]


def pair_kind(p):
    return "none" if not p["grown"] else "joined" if p["joined"] else "avoiding"


def plot_nucleus_pairs(points, label):
    """The paper's Fig. 2 (b), (d), (e) for one group and model; returns the figure."""
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.2))
    ax = axes[0]
    for kind, marker, name, color in (("joined", "o", "joined", "tab:red"),
                                      ("avoiding", "x", "avoiding pair", "tab:blue"),
                                      ("none", "s", "no wrinkle grew", "0.6")):
        pts = [p for p in points if pair_kind(p) == kind]
        if pts:
            ax.scatter([p["X"] / p["Y"] if p["Y"] > 0 else math.inf for p in pts], [p["R"] for p in pts],
                       marker=marker, s=60, label=name, color=color)
    ax.set_xscale("log")
    ax.set_xlabel("X / Y")
    ax.set_ylabel("R (nm)")
    ax.set_title(f"{label}: join or avoid (Fig. 2b)", fontsize=10)
    ax.legend(fontsize=8)
    ratios = sorted({round(p["X"] / p["Y"], 3) if p["Y"] > 0 else math.inf for p in points})
    cmap = plt.get_cmap("viridis")
    for col, (key, ylabel, title) in enumerate(
            (("xi", "extension xi = sqrt(mu^2 + nu^2) (nm)", "wrinkle extension (Fig. 2d)"),
             ("mu_over_nu", "aspect ratio mu / nu", "wrinkle aspect ratio (Fig. 2e)")), start=1):
        ax = axes[col]
        for k, q in enumerate(ratios):
            pts = sorted((p for p in points if (round(p["X"] / p["Y"], 3) if p["Y"] > 0 else math.inf) == q and p[key]),
                         key=lambda p: p["R"])
            if not pts:
                continue
            color = cmap(k / max(1, len(ratios) - 1))
            R = [p["R"] for p in pts]
            mean = [sum(p[key]) / len(p[key]) for p in pts]
            lo = [mean[i] - min(p[key]) for i, p in enumerate(pts)]
            hi = [max(p[key]) - mean[i] for i, p in enumerate(pts)]
            ax.errorbar(R, mean, yerr=[lo, hi], color=color, lw=1, capsize=3, label=f"X/Y = {q:g}")
            for p, y in zip(pts, mean):
                ax.scatter([p["R"]], [y], color=color, s=45, zorder=3,
                           facecolors="none" if p["joined"] else color)
        ax.set_xlabel("nucleus tip separation R (nm)")
        ax.set_ylabel(ylabel)
        ax.set_title(f"{label}: {title}", fontsize=10)
        ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


# Files of the study that are corrupt or unreadable are skipped with a note (never a traceback):
# the report says which file and why.
SKIPPED = []


def plot_center_heights(by_n, label):
    """The paper's Fig. 5 (i)-(j): centre height (A) against the particle spacing s (nm), one
    series per layer count n (by_n: {n: [(s_nm, height_A), ...]}), and, for two or more n,
    against s / n^(1/4) (the collapse the paper's stretching-only argument predicts)."""
    collapse = len(by_n) >= 2
    fig, axes = plt.subplots(1, 2 if collapse else 1, figsize=(11 if collapse else 6, 4), squeeze=False)
    for n, pts in sorted(by_n.items()):
        pts = sorted(pts)
        # Dotted: between two measured spacings nothing is measured (the transition is sharp).
        axes[0][0].plot([p[0] for p in pts], [p[1] for p in pts], "o:", label=f"n = {n}")
        if collapse:
            axes[0][1].plot([p[0] / n ** 0.25 for p in pts], [p[1] for p in pts], "o:", label=f"n = {n}")
    # From zero: a conformed centre (0 A) must read as the bottom of the axis, not a mid value.
    heights = [h for pts in by_n.values() for _, h in pts]
    low, top = min([0.0] + heights), max([1.0] + heights)
    for ax in axes[0]:
        ax.set_ylim(low - 0.03 * (top - low), top + 0.05 * (top - low))
    axes[0][0].set_xlabel("particle spacing s (nm)")
    axes[0][0].set_ylabel("centre height (A)")
    axes[0][0].set_title(f"{label}: centre height against spacing")
    axes[0][0].legend()
    if collapse:
        axes[0][1].set_xlabel("s / n^(1/4) (nm)")
        axes[0][1].set_ylabel("centre height (A)")
        axes[0][1].set_title(f"{label}: collapse with s / n^(1/4)")
        axes[0][1].legend()
    fig.tight_layout()
    return fig


def load_metrics(path):
    """The JSON object in `path`, or None (with a note in SKIPPED) when it is not valid JSON."""
    try:
        with open(path) as f:
            value = json.load(f)
    except (OSError, ValueError) as e:
        SKIPPED.append(f"{path}: not readable as JSON ({type(e).__name__}: {e}); left out of the study figures")
        return None
    if not isinstance(value, dict):
        SKIPPED.append(f"{path}: not a JSON object; left out of the study figures")
        return None
    return value


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    manifest, study_dir, out = sys.argv[1:]
    with open(manifest) as f:
        m = json.load(f)
    made = []
    notes = []  # printed as "note: TEXT": what could not be plotted and why

    # Open against periodic (comparisons across cases), grouped by rule.
    rules = {}
    for c in m["comparisons"]:
        if c.get("across_cases") and c.get("verdict") in ("PASS", "FAIL"):
            p = os.path.join(study_dir, "comparisons", c["id"], "profiles.csv")
            if os.path.exists(p):
                rules.setdefault(c["rule"], []).append((c, p))
    for rule, items in rules.items():
        first, _ = read_profiles(items[0][1])
        names = list(first.keys())[:2]
        fig, axes = plt.subplots(len(items), len(names), figsize=(6 * len(names), 3.2 * len(items)), squeeze=False)
        for row, (c, path) in enumerate(items):
            prof, labels = read_profiles(path)
            for col, name in enumerate(names):
                ax = axes[row][col]
                s, hs = prof[name]
                tags = [f'{c["reference"]["case"]} ({c["reference"]["model"]})', f'{c["other"]["case"]} ({c["other"]["model"]})']
                for k, h in enumerate(hs[:2]):
                    ax.plot(s, h, label=tags[k] if k < len(tags) else labels[k], lw=1.5)
                along = "x" if name.startswith("par") else "y" if name.startswith("perp") else name
                ax.set_title(f'{c["id"]}: {name} profile (along {along})', fontsize=9)
                ax.set_xlabel("s (nm)")
                ax.set_ylabel("h (A)")
                ax.legend(fontsize=8)
        fig.tight_layout()
        name = f"study-{rule}-profiles.png"
        fig.savefig(os.path.join(out, name), dpi=100)
        plt.close(fig)
        made.append((name, f"{rule}: height profiles of the reference and the other case along x (parallel to the particle pair) and y (perpendicular), one row per pair of cases"))

    # Centre height against spacing per layer count (and the s / n^(1/4) collapse).
    points = {}
    for case in m["cases"]:
        scen = os.path.join(study_dir, case["scenario"])
        if not os.path.exists(scen):
            continue
        s, n, series = spacing_nm(scen)
        for model in case["models"]:
            mf = os.path.join(study_dir, "cases", case["name"], f"measure-{model}", "metrics.json")
            if s is None or not os.path.exists(mf):
                continue
            met = load_metrics(mf)
            hc = find_key(met, "center_height_A") if met is not None else None
            if isinstance(hc, (int, float)):
                # Spacings are compared only within one series (one base scenario).
                entry = points.setdefault((series, model), {"groups": [], "by_n": {}})
                if case.get("group", "") not in entry["groups"]:
                    entry["groups"].append(case.get("group", ""))
                entry["by_n"].setdefault(n, []).append((s, hc))
    for (_, model), entry in points.items():
        by_n = entry["by_n"]
        group = "+".join(g for g in entry["groups"] if g)
        spacings = {s for pts in by_n.values() for s, _ in pts}
        if len(spacings) < 2:
            continue
        collapse = len(by_n) >= 2
        label = f"{group} / {model}" if group else model
        fig = plot_center_heights(by_n, label)
        name = f"study-center-height-{group + '-' if group else ''}{model}.png"
        fig.savefig(os.path.join(out, name), dpi=100)
        plt.close(fig)
        made.append((name, f"{label}: height at the centre of the particle group against the particle spacing s per layer count n" + (", and against s / n^(1/4)" if collapse else "") + "; the dotted lines only join the measured spacings"))

    # Ridges per particle over every measured run, one bar per model (pooling models would mix
    # e.g. the CG's ridges with the scalar model's none).
    counts = {}
    for case in m["cases"]:
        for model in case["models"]:
            mf = os.path.join(study_dir, "cases", case["name"], f"measure-{model}", "metrics.json")
            if os.path.exists(mf):
                met = load_metrics(mf)
                r = find_key(met, "ridges_per_particle") if met is not None else None
                if isinstance(r, list):
                    counts.setdefault(model, []).extend(int(x) for x in r if isinstance(x, (int, float)))
    top = max((max(c) for c in counts.values() if c), default=0)
    if top > 0:
        fig, ax = plt.subplots(figsize=(5, 3.5))
        models = [k for k, c in counts.items() if c]
        width = 0.8 / len(models)
        for k, model in enumerate(models):
            n = [counts[model].count(v) for v in range(top + 1)]
            ax.bar([v - 0.4 + width * (k + 0.5) for v in range(top + 1)], n, width=width, label=model)
        ax.set_xticks(range(0, top + 1))
        ax.set_xlabel("ridges leaving a particle")
        ax.set_ylabel("particles")
        ax.set_title("ridges per particle (every measured run)")
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(out, "study-ridges-per-particle.png"), dpi=100)
        plt.close(fig)
        made.append(("study-ridges-per-particle.png", "number of ridges leaving each particle, over every measured run of the study, per model"))

    # Nucleus pairs (paper Fig. 2): xi and mu/nu against R, join / avoid against X/Y and R.
    for (group, model), pts in nucleus_pair_points(m, study_dir).items():
        label = f"{group} / {model}" if group else model
        if len({round(p["R"], 6) for p in pts}) < 2:
            continue
        if not any(p["grown"] for p in pts):
            # Nothing to plot against R: say so instead of drawing zeros.
            notes.append(f"{label}: nucleus pairs: in none of the {len(pts)} measured cases did a wrinkle grow "
                         "beyond its nucleus (delam measure: grown = 0, mu = nu = xi = 0), so there is no "
                         "xi or mu/nu against R to plot (the paper's Fig. 2 needs grown wrinkles)")
            continue
        fig = plot_nucleus_pairs(pts, label)
        name = f"study-nucleus-pairs-{group + '-' if group else ''}{model}.png"
        fig.savefig(os.path.join(out, name), dpi=100)
        plt.close(fig)
        made.append((name, f"{label}: nucleus pairs as in the paper's Fig. 2 ({len(pts)} cases): "
                     "whether the two wrinkles join (circles), form an avoiding pair (crosses) or did not grow (grey squares) against "
                     "X/Y and the tip separation R; the wrinkle extension xi and aspect ratio mu/nu "
                     "against R, one line per X/Y (the mean of the grown wrinkles, bars from the smaller "
                     "to the larger; open markers: the pair joined; cases without a grown wrinkle are left out). X is the tip offset perpendicular "
                     "to the nuclei and Y along them, as in the paper"))

    for name, caption in made:
        print(f"figure: {name}\t{caption}")
    for text in notes + sorted(set(SKIPPED)):
        print(f"note: {text}")


if __name__ == "__main__":
    try:
        main()
    except Exception as e:  # one line for delam's message, never a traceback
        print(f"error: {type(e).__name__}: {e}")
        sys.exit(1)
