#!/usr/bin/python3
"""final.vtu of `delam coarse run` opened with Debian's VTK (python3-vtk9) and meshio
(python3-meshio): every point array (height_A, stress_trace_GPa, id) present, of length N, and
equal to the run's final.dump; the triangles the same in both readers.

usage: check_vtu.py DELAM SOURCE_DIR WORK_DIR      (exit status 0 = pass)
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
    scenario = os.path.join(source, "inputs", "smoke-two-particles.toml")
    p = subprocess.run([delam, "coarse", "run", scenario, "-o", run, "--steps", "20000", "-q"],
                       capture_output=True, text=True)
    check(p.returncode == 0, "coarse run exits 0" + ("" if p.returncode == 0 else ": " + p.stderr.strip()))
    if p.returncode != 0:
        return 1
    vtu = os.path.join(run, "final.vtu")
    check(not os.path.exists(os.path.join(run, "final.vtk")), "no legacy final.vtk")
    dump = read_dump(os.path.join(run, "final.dump"))
    n = len(dump["id"])
    xyz = np.column_stack([dump[c] for c in (("xu", "yu", "zu") if "xu" in dump else ("x", "y", "z"))])
    # Smoke scenario defaults: stress_area 12.5 A^2, layer_thickness 3 A, 1 layer (README stress).
    trace = (dump["sxx"] + dump["syy"] + dump["szz"]) * 1e-4 / (12.5 * 3.0)
    expected = {"height_A": xyz[:, 2], "stress_trace_GPa": trace, "id": dump["id"]}

    reader = vtkXMLUnstructuredGridReader()
    reader.SetFileName(vtu)
    reader.Update()
    grid = reader.GetOutput()
    check(grid.GetNumberOfPoints() == n, f"VTK: {grid.GetNumberOfPoints()} points (final.dump: {n})")
    pd = grid.GetPointData()
    names = sorted(pd.GetArrayName(k) for k in range(pd.GetNumberOfArrays()))
    check(names == sorted(expected), f"VTK: point arrays {names}")
    vtk_ids = vtk_to_numpy(pd.GetArray("id")) if pd.GetArray("id") else np.arange(n)
    order = np.argsort(vtk_ids)
    vtk_points = vtk_to_numpy(grid.GetPoints().GetData())[order]
    check(np.allclose(vtk_points, xyz, rtol=0, atol=1e-9),
          f"VTK: points equal final.dump (max diff {np.abs(vtk_points - xyz).max():.2e} A)")
    for name, want in expected.items():
        arr = pd.GetArray(name)
        got = vtk_to_numpy(arr)[order] if arr else np.array([])
        check(len(got) == n and np.allclose(got, want, rtol=1e-12, atol=1e-12),
              f"VTK: {name} has {len(got)} values equal to final.dump")
    vtk_cells = grid.GetNumberOfCells()
    check(vtk_cells > 0 and all(grid.GetCellType(k) == 5 for k in range(vtk_cells)),
          f"VTK: {vtk_cells} triangle cells")

    mesh = meshio.read(vtu)
    check(len(mesh.points) == n, f"meshio: {len(mesh.points)} points")
    check(sorted(mesh.point_data) == sorted(expected), f"meshio: point data {sorted(mesh.point_data)}")
    m_order = np.argsort(mesh.point_data["id"]) if "id" in mesh.point_data else np.arange(n)
    check(np.allclose(mesh.points[m_order], xyz, rtol=0, atol=1e-9), "meshio: points equal final.dump")
    for name, want in expected.items():
        got = np.asarray(mesh.point_data.get(name, []))[m_order] if name in mesh.point_data else np.array([])
        check(len(got) == n and np.allclose(got, want, rtol=1e-12, atol=1e-12),
              f"meshio: {name} has {len(got)} values equal to final.dump")
    triangles = mesh.cells_dict.get("triangle", np.empty((0, 3)))
    check(len(triangles) == vtk_cells, f"meshio: {len(triangles)} triangles (VTK: {vtk_cells})")
    if len(triangles):
        check(triangles.min() >= 0 and triangles.max() < n, "meshio: triangle corners index points")
    print(f"{len(FAILURES)} failure(s)")
    return 1 if FAILURES else 0


if __name__ == "__main__":
    sys.exit(main())
