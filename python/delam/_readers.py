"""Runs, measurements, comparisons, properties and studies as Python objects.

Every delam file is read by delam's C++ readers (``delam._delam``: run.json, LAMMPS dumps,
H5MD, study manifests, scenarios), with their checks and their one-line errors; the
measurement's and comparison's HDF5 files (formats delam-measure / delam-compare, which have no
C++ reader) are read with h5py after their format and version are checked; JSON summaries with
the json module.
"""
import json
import os

import numpy as np

from . import _delam
from ._delam import Error, Scenario

_STRESS = ("sxx", "syy", "szz", "sxy", "sxz", "syz")
_MEASURE_VERSION = 1


def _json_file(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def _inside(directory, key, relative):
    """`relative` (read from `directory`'s run.json / manifest under `key`) resolved inside
    `directory`; refused (delam.Error) when it leaves it (compare::confined_run_path)."""
    return _delam.confined_run_path(os.fspath(directory), key, relative)


class Trajectory:
    """The frames of a run's trajectory.h5 (H5MD), read one at a time when indexed:
    ``len(t)``, ``t[i]`` (negative counts back) -> dict with step, time_ps, ids (N,),
    positions (N, 3) A, stress (N, 6) bar*A^3 or None."""

    def __init__(self, path):
        self.path = path
        self._frames = None

    def __len__(self):
        if self._frames is None:
            self._frames = _delam.read_h5md_frame(self.path, 0)["frames"]
        return self._frames

    def __getitem__(self, i):
        n = len(self)
        if i < -n or i >= n:
            raise IndexError(f"frame {i} of {n}")
        return _delam.read_h5md_frame(self.path, i if i >= 0 else n + i)

    def __iter__(self):
        for i in range(len(self)):
            yield self[i]

    @property
    def steps(self):
        """Timestep of every frame (reads each frame)."""
        return np.array([f["step"] for f in self], dtype=np.int64)


class Run:
    """A delam run directory (run.json, format delam-run v1): ``status``, ``model``,
    ``message``, ``scenario`` (:class:`delam.Scenario`), ``provenance`` (dict), the final
    state as arrays (``ids`` (N,), ``positions`` (N, 3) A, ``energy`` (N,) eV per particle,
    ``stress`` (N, 6) bar*A^3, LAMMPS stress/atom xx yy zz xy xz yz, ``forces`` (N, 3) eV/A),
    ``trajectory`` (:class:`Trajectory`, lazy) and ``measurement`` (or None)."""

    def __init__(self, path):
        self.path = os.fspath(path)
        self.manifest = _delam.read_run_manifest(self.path)
        self.model = self.manifest["model"]
        self.status = self.manifest["status"]
        self.message = self.manifest["message"]
        self.outputs = dict(self.manifest["outputs"])
        self.scenario = Scenario.read(_inside(self.path, "scenario", self.manifest["scenario"]))
        self._final = None

    def __repr__(self):
        return f"<delam.Run {self.path!r}: {self.model}, {self.status}>"

    def _output(self, key):
        rel = self.outputs.get(key)
        return None if rel is None else _inside(self.path, f"outputs.{key}", rel)

    @property
    def summary(self):
        """summary.json (coarse runs: how the run ended, energies, criterion) or None."""
        f = self._output("summary")
        return _json_file(f) if f else None

    @property
    def provenance(self):
        """Which model and delam version made the run, from which scenario (identity, hash),
        integrator, steps, wall time: run.json and summary.json's provenance keys."""
        p = {"model": self.model, "status": self.status, "message": self.message}
        s = self.summary or {}
        for k in ("delam_version", "scenario", "integrator", "question", "threads", "steps",
                  "steps_requested", "stopped_by", "resumed", "wall_seconds"):
            if k in s:
                p[k] = s[k]
        return p

    def final_frame(self):
        """The final state's LAMMPS dump (final.dump) as read by the C++ dump reader: dict with
        timestep, ids, columns (name -> (N,) array), box."""
        if self._final is None:
            f = self._output("final_dump")
            if f is None:
                raise Error(f"{self.path}/run.json: outputs has no final_dump (status "
                            f"{self.status})")
            self._final = _delam.read_dump_frame(f, -1)
        return self._final

    def _columns(self, names):
        c = self.final_frame()["columns"]
        missing = [n for n in names if n not in c]
        if missing:
            raise Error(f"{self._output('final_dump')}: no column {', '.join(missing)}")
        return np.column_stack([c[n] for n in names])

    @property
    def ids(self):
        return self.final_frame()["ids"]

    @property
    def positions(self):
        c = self.final_frame()["columns"]
        names = ("x", "y", "z") if "x" in c else ("xu", "yu", "zu")
        return self._columns(names)

    @property
    def forces(self):
        return self._columns(("fx", "fy", "fz"))

    @property
    def energy(self):
        return self._columns(("pe",))[:, 0]

    @property
    def stress(self):
        return self._columns(_STRESS)

    @property
    def types(self):
        return self._columns(("type",))[:, 0].astype(np.int64)

    @property
    def trajectory(self):
        f = self._output("trajectory_h5md") or self._output("h5md")
        return Trajectory(f) if f else None

    @property
    def measurement(self):
        """The run's measurement, if one was made where delam puts it: RUN/measure (a
        measurement written into the run directory) or, in a study, the case's
        measure-<model> next to the run; else None."""
        parent, name = os.path.split(os.path.normpath(self.path))
        for d in (os.path.join(self.path, "measure"), os.path.join(parent, "measure-" + name)):
            if os.path.isfile(os.path.join(d, "metrics.json")):
                return Measurement(d)
        return None

    def elements(self):
        """Chemical symbol per particle: CG particles stand for carbon (C); atomistic runs
        carry LAMMPS types 1 = C (the sheet) and 2 = Si (model B's substrate)."""
        if self.model in ("coarse", "coarse-lammps", "scalar"):
            return ["C"] * len(self.ids)
        return ["C" if t == 1 else "Si" for t in self.types]

    def cell(self):
        """(cell (3, 3) A, pbc (3,) bool) of the final state's dump box."""
        box = self.final_frame()["box"]
        lo, hi = np.array(box["lo"]), np.array(box["hi"])
        xy, xz, yz = box["tilt"]
        cell = np.array([[hi[0] - lo[0], 0, 0], [xy, hi[1] - lo[1], 0], [xz, yz, hi[2] - lo[2]]])
        pbc = np.array([f == "pp" for f in box["flags"]])
        return cell, pbc

    def to_ase(self):
        """The final state as ase.Atoms: elements (see elements()), positions A, the dump box as
        cell (its lower corner as ase's origin is the positions' frame) and pbc from the box
        flags (periodic sheets: True, True, False), per-particle energy (eV) in
        arrays['energy'] and stress (bar*A^3) in arrays['stress']."""
        import ase
        cell, pbc = self.cell()
        lo = np.array(self.final_frame()["box"]["lo"])
        atoms = ase.Atoms(symbols=self.elements(), positions=self.positions - lo, cell=cell,
                          pbc=pbc)
        atoms.info["origin_A"] = lo
        atoms.set_array("ids", np.asarray(self.ids))
        cols = self.final_frame()["columns"]
        if "pe" in cols:
            atoms.set_array("energy", self.energy)
        if all(s in cols for s in _STRESS):
            atoms.set_array("stress", self.stress)
        return atoms

    def to_mdanalysis(self):
        """The trajectory as an MDAnalysis Universe (the H5MD file delam writes for it), with
        element names; positions in A."""
        import MDAnalysis as mda
        traj = self.trajectory
        if traj is None:
            raise Error(f"{self.path}: no trajectory (H5MD) to give MDAnalysis")
        n = len(traj[0]["ids"])
        u = mda.Universe.empty(n, trajectory=False)
        u.add_TopologyAttr("elements", self.elements() if self._has_dump() else ["C"] * n)
        u.add_TopologyAttr("ids", np.asarray(traj[0]["ids"]))
        u.load_new(traj.path, format="H5MD")
        return u

    def _has_dump(self):
        return self._output("final_dump") is not None


class Measurement:
    """A ``delam measure`` directory: ``metrics`` (dict, metrics.json), ``grid`` (dict: x_A
    (nx,), y_A (ny,) cell centres, dx_A, dy_A, periodic), ``height`` (ny, nx) A (NaN outside
    the sheet), ``masks`` (valid, delaminated, caps, skeleton), ``stress_trace`` (ny, nx) GPa
    or None, ``profiles`` (name -> dict of s_nm, x_nm, y_nm, h_A, trace_GPa arrays) and
    ``label``."""

    _format = "delam-measure"
    _file = "measure.h5"

    def __init__(self, path, label=None):
        import h5py
        self.path = os.fspath(path)
        self.metrics = _json_file(os.path.join(self.path, "metrics.json"))
        file = os.path.join(self.path, self._file)
        with h5py.File(file, "r") as f:
            self._check(f, file)
            self.grid = {k: f["grid"][k][()] for k in ("x_A", "y_A")}
            self.grid.update({k: _scalar(v) for k, v in f["grid"].attrs.items()})
            runs = f["runs"]
            self.labels = list(runs.keys())
            self.label = label or self.labels[0]
            if self.label not in runs:
                raise Error(f"{file}: runs/{self.label}: no such run (has {self.labels})")
            self._read_run(runs[self.label])
            self._read_extra(f)

    def _check(self, f, file):
        fmt = _scalar(f.attrs.get("format"))
        ver = _scalar(f.attrs.get("format_version"))
        if fmt != self._format or ver != _MEASURE_VERSION:
            raise Error(f"{file}: format = {fmt} version {ver}: not {self._format} version "
                        f"{_MEASURE_VERSION}")

    def _read_run(self, g):
        self.attrs = {k: _scalar(v) for k, v in g.attrs.items()}
        self.height = g["height_A"][()]
        self.masks = {k: g[k][()] for k in ("valid", "delaminated", "caps", "skeleton")
                      if k in g}
        self.stress_trace = g["stress_trace_GPa"][()] if "stress_trace_GPa" in g else None
        self.profiles = {}
        if "profiles" in g:
            for name, p in g["profiles"].items():
                d = {k: p[k][()] for k in p.keys()}
                d.update({k: _scalar(v) for k, v in p.attrs.items()})
                self.profiles[name] = d

    def _read_extra(self, f):
        pass

    def __repr__(self):
        return f"<delam.Measurement {self.path!r}: {self.label}>"

    def height_dataarray(self):
        """The height grid as an xarray.DataArray (dims y, x in A), if python3-xarray is
        installed."""
        import xarray as xr
        return xr.DataArray(self.height, dims=("y", "x"),
                            coords={"y": self.grid["y_A"], "x": self.grid["x_A"]},
                            name="height_A", attrs={"units": "angstrom"})


class Comparison(Measurement):
    """A ``delam compare`` directory: as :class:`Measurement` for the reference run (and
    ``run(label)`` for the others), plus ``scores`` (dict, scores.json), ``passed`` (bool) and
    ``differences`` (name -> (ny, nx) A, other minus reference)."""

    _format = "delam-compare"
    _file = "compare.h5"

    def _read_extra(self, f):
        runs = self.metrics.get("runs", [])
        self.all_metrics = {r["run"]["label"]: r for r in runs}
        self.metrics = self.all_metrics.get(self.label, self.metrics)
        self.scores = _json_file(os.path.join(self.path, "scores.json"))
        self.differences = {k: v[()] for k, v in f["differences"].items()}

    @property
    def passed(self):
        return bool(self.scores.get("pass"))

    def run(self, label):
        return Comparison(self.path, label)


def _scalar(v):
    if isinstance(v, bytes):
        return v.decode()
    if isinstance(v, np.ndarray) and v.shape == ():
        return v.item()
    if isinstance(v, np.generic):
        return v.item()
    return v


def read_run(path):
    """A run directory as a :class:`Run`."""
    return Run(path)


def read_measurement(path):
    """A ``delam measure`` output directory as a :class:`Measurement`."""
    return Measurement(path)


def read_comparison(path):
    """A ``delam compare`` output directory as a :class:`Comparison`."""
    return Comparison(path)


def read_properties(path):
    """A ``delam properties`` output directory: properties.json (format delam-properties v1)
    as a dict."""
    file = os.path.join(os.fspath(path), "properties.json")
    p = _json_file(file)
    if p.get("format") != "delam-properties" or p.get("version") != 1:
        raise Error(f"{file}: format = {p.get('format')}: not delam-properties version 1")
    return p


def _axis_value(text):
    """An axis value as the manifest records it (TOML text: 1, 2.5, "open", [1.5, 0.0]) as a
    Python value (a list as a tuple); left as text when it is not that simple."""
    if not isinstance(text, str):
        return text
    t = text.strip()
    try:
        v = json.loads(t)
    except ValueError:
        return text
    return tuple(v) if isinstance(v, list) else v


def _flat(prefix, value, out):
    """Nested metric dicts as flat columns "a.b.c"."""
    if isinstance(value, dict):
        for k, v in value.items():
            _flat(f"{prefix}.{k}" if prefix else k, v, out)
    elif isinstance(value, list) and any(isinstance(v, (dict, list)) for v in value):
        out[prefix + ".count"] = len(value)  # ridges, nuclei, ...: how many
    elif isinstance(value, list):
        out[prefix] = tuple(value)
    else:
        out[prefix] = value


# metrics.json keys that say what was measured, not what came out
_NOT_METRICS = ("format", "version", "delam_version", "run", "scenario", "grid")


def read_study(path):
    """A study directory's manifest.json (format delam-study, read by the C++ reader) as two
    pandas DataFrames: ``cases`` (one row per case x model: case, group, every axis value
    (column named by the axis key), model, status of its steps, wall_s (their sum), and every
    metric of its measurement's metrics.json, flattened as "key.subkey"; lists of objects
    (ridges, nuclei) as their count "key.count") and ``comparisons`` (one row per
    comparison: id, rule, reference/other case and model, required, verdict, failures)."""
    import pandas as pd
    path = os.fspath(path)
    m = json.loads(_delam.read_study_manifest(os.path.join(path, "manifest.json")))
    rows = []
    for c in m["cases"]:
        for model in c["models"]:
            steps = [s for s in c["steps"] if s["id"].split("/")[1:2] == [model]]
            row = {"case": c["name"], "group": c.get("group"), "model": model}
            for a in c["axes"]:
                row[a["key"]] = _axis_value(a["value"])
            statuses = {s["status"] for s in steps}
            row["status"] = (statuses.pop() if len(statuses) == 1 else
                             "failed" if "failed" in statuses else "incomplete")
            row["wall_s"] = sum(s["wall_s"] or 0.0 for s in steps)
            row["reason"] = "; ".join(s["reason"] for s in steps if s.get("reason"))
            for s in steps:
                if s["kind"] == "measure" and s["status"] == "complete":
                    d = _inside(path, f"cases.{c['name']}.steps.output", s["output"])
                    metrics = _json_file(os.path.join(d, "metrics.json"))
                    _flat("", {k: v for k, v in metrics.items() if k not in _NOT_METRICS},
                          row)
            rows.append(row)
    comps = []
    for c in m["comparisons"]:
        comps.append({"id": c["id"], "rule": c["rule"],
                      "reference_case": c["reference"]["case"],
                      "reference_model": c["reference"]["model"],
                      "other_case": c["other"]["case"], "other_model": c["other"]["model"],
                      "axis": c.get("axis"), "required": c["required"],
                      "verdict": c["verdict"], "failures": "; ".join(map(str, c["failures"]))})
    return pd.DataFrame(rows), pd.DataFrame(comps)


def _measure_args(scenario="", model="", label="", frame=-1, grid_spacing=5.0, threshold=2.0,
                  min_ridge_length=2.0, z_conformed=None, pair=None, lines=(), profile_step=0.0,
                  sheet_types=(), threads=1, plots=True, allow_incomplete=False):
    a = _delam.MeasureArgs()
    a.scenario = os.fspath(scenario)
    a.model, a.label, a.frame = model, label, frame
    a.grid_spacing, a.threshold, a.min_ridge_length = grid_spacing, threshold, min_ridge_length
    a.z_conformed = z_conformed
    a.pair = None if pair is None else tuple(pair)
    a.lines = [tuple(l) for l in lines]
    a.profile_step, a.sheet_types, a.threads = profile_step, list(sheet_types), threads
    a.plots, a.allow_incomplete = plots, allow_incomplete
    return a


def measure(run, out, **options):
    """``delam measure RUN -o OUT`` in-process (same defaults; options as keywords:
    scenario, model, label, frame, grid_spacing (A), threshold (A), min_ridge_length (nm),
    z_conformed (A), pair (i, j), lines [(x0, y0, x1, y1) nm], profile_step (A), sheet_types,
    threads, plots, allow_incomplete). Returns the :class:`Measurement`."""
    _delam.measure(os.fspath(run), os.fspath(out), _measure_args(**options))
    return Measurement(out)


def compare(runs, out, tolerances="", tol=(), register=False, max_shift_nm=5.0,
            max_rotation_deg=5.0, **options):
    """``delam compare RUN_A RUN_B ... -o OUT`` in-process (the first run is the reference;
    tol: ["table.key=value", ...] overrides; measure options as for :func:`measure`). A failed
    tolerance is a finding, not an exception: see ``.passed`` and ``.scores`` of the returned
    :class:`Comparison`."""
    _delam.compare([os.fspath(r) for r in runs], os.fspath(out), _measure_args(**options),
                   tolerances=os.fspath(tolerances), overrides=list(tol),
                   register_runs=register, max_shift_nm=max_shift_nm,
                   max_rotation_deg=max_rotation_deg)
    return Comparison(out)


def properties(scenario, out, models=("coarse", "coarse-lammps", "A", "B"), lmp="lmp",
               plots=True):
    """``delam properties SCENARIO -o OUT --models ...`` in-process; returns
    :func:`read_properties` of OUT."""
    if not isinstance(scenario, Scenario):
        scenario = Scenario.read(os.fspath(scenario))
    _delam.properties(scenario, os.fspath(out), list(models), lmp=lmp, plots=plots)
    return read_properties(out)
