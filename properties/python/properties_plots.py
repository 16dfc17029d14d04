#!/usr/bin/python3
"""Figures of `delam properties`, from its properties.json (format delam-properties 1).

    properties_plots.py DIR/properties.json DIR  -> elastic.png, bending.png, adhesion.png
Run with /usr/bin/python3 (Debian's numpy and matplotlib).
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

EV_A2_TO_J_M2 = 16.02176634
COLORS = {"coarse": "tab:blue", "coarse-lammps": "tab:cyan", "A": "tab:red", "B": "tab:green"}
LABELS = {"coarse": "CG (native)", "coarse-lammps": "CG deck (LAMMPS)", "A": "AIREBO, model A",
          "B": "AIREBO, model B"}


def elastic(models, out):
    names = [m for m in models if "elastic" in models[m] and models[m].get("sheet_results_from_model") is None]
    if not names:
        return
    fig, axes = plt.subplots(1, len(names), figsize=(4.8 * len(names), 4.2), squeeze=False,
                             constrained_layout=True)
    for ax, name in zip(axes[0], names):
        el = models[name]["elastic"]
        cell = el["cells"][-1]
        d = cell["strain_step"]
        st = cell["states"]
        e = np.array([s["energy_per_area_eV_per_A2"] for s in st]) * EV_A2_TO_J_M2 * 1e3
        # paths through the stencil: uniaxial x (2,0,1), uniaxial y (4,0,3), equibiaxial (8,0,5)
        paths = [("uniaxial x: C11/2 e^2", [2, 0, 1], el["C11_N_per_m"] / 2, "o", "-"),
                 ("uniaxial y: C22/2 e^2", [4, 0, 3], el["C22_N_per_m"] / 2, "s", "--"),
                 ("biaxial e, e: (C11+C22+2C12)/2 e^2", [8, 0, 5],
                  (el["C11_N_per_m"] + el["C22_N_per_m"] + 2 * el["C12_N_per_m"]) / 2, "^", "-"),
                 ("e, -e: (C11+C22-2C12)/2 e^2", [7, 0, 6],
                  (el["C11_N_per_m"] + el["C22_N_per_m"] - 2 * el["C12_N_per_m"]) / 2, "v", "-")]
        s = np.linspace(-d, d, 50)
        for (lab, idx, c, mk, ls), col in zip(paths, ["tab:blue", "tab:orange", "tab:green", "tab:purple"]):
            ax.plot(np.array([-d, 0, d]) * 1e3, e[idx], mk, color=col, mfc="none")
            ax.plot(s * 1e3, c * s * s * 1e3, ls, color=col, lw=1, label=lab)
        ax.set_xlabel("engineering strain e (10^-3; x = armchair / CG rows)")
        ax.set_ylabel("relaxed energy per area (mJ/m^2)")
        ax.set_title(f"{LABELS.get(name, name)}: {cell['cell']}\n"
                     f"E2D = {el['E2D_N_per_m']:.1f} N/m, nu = {el['poisson_xy']:.3f}", fontsize=9)
        ax.legend(fontsize=7)
    # One panel is 4.8 in wide: the title goes on two lines so that it is not clipped.
    sep = " " if len(names) > 1 else "\n"
    fig.suptitle(f"2D elastic constants:{sep}stencil energies (dots) and the quadratic forms (lines)",
                 fontsize=11)
    fig.savefig(out, dpi=110)
    plt.close(fig)


def bending(models, out):
    names = [m for m in models if "bending" in models[m] and models[m].get("sheet_results_from_model") is None]
    if not names:
        return
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.4), constrained_layout=True)
    for name in names:
        b = models[name]["bending"]
        pts = b["points"]
        u = np.array([p["inverse_2R2_per_A2"] for p in pts])
        w = np.array([p["energy_per_area_eV_per_A2"] for p in pts])
        r = np.array([p["radius_A"] for p in pts])
        col = COLORS.get(name, "k")
        ax = axes[0]
        ax.plot(u, w * 1e3, "o", color=col, label=f"{LABELS.get(name, name)}: kappa = {b['kappa_eV']:.4g} eV")
        uu = np.geomspace(u.min() / 1.5, u.max() * 1.5, 100)
        ax.plot(uu, (b["kappa_eV"] * uu + b["quartic_coefficient_eV_A2"] * uu * uu) * 1e3, "-", color=col, lw=1)
        ax.plot(uu, b["kappa_linear_fit_eV"] * uu * 1e3, ":", color=col, lw=1)
        axes[1].plot(r, 100 * (np.array([p["local_kappa_eV"] for p in pts]) / b["kappa_eV"] - 1), "o-",
                     color=col, label=LABELS.get(name, name))
    axes[0].set_xlabel("1 / (2 R^2)  (1/A^2)")
    axes[0].set_ylabel("energy per area relative to flat (meV/A^2)")
    axes[0].set_xscale("log")
    axes[0].set_yscale("log")
    axes[0].set_title("rolled sheets: fit kappa u + c u^2 (line), kappa u (dotted)", fontsize=9)
    axes[0].legend(fontsize=7)
    axes[1].set_xlabel("relaxed radius R (A)")
    axes[1].axhline(0, color="0.6", lw=0.6)
    axes[1].set_ylabel("2 R^2 E/A relative to the fitted kappa (%)")
    axes[1].set_title("small-radius deviation of the local 2 R^2 E/A", fontsize=9)
    axes[1].legend(fontsize=7)
    fig.savefig(out, dpi=110)
    plt.close(fig)


def adhesion(models, out):
    names = [m for m in models if "adhesion" in models[m]]
    if not names:
        return
    finite = any(models[n]["adhesion"]["finite_work_of_adhesion"] for n in names)
    # Without a finite well (only the CG's constant-force adhesion) the second, deepest-well panel
    # would repeat the first on an empty scale: two panels then.
    fig, axes = plt.subplots(1, 3 if finite else 2, figsize=(15 if finite else 10, 4.6),
                             constrained_layout=True)
    near = axes[:2] if finite else axes[:1]
    work = axes[-1]
    wells = {}
    for name in names:
        a = models[name]["adhesion"]
        h = np.array(a["curve"]["height_A"])
        w = np.array(a["curve"]["energy_per_area_eV_per_A2"]) * EV_A2_TO_J_M2
        col = COLORS.get(name, "k")
        if a["finite_work_of_adhesion"]:
            wells[name] = a["work_of_adhesion_J_per_m2"]
            lab = (f"{LABELS.get(name, name)}: Gamma = {a['work_of_adhesion_J_per_m2']:.4g} J/m^2, "
                   f"h0 = {a['equilibrium_height_A']:.3f} A")
        else:
            lab = f"{LABELS.get(name, name)}: constant force, no finite Gamma"
        for ax in near:
            ax.plot(h, w, "-", color=col, lw=1.4, label=lab)
        if "closed_form_eV_per_A2" in a["curve"]:
            cf = np.array(a["curve"]["closed_form_eV_per_A2"]) * EV_A2_TO_J_M2
            axes[0].plot(h[::4], cf[::4], "x", color="k", ms=4, label="model A closed form rho E_lj(h)")
        if not a["finite_work_of_adhesion"]:
            hstar = a.get("height_for_model_A_work_A")
            e0 = a["minimum_energy_per_area_eV_per_A2"] * EV_A2_TO_J_M2
            work.plot(h, w - e0, "-", color=col, lw=1.6, label=f"{LABELS.get(name, name)} (sampled)")
            if hstar:
                slope = a["tail_slope_eV_per_A3"] * EV_A2_TO_J_M2
                hh = np.linspace(h[-1], 1.15 * hstar, 50)
                work.plot(hh, w[-1] - e0 + slope * (hh - h[-1]), "--", color=col, lw=1.2,
                             label="its straight line continued")
                work.axvline(hstar, color=col, lw=0.8, ls=":")
                work.annotate(f"h* = {hstar:.0f} A", (hstar, 0.02), rotation=90, fontsize=8,
                                 ha="right", color=col)
    for name, g in wells.items():
        if name != "A":
            continue  # h* is defined against model A's work of adhesion
        work.axhline(g, color=COLORS.get(name, "k"), lw=1, ls="-.",
                        label=f"Gamma of {LABELS.get(name, name)}")
    axes[0].set_xlim(0.5, 5)
    if finite:
        ga = wells.get("A", 0.3)
        axes[0].set_ylim(-1.4 * ga, 1.2 * ga)
        axes[0].set_title("near the substrate, model A's scale (B's well is off scale: next panel)", fontsize=9)
        gb = max(wells.values())
        axes[1].set_xlim(0.5, 5)
        axes[1].set_ylim(-1.2 * gb, 1.0 * gb)
        axes[1].set_title("near the substrate, the deepest well's scale", fontsize=9)
    else:
        top = max(float(np.max(np.array(models[n]["adhesion"]["curve"]["energy_per_area_eV_per_A2"])[
            np.array(models[n]["adhesion"]["curve"]["height_A"]) >= 0.5])) for n in names) * EV_A2_TO_J_M2
        axes[0].set_ylim(-0.05 * top, 1.1 * top)
        axes[0].set_title("near the substrate (no model with a finite work of adhesion)", fontsize=9)
    work.set_title("work done lifting the CG sheet from h0: E(h) - E(h0)", fontsize=9)
    work.set_ylim(0, 1.3 * max([wells.get("A", 0.3)] + [0.01]))
    for ax in near:
        ax.axhline(0, color="0.6", lw=0.6)
        ax.set_xlabel("height h of the flat sheet above the substrate (A)")
        ax.set_ylabel("energy per area (J/m^2)")
    work.set_xlabel("height h (A)")
    work.set_ylabel("energy per area above the minimum (J/m^2)")
    for ax in axes:
        ax.legend(fontsize=7)
    fig.suptitle("adhesion: energy per area of a flat sheet at height h above the flat substrate")
    fig.savefig(out, dpi=110)
    plt.close(fig)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    with open(sys.argv[1]) as f:
        p = json.load(f)
    if p.get("format") != "delam-properties" or p.get("version") != 1:
        sys.exit(f"{sys.argv[1]}: not a delam-properties version 1 file")
    models = p["models"]
    out = sys.argv[2]
    elastic(models, os.path.join(out, "elastic.png"))
    bending(models, os.path.join(out, "bending.png"))
    adhesion(models, os.path.join(out, "adhesion.png"))
    print("plots: elastic.png bending.png adhesion.png")


if __name__ == "__main__":
    main()
