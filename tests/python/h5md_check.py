#!/usr/bin/python3
"""Open delam H5MD files with h5py and Debian's MDAnalysis H5MDReader; print a JSON report.

    h5md_check.py FILE [FILE ...]
"""
import json
import sys
import warnings

warnings.filterwarnings("ignore")
import h5py
import numpy as np
from MDAnalysis.coordinates.H5MD import H5MDReader


def attr(obj, name):
    v = obj.attrs[name]
    if isinstance(v, bytes):
        return v.decode()
    if isinstance(v, np.ndarray):
        return [x.decode() if isinstance(x, bytes) else (x.item() if hasattr(x, "item") else x) for x in v]
    return v.item() if hasattr(v, "item") else v


def report(path):
    out = {"file": path}
    with h5py.File(path, "r") as f:
        sheet = f["particles/sheet"]
        out["h5md_version"] = attr(f["h5md"], "version")
        out["creator"] = attr(f["h5md/creator"], "name")
        out["boundary"] = attr(sheet["box"], "boundary")
        out["delam_boundary"] = attr(sheet["box"], "delam_boundary")
        out["shapes"] = {name: list(sheet[name + "/value"].shape) for name in ("position", "velocity", "force", "stress")
                         if name in sheet}
        out["units"] = {name: attr(sheet[name + "/value"], "unit") for name in out["shapes"]}
        out["time_unit"] = attr(sheet["position/time"], "unit")
        out["id_shape"] = list(sheet["id"].shape)
        out["has_edges"] = "edges" in sheet["box"]
        out["first_step"] = int(sheet["position/step"][0])
        out["steps"] = [int(x) for x in sheet["position/step"][()]]
        out["observable_units"] = {k: attr(f["observables"][k]["value"], "unit")
                                   for k in f.get("observables", {}) if "unit" in f["observables"][k]["value"].attrs}
        if out["has_edges"]:
            edges = sheet["box/edges"]
            out["edges_unit"] = attr(edges["value"], "unit")

            def address(ds):
                info = h5py.h5o.get_info(ds.id)
                return (info.fileno, info.addr)
            # H5MD 1.1: box/edges step and time are hard links to the position's.
            out["edges_step_is_position_step"] = address(edges["step"]) == address(sheet["position/step"])
            out["edges_time_is_position_time"] = address(edges["time"]) == address(sheet["position/time"])
        out["observables"] = {k: list(f["observables"][k]["value"].shape) for k in f.get("observables", {})}
        out["model"] = attr(f["parameters/delam"], "model")
        positions_h5py = sheet["position/value"][-1]
    has_force = "force" in out["shapes"]
    try:
        r = H5MDReader(path)
        out["mda_default"] = "ok"
    except Exception as e:  # MDAnalysis does not know "eV angstrom-1"
        out["mda_default"] = f"{type(e).__name__}: {e}"
        r = H5MDReader(path, convert_units=False)
    out["mda_n_atoms"] = r.n_atoms
    out["mda_n_frames"] = r.n_frames
    r[0]
    out["mda_first_step"] = int(r.ts.data["step"])
    r[r.n_frames - 1]
    ts = r.ts
    out["mda_dimensions"] = None if ts.dimensions is None else [float(x) for x in ts.dimensions]
    out["mda_time"] = float(ts.time)
    out["mda_step"] = int(ts.data["step"])
    out["mda_units"] = r.units
    out["mda_max_position_error"] = float(np.abs(ts.positions - positions_h5py).max())
    out["mda_observables"] = sorted(k for k in ts.data if k not in ("step", "dt", "time"))
    if has_force:
        out["mda_force_z_59"] = float(ts.forces[59][2])
    return out


print(json.dumps([report(p) for p in sys.argv[1:]]))
