#!/usr/bin/python3
"""Superposition check of the scalar model (docs/model.md "Scalar height-field model"; paper Fig. 7, docs/validation/paper-fig7-scalar-vs-cg.md).

usage: scalar_superposition.py TWO_RUN ONE_RUN [--png FILE]

TWO_RUN: `delam scalar run` on inputs/scalar-fig6.toml (protrusions at x = -X and +X);
ONE_RUN: the same on inputs/scalar-fig6-one.toml (only the protrusion at x = -X). The field of
the protrusion at +X alone is the mirror image x -> -x of ONE_RUN (the lattice is symmetric about
x = 0), so the superposition is z_one(x, y) + z_one(-x, y). Prints the largest |z_two - sum| over
the whole sheet, over the sites where the two single fields do not overlap (the smaller of the
two below 1 % of the protrusion height), and the heights between the protrusions; with --png a
figure of the two fields, their difference, and the profile along the protrusion line.
"""
import argparse
import json
import sys

import numpy as np


def read_run(run):
    with open(f"{run}/run.json") as f:
        manifest = json.load(f)
    if manifest.get("format") != "delam-run" or manifest.get("version") != 1:
        sys.exit(f"{run}/run.json: not a delam-run v1 manifest")
    if manifest.get("model") != "scalar":
        sys.exit(f"{run}/run.json: model is {manifest.get('model')!r}, expected 'scalar'")
    with open(f"{run}/summary.json") as f:
        summary = json.load(f)
    nx, ny = summary["lattice"]["nx"], summary["lattice"]["ny"]
    dump = f"{run}/{manifest['outputs']['final_dump']}"
    with open(dump) as f:
        lines = f.readlines()
    head = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    cols = lines[head].split()[2:]
    data = np.loadtxt(lines[head + 1:])
    data = data[np.argsort(data[:, cols.index("id")])]
    if data.shape[0] != nx * ny:
        sys.exit(f"{dump}: {data.shape[0]} sites, summary says {nx} x {ny}")
    grid = lambda name: data[:, cols.index(name)].reshape(ny, nx) / 10.0  # nm
    return grid("x"), grid("y"), grid("z"), summary


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("two")
    ap.add_argument("one")
    ap.add_argument("--png")
    a = ap.parse_args()
    x, y, z2, s2 = read_run(a.two)
    x1, _, z1, s1 = read_run(a.one)
    if z1.shape != z2.shape or not np.allclose(x, x1):
        sys.exit("the two runs are not on the same lattice")
    if not np.allclose(x[:, ::-1], -x):
        sys.exit("the lattice is not symmetric about x = 0")
    left, right = z1, z1[:, ::-1]
    total = left + right
    diff = z2 - total
    top = max(z2.max(), 1e-12)
    apart = np.minimum(left, right) < 0.01 * top
    j0 = np.argmin(np.abs(y[:, 0]))
    mid = np.argmin(np.abs(x[0, :]))
    print(f"two protrusions: {s2['iterations']} iterations, {s2['wall_seconds']:.1f} s, "
          f"free sites {s2['sites']['free']}; one: {s1['iterations']} iterations, "
          f"{s1['wall_seconds']:.1f} s, free sites {s1['sites']['free']}")
    print(f"max |z_two - (z_left + z_right)| = {np.abs(diff).max():.4g} nm over the whole sheet, "
          f"{np.abs(diff[apart]).max():.4g} nm where the single fields do not overlap "
          f"({100 * apart.mean():.1f} % of the sites)")
    print(f"free sites: two {s2['sites']['free']}, 2 x one {2 * s1['sites']['free']}")
    print(f"height midway between the protrusions (x = 0, y = 0): two {z2[j0, mid]:.4g} nm, "
          f"sum of singles {total[j0, mid]:.4g} nm")
    if a.png:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        ext = [x.min(), x.max(), y.min(), y.max()]
        fig, ax = plt.subplots(1, 4, figsize=(20, 4.6))
        for k, (field, title) in enumerate([(z2, "two protrusions: z (nm)"),
                                            (total, "sum of one-protrusion fields (nm)"),
                                            (diff, "difference (nm)")]):
            im = ax[k].imshow(field, origin="lower", extent=ext,
                              cmap="viridis" if k < 2 else "RdBu_r",
                              vmin=None if k < 2 else -np.abs(diff).max(),
                              vmax=None if k < 2 else np.abs(diff).max())
            ax[k].set_title(title)
            ax[k].set_xlabel("x (nm)")
            ax[k].set_ylabel("y (nm)")
            fig.colorbar(im, ax=ax[k], shrink=0.8)
        ax[3].plot(x[j0], z2[j0], label="two protrusions")
        ax[3].plot(x[j0], total[j0], "--", label="sum of singles")
        ax[3].plot(x[j0], left[j0], ":", label="left alone")
        ax[3].set_xlabel("x (nm) along the protrusion line (y = 0)")
        ax[3].set_ylabel("z (nm)")
        ax[3].set_yscale("symlog", linthresh=0.01)
        ax[3].legend()
        ax[3].set_title("profile along the protrusion line")
        fig.tight_layout()
        fig.savefig(a.png, dpi=110)
        print(f"wrote {a.png}")


if __name__ == "__main__":
    main()
