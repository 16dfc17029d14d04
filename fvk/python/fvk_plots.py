#!/usr/bin/python3
"""Figures of `delam fvk` and `delam fvk --from-run` (matplotlib, Agg), from their decay.h5.

    fvk_plots.py DIR/decay.h5 DIR   -> trace_map.png (Tr(sigma) map, interiors masked, slice lines)
                                       slices.png (|Tr(sigma)| against distance from the tip,
                                       log-log, with the fitted power laws over their ranges)
Run with /usr/bin/python3 (Debian's numpy, h5py, matplotlib).
"""
import sys

import matplotlib

matplotlib.use("Agg")
import h5py
import matplotlib.colors as mcolors
import matplotlib.pyplot as plt
import numpy as np

FORMAT, VERSION = "delam-fvk-decay", 1
COLORS = {"along_front": "tab:red", "along_behind": "tab:orange", "across": "tab:blue"}


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def main(h5, out):
    with h5py.File(h5, "r") as f:
        if text(f.attrs.get("format", "")) != FORMAT or int(f.attrs.get("format_version", 0)) != VERSION:
            sys.exit(f"{h5}: not a {FORMAT} v{VERSION} file")
        title = text(f.attrs["title"])
        tip = np.array([f.attrs["tip_nm_x"], f.attrs["tip_nm_y"]], dtype=float)
        axis = np.array([f.attrs["front_direction_x"], f.attrs["front_direction_y"]], dtype=float)
        x = f["map/x_nm"][:]
        y = f["map/y_nm"][:]
        t = f["map/trace_GPa"][:]
        slices = []
        for name in f["slices"]:
            g = f["slices"][name]
            slices.append((name, g["r_nm"][:], g["trace_GPa"][:], dict(g.attrs)))

    # Map: a symmetric-log colour scale, since the trace spans decades away from the tip.
    fig, ax = plt.subplots(figsize=(6.4, 5.4), constrained_layout=True)
    tm = np.ma.masked_invalid(t)
    vmax = float(np.nanpercentile(np.abs(t), 99.5)) if tm.count() else 1.0
    lin = max(vmax * 1e-3, 1e-12)
    dx = (x[1] - x[0]) if len(x) > 1 else 1.0
    dy = (y[1] - y[0]) if len(y) > 1 else 1.0
    im = ax.imshow(tm, origin="lower", cmap="RdBu_r",
                   extent=[x[0] - dx / 2, x[-1] + dx / 2, y[0] - dy / 2, y[-1] + dy / 2],
                   norm=mcolors.SymLogNorm(linthresh=lin, vmin=-vmax, vmax=vmax, base=10),
                   interpolation="nearest")
    fig.colorbar(im, ax=ax, label="Tr(sigma) (GPa), symmetric log scale")
    perp = np.array([-axis[1], axis[0]])
    span = max(x[-1] - x[0], y[-1] - y[0])
    for name, direction, style in (("along", axis, "-"), ("across", perp, "--")):
        p0 = tip - direction * span
        p1 = tip + direction * span
        ax.plot([p0[0], p1[0]], [p0[1], p1[1]], style, color="red" if name == "along" else "blue",
                lw=0.8, label=f"slice {name}")
    ax.plot([tip[0]], [tip[1]], "k+", ms=8, label="tip")
    ax.set_xlim(x[0], x[-1])
    ax.set_ylim(y[0], y[-1])
    ax.set_xlabel("x (nm)")
    ax.set_ylabel("y (nm)")
    ax.set_aspect("equal")
    ax.legend(loc="lower left", fontsize=7)
    ax.set_title(title + "\n(white: wrinkle interior, h > 2 A, or off the sheet)", fontsize=8)
    fig.savefig(f"{out}/trace_map.png", dpi=120)
    plt.close(fig)

    # Slices: |Tr| log-log, negative values open markers; fitted laws drawn over their range.
    fig, ax = plt.subplots(figsize=(6.4, 4.8), constrained_layout=True)
    for n, (name, r, v, a) in enumerate(slices):
        c = COLORS.get(name, "k")
        ok = np.isfinite(v) & (r > 0) & (v != 0)
        neg = ok & (v < 0)
        pos = ok & (v > 0)
        line = np.where(ok, np.abs(v), np.nan)  # NaN breaks the line at masked points
        ax.loglog(r, line, "-", color=c, lw=0.8, alpha=0.6)
        ax.loglog(r[pos], v[pos], ".", color=c, ms=2.5, label=f"{name} (Tr > 0)")
        ax.loglog(r[neg], -v[neg], "o", mfc="none", color=c, ms=2.5, mew=0.5, label=f"{name} (Tr < 0)")
        if int(a.get("fit_valid", 0)):
            lo, hi = float(a["fit_r_min_nm"]), float(a["fit_r_max_nm"])
            rr = np.geomspace(lo, hi, 50)
            ax.loglog(rr, a["fit_prefactor"] * rr ** (-a["fit_exponent"]), "k--", lw=1.2)
            ax.annotate(f"{name}: {a['fit_exponent']:.4f} ± {a['fit_stderr']:.4f}",
                        (rr[25], a["fit_prefactor"] * rr[25] ** (-a["fit_exponent"])),
                        fontsize=7, xytext=(6, 6 - 14 * n), textcoords="offset points", color=c)
    ax.set_xlabel("distance from the tip r (nm)")
    ax.set_ylabel("|Tr(sigma)| (GPa)")
    ax.set_title(title + "\n(dashed: least-squares power laws over the fit ranges)", fontsize=8)
    ax.legend(fontsize=6, ncol=2)
    ax.grid(True, which="both", alpha=0.2)
    fig.savefig(f"{out}/slices.png", dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
