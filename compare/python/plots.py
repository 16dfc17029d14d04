#!/usr/bin/python3
"""Figures of `delam measure` / `delam compare` (matplotlib, Agg backend), from their HDF5 files.

    plots.py measure DIR/measure.h5 DIR   -> height.png, profiles.png, stress_trace.png (with stress)
    plots.py compare DIR/compare.h5 DIR   -> heights.png (one colour scale), difference.png,
                                             profiles.png (overlays), stress_trace.png (with stress)
Run with /usr/bin/python3 (Debian's numpy, h5py, matplotlib).
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import h5py
import matplotlib.pyplot as plt
import numpy as np

FORMATS = {"measure": "delam-measure", "compare": "delam-compare"}


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def extent_nm(f):
    x = f["grid/x_A"][:] / 10.0
    y = f["grid/y_A"][:] / 10.0
    dx = (x[1] - x[0]) if len(x) > 1 else 0.5
    dy = (y[1] - y[0]) if len(y) > 1 else 0.5
    return [x[0] - dx / 2, x[-1] + dx / 2, y[0] - dy / 2, y[-1] + dy / 2]


def run_names(f):
    if "runs" in f.attrs:
        return [text(n) for n in f.attrs["runs"]]
    return list(f["runs"].keys())


class PlotError(Exception):
    """A figure that cannot be made; main() turns it into one error line."""


def attached(run):
    return int(run.attrs.get("sheet_attached", 1)) != 0


def draw_particles(ax, run, color="w"):
    """Particle footprints; white on viridis heights, black on the white-centred stress map."""
    if "particles/center_nm" not in run:
        return
    c = run["particles/center_nm"][:]
    d = run["particles/diameter_nm"][:]
    for (x, y), di in zip(c.reshape(-1, 2), d):
        ax.add_patch(plt.Circle((x, y), di / 2, fill=False, color=color, lw=0.9))


def draw_skeleton(ax, run, f):
    s = run["skeleton"][:]
    x = f["grid/x_A"][:] / 10.0
    y = f["grid/y_A"][:] / 10.0
    j, i = np.nonzero(s != 0)
    ax.plot(x[i], y[j], ",", color="k", alpha=0.6)


def height_maps(f, names, out, title):
    runs = [f["runs"][n] for n in names]
    hs = [np.ma.masked_invalid(r["height_A"][:]) for r in runs]
    if not any(h.count() for h in hs):
        raise PlotError(f"no finite height on the grid for {', '.join(names)}: no height map to draw")
    vmin = min(float(h.min()) for h in hs if h.count())
    vmax = max(float(h.max()) for h in hs if h.count())
    n = len(runs)
    fig, axes = plt.subplots(1, n, figsize=(4.6 * n + 1, 4.4), squeeze=False, constrained_layout=True)
    ext = extent_nm(f)
    im = None
    for ax, r, h, name in zip(axes[0], runs, hs, names):
        im = ax.imshow(h, origin="lower", extent=ext, cmap="viridis", vmin=vmin, vmax=vmax, interpolation="nearest")
        draw_skeleton(ax, r, f)
        draw_particles(ax, r)
        note = "" if attached(r) else "\nno sheet attached: heights above z = 0"
        ax.set_title(f"{name} ({text(r.attrs['model'])}){note}")
        ax.set_xlabel("x (nm)")
        ax.set_ylabel("y (nm)")
        ax.set_aspect("equal")
    fig.colorbar(im, ax=list(axes[0]), label="h = z - z_conformed (A)")
    fig.suptitle(title)
    fig.savefig(out, dpi=110)
    plt.close(fig)


def difference_maps(f, out):
    diffs = f["differences"]
    names = list(diffs.keys())
    if not names:
        return
    ds = [np.ma.masked_invalid(diffs[n][:]) for n in names]
    lim = max(float(abs(d).max()) for d in ds if d.count()) if any(d.count() for d in ds) else 1.0
    lim = lim if lim > 0 else 1.0
    fig, axes = plt.subplots(1, len(ds), figsize=(4.6 * len(ds) + 1, 4.4), squeeze=False, constrained_layout=True)
    im = None
    for ax, d, n in zip(axes[0], ds, names):
        im = ax.imshow(d, origin="lower", extent=extent_nm(f), cmap="RdBu_r", vmin=-lim, vmax=lim, interpolation="nearest")
        ax.set_title(n.replace("_minus_", " - "))
        ax.set_xlabel("x (nm)")
        ax.set_ylabel("y (nm)")
        ax.set_aspect("equal")
    fig.colorbar(im, ax=list(axes[0]), label="dh (A)")
    fig.savefig(out, dpi=110)
    plt.close(fig)


def profiles(f, names, out):
    first = f["runs"][names[0]]["profiles"]
    pnames = list(first.keys())
    if not pnames:
        return
    fig, axes = plt.subplots(len(pnames), 1, figsize=(7.5, 2.8 * len(pnames)), squeeze=False, constrained_layout=True)
    for ax, p in zip(axes[:, 0], pnames):
        for n in names:
            g = f["runs"][n]["profiles"][p]
            ax.plot(g["s_nm"][:], g["h_A"][:], label=n)
        ax.set_title(p)
        ax.set_xlabel("s (nm)")
        ax.set_ylabel("h (A)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.savefig(out, dpi=110)
    plt.close(fig)


def stress_maps(f, names, out):
    """Tr(sigma) of the whole sheet; the delaminated region (h > threshold) is outlined, not
    hidden, so that a sheet lifted everywhere still shows its stress. Returns False (and writes
    nothing) when no run has a finite trace."""
    runs = [(n, f["runs"][n]) for n in names if "stress_trace_GPa" in f["runs"][n]]
    runs = [(n, r) for n, r in runs if np.isfinite(r["stress_trace_GPa"][:]).any()]
    if not runs:
        return False
    fig, axes = plt.subplots(1, len(runs), figsize=(4.6 * len(runs) + 1, 4.4), squeeze=False, constrained_layout=True)
    x = f["grid/x_A"][:] / 10.0
    y = f["grid/y_A"][:] / 10.0
    for ax, (n, r) in zip(axes[0], runs):
        tr = r["stress_trace_GPa"][:]
        h = r["height_A"][:]
        thr = float(r.attrs["threshold_A"])
        shown = np.ma.masked_invalid(tr)
        lim = float(np.percentile(np.abs(shown.compressed()), 99))
        lim = lim if lim > 0 else max(float(np.abs(shown.compressed()).max()), 1e-12)
        im = ax.imshow(shown, origin="lower", extent=extent_nm(f), cmap="RdBu_r", vmin=-lim, vmax=lim, interpolation="nearest")
        lifted = np.where(np.isfinite(h), (h > thr).astype(float), 0.0)
        if 0 < lifted.sum() < lifted.size and len(x) > 1 and len(y) > 1:
            ax.contour(x, y, lifted, levels=[0.5], colors="k", linewidths=0.6)
        draw_particles(ax, r, color="k")
        note = "" if attached(r) else "\nno sheet attached (all of it lifted)"
        ax.set_title(f"Tr(sigma) {n}{note}")
        ax.set_xlabel("x (nm)")
        ax.set_ylabel("y (nm)")
        ax.set_aspect("equal")
        fig.colorbar(im, ax=ax, label="GPa (clipped at the 99th percentile of |Tr|)")
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return True


def main():
    if len(sys.argv) != 4 or sys.argv[1] not in FORMATS:
        sys.exit(__doc__)
    mode, path, out = sys.argv[1:]
    with h5py.File(path, "r") as f:
        fmt = text(f.attrs.get("format", ""))
        if fmt != FORMATS[mode] or int(f.attrs.get("format_version", 0)) != 1:
            sys.exit(f"{path}: format {fmt!r} version {f.attrs.get('format_version')} is not {FORMATS[mode]} v1")
        names = run_names(f)
        scenario = text(f.attrs.get("scenario_name", ""))
        made = []
        if mode == "measure":
            height_maps(f, names, os.path.join(out, "height.png"), f"scenario {scenario}")
            made.append("height.png")
        else:
            height_maps(f, names, os.path.join(out, "heights.png"), f"scenario {scenario}: one colour scale")
            difference_maps(f, os.path.join(out, "difference.png"))
            made += ["heights.png", "difference.png"]
        profiles(f, names, os.path.join(out, "profiles.png"))
        made.append("profiles.png")
        skipped = []
        if any("stress_trace_GPa" in f["runs"][n] for n in names):
            if stress_maps(f, names, os.path.join(out, "stress_trace.png")):
                made.append("stress_trace.png")
            else:
                skipped.append("stress_trace.png (no finite stress on the grid)")
    print("figures: " + ", ".join(made) + ("; not written: " + ", ".join(skipped) if skipped else ""))


if __name__ == "__main__":
    try:
        main()
    except Exception as e:  # one line for delam's error message, never a traceback
        where = ""
        tb = e.__traceback__
        while tb is not None and tb.tb_next is not None:
            tb = tb.tb_next
        if tb is not None and not isinstance(e, PlotError):
            where = f" (plots.py line {tb.tb_lineno})"
        msg = " ".join(str(e).split())
        sys.stderr.write(f"plots.py: {type(e).__name__}: {msg}{where}\n")
        sys.exit(1)
