#!/usr/bin/python3
"""study_plots.py's centre-height figure groups cases by base scenario, not by study group.

    study_plots_test.py SOURCE_DIR WORK_DIR

The paper's Fig. 5 study files put each layer count in its own group (the 10-layer sheet needs
its own mass), so a figure per group would never show the s / n^(1/4) collapse. Builds a study
directory by hand (manifest, case scenarios and the metrics.json `delam measure` writes, only the
keys the script reads) with layer counts 1 and 2 in two groups on one sheet, plus a third group on
a different sheet, runs the script and checks: one collapse figure for the two groups (both n in
it), a separate figure for the other sheet, and the PNGs exist and are non-empty.
"""
import json
import os
import shutil
import subprocess
import sys


def scenario(size_nm, layers, s_nm, mass=None):
    lines = ["schema = 1", 'name = "fig5"', "[sheet]", f"size_nm = [{size_nm}, {size_nm}]",
             'boundary = "open"', f"layers = {layers}", "[coarse]", "coarsening = 4"]
    if mass is not None:
        lines.append(f"mass = {mass}")
    for x, y in ((0, 0), (s_nm, 0), (0, 1.05 * s_nm), (s_nm, 1.05 * s_nm)):
        lines += ["[[particles]]", f"center_nm = [{x}, {y}]", "diameter_nm = 8"]
    return "\n".join(lines) + "\n"


def main():
    source, work = sys.argv[1:]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(os.path.join(work, "out"))
    cases = []
    plan = [("n1", 600, 1, 60, 48.0, None), ("n1", 600, 1, 100, 0.0, None),
            ("n2", 600, 2, 60, 50.0, 2.0), ("n2", 600, 2, 120, 0.0, 2.0),
            ("small", 300, 1, 60, 30.0, None), ("small", 300, 1, 100, 0.0, None)]
    for group, size, n, s, h, mass in plan:
        name = f"{group}-s{s}"
        d = os.path.join(work, "cases", name)
        os.makedirs(os.path.join(d, "measure-coarse"))
        with open(os.path.join(d, "scenario.toml"), "w") as f:
            f.write(scenario(size, n, s, mass))
        with open(os.path.join(d, "measure-coarse", "metrics.json"), "w") as f:
            json.dump({"metrics": {"center_height_A": h}}, f)
        cases.append({"name": name, "group": group, "models": ["coarse"],
                      "scenario": f"cases/{name}/scenario.toml"})
    with open(os.path.join(work, "manifest.json"), "w") as f:
        json.dump({"cases": cases, "comparisons": []}, f)
    script = os.path.join(source, "study", "python", "study_plots.py")
    r = subprocess.run(["/usr/bin/python3", script, os.path.join(work, "manifest.json"), work,
                        os.path.join(work, "out")], capture_output=True, text=True)
    print(r.stdout, r.stderr)
    assert r.returncode == 0, r.returncode
    figures = dict(line[len("figure: "):].split("\t", 1) for line in r.stdout.splitlines()
                   if line.startswith("figure: study-center-height"))
    assert set(figures) == {"study-center-height-n1+n2-coarse.png",
                            "study-center-height-small-coarse.png"}, figures
    assert "s / n^(1/4)" in figures["study-center-height-n1+n2-coarse.png"]
    assert "s / n^(1/4)" not in figures["study-center-height-small-coarse.png"]
    for name in figures:
        assert os.path.getsize(os.path.join(work, "out", name)) > 10000, name
    print("ok")


if __name__ == "__main__":
    main()
