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
  - the ridges-per-particle histogram over every measured run.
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
    with open(scenario_file, "rb") as f:
        sc = tomllib.load(f)
    ps = [p["center_nm"] for p in sc.get("particles", [])]
    d = [math.dist(a, b) for i, a in enumerate(ps) for b in ps[:i]]
    return (min(d) if d else None), int(sc.get("sheet", {}).get("layers", 1))


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    manifest, study_dir, out = sys.argv[1:]
    with open(manifest) as f:
        m = json.load(f)
    made = []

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
        s, n = spacing_nm(scen)
        for model in case["models"]:
            mf = os.path.join(study_dir, "cases", case["name"], f"measure-{model}", "metrics.json")
            if s is None or not os.path.exists(mf):
                continue
            with open(mf) as f:
                hc = find_key(json.load(f), "center_height_A")
            if isinstance(hc, (int, float)):
                # Spacings are compared only within a group (one base scenario).
                points.setdefault((case.get("group", ""), model), {}).setdefault(n, []).append((s, hc))
    for (group, model), by_n in points.items():
        spacings = {s for pts in by_n.values() for s, _ in pts}
        if len(spacings) < 2:
            continue
        collapse = len(by_n) >= 2
        fig, axes = plt.subplots(1, 2 if collapse else 1, figsize=(11 if collapse else 6, 4), squeeze=False)
        for n, pts in sorted(by_n.items()):
            pts.sort()
            axes[0][0].plot([p[0] for p in pts], [p[1] for p in pts], "o-", label=f"n = {n}")
            if collapse:
                axes[0][1].plot([p[0] / n ** 0.25 for p in pts], [p[1] for p in pts], "o-", label=f"n = {n}")
        axes[0][0].set_xlabel("particle spacing s (nm)")
        axes[0][0].set_ylabel("centre height (A)")
        label = f"{group} / {model}" if group else model
        axes[0][0].set_title(f"{label}: centre height against spacing")
        axes[0][0].legend()
        if collapse:
            axes[0][1].set_xlabel("s / n^(1/4) (nm)")
            axes[0][1].set_ylabel("centre height (A)")
            axes[0][1].set_title(f"{label}: collapse with s / n^(1/4)")
            axes[0][1].legend()
        fig.tight_layout()
        name = f"study-center-height-{group + '-' if group else ''}{model}.png"
        fig.savefig(os.path.join(out, name), dpi=100)
        plt.close(fig)
        made.append((name, f"{label}: height at the centre of the particle group against the particle spacing s per layer count n" + (", and against s / n^(1/4)" if collapse else "")))

    # Ridges per particle over every measured run.
    counts = []
    for case in m["cases"]:
        for model in case["models"]:
            mf = os.path.join(study_dir, "cases", case["name"], f"measure-{model}", "metrics.json")
            if os.path.exists(mf):
                with open(mf) as f:
                    r = find_key(json.load(f), "ridges_per_particle")
                if isinstance(r, list):
                    counts += [int(x) for x in r if isinstance(x, (int, float))]
    if counts and max(counts) > 0:
        fig, ax = plt.subplots(figsize=(5, 3.5))
        ax.hist(counts, bins=range(0, max(counts) + 2), align="left", rwidth=0.8)
        ax.set_xticks(range(0, max(counts) + 1))
        ax.set_xlabel("ridges leaving a particle")
        ax.set_ylabel("particles")
        ax.set_title("ridges per particle (every measured run)")
        fig.tight_layout()
        fig.savefig(os.path.join(out, "study-ridges-per-particle.png"), dpi=100)
        plt.close(fig)
        made.append(("study-ridges-per-particle.png", "number of ridges leaving each particle, over every measured run of the study"))

    for name, caption in made:
        print(f"figure: {name}\t{caption}")


if __name__ == "__main__":
    main()
