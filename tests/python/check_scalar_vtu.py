#!/usr/bin/python3
"""final.vtu of `delam scalar run` opened with Debian's VTK (python3-vtk9) and meshio
(python3-meshio): the point arrays (height_A, substrate_A, attachment, id) of length N and equal
to the run's final.dump, the points on the site lattice, the cells quads of that lattice in both
readers.

usage: check_scalar_vtu.py DELAM SOURCE_DIR WORK_DIR      (exit status 0 = pass)
"""
import os
import shutil
import subprocess
import sys
import warnings

import numpy as np

warnings.filterwarnings("ignore")
import meshio  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader  # noqa: E402

from vtu_checks import FAILURES, check, read_dump  # noqa: E402


def main():
    if len(sys.argv) != 4:
        print(__doc__)
        return 2
    delam, source, work = sys.argv[1:]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    run = os.path.join(work, "run")
    scenario = os.path.join(source, "inputs", "scalar-smoke.toml")
    p = subprocess.run([delam, "scalar", "run", scenario, "-o", run, "-q"], capture_output=True, text=True)
    check(p.returncode == 0, "scalar run exits 0" + ("" if p.returncode == 0 else ": " + p.stderr.strip()))
    if p.returncode != 0:
        return 1
    check(not os.path.exists(os.path.join(run, "final.vtk")), "no legacy final.vtk")
    dump = read_dump(os.path.join(run, "final.dump"))
    n = len(dump["id"])
    xyz = np.column_stack([dump["x"], dump["y"], dump["z"]])
    expected = {"height_A": dump["z"], "substrate_A": dump["substrate_z"],
                "attachment": dump["attachment"], "id": dump["id"]}
    nx = len(np.unique(dump["x"]))
    ny = len(np.unique(dump["y"]))
    check(nx * ny == n, f"{nx} x {ny} lattice sites = {n} dump rows")

    reader = vtkXMLUnstructuredGridReader()
    reader.SetFileName(os.path.join(run, "final.vtu"))
    reader.Update()
    grid = reader.GetOutput()
    check(grid.GetNumberOfPoints() == n, f"VTK: {grid.GetNumberOfPoints()} points (final.dump: {n})")
    check(grid.GetNumberOfCells() == (nx - 1) * (ny - 1),
          f"VTK: {grid.GetNumberOfCells()} cells ((nx-1)(ny-1) = {(nx - 1) * (ny - 1)})")
    types = {grid.GetCellType(k) for k in range(grid.GetNumberOfCells())}
    check(types == {9}, f"VTK: cell types {sorted(types)} (9 = VTK_QUAD)")
    pd = grid.GetPointData()
    names = sorted(pd.GetArrayName(k) for k in range(pd.GetNumberOfArrays()))
    check(names == sorted(expected), f"VTK: point arrays {names}")
    ids = vtk_to_numpy(pd.GetArray("id")) if pd.GetArray("id") else np.arange(n)
    order = np.argsort(ids)
    points = vtk_to_numpy(grid.GetPoints().GetData())[order]
    check(np.allclose(points, xyz, rtol=0, atol=1e-6),
          f"VTK: points equal final.dump (max diff {np.abs(points - xyz).max():.2e} A)")
    for name, want in expected.items():
        arr = pd.GetArray(name)
        got = vtk_to_numpy(arr)[order] if arr else np.array([])
        # final.dump carries %g-style text; the mesh the exact doubles.
        check(len(got) == n and np.allclose(got, want, rtol=1e-6, atol=1e-6),
              f"VTK: {name} equals final.dump")

    mesh = meshio.read(os.path.join(run, "final.vtu"))
    check(mesh.points.shape == (n, 3), f"meshio: points {mesh.points.shape}")
    quads = [c.data for c in mesh.cells if c.type == "quad"]
    check(len(quads) == 1 and quads[0].shape == ((nx - 1) * (ny - 1), 4),
          f"meshio: one quad block {[c.type for c in mesh.cells]}")
    check(sorted(mesh.point_data) == sorted(expected), f"meshio: point data {sorted(mesh.point_data)}")
    if quads:
        # Each quad's corners are one lattice cell: two x and two y values, a apart.
        corners = mesh.points[quads[0]]
        span_x = np.ptp(corners[:, :, 0], axis=1)
        span_y = np.ptp(corners[:, :, 1], axis=1)
        a = np.diff(np.unique(dump["x"]))[0]
        check(np.allclose(span_x, a) and np.allclose(span_y, a), f"meshio: every quad is one {a:.3f} A cell")
    print("PASS" if not FAILURES else f"FAIL ({len(FAILURES)})")
    return 1 if FAILURES else 0


if __name__ == "__main__":
    sys.exit(main())
