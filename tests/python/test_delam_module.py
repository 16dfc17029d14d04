#!/usr/bin/python3
"""The Python module delam against the delam CLI (issue 28): the same run and measurement
through both give identical arrays and metrics; bad input raises delam.Error with the CLI's
message, file, line and key; a KeyboardInterrupt from the progress callback (or a SIGINT) stops
a run resumably and the resumed run ends where the uninterrupted one does; the GIL is released;
ase / MDAnalysis conversions; delam.properties as `delam properties`. (delam.study.run and
read_study: test_docs_example.py, which runs docs/python.md's study.)

    PYTHONPATH=build/python /usr/bin/python3 tests/python/test_delam_module.py  (env: DELAM, WORK)
"""
import json
import os
import shutil
import signal
import subprocess
import sys
import threading
import time
import unittest

import numpy as np

import delam

HERE = os.path.dirname(os.path.abspath(__file__))
TINY = os.path.join(HERE, "tiny.toml")
DELAM = os.environ.get("DELAM") or delam.study._executable()
WORK = os.environ.get("WORK") or os.path.join(os.getcwd(), "python-module-test")
STEPS = 4000  # 20 criterion chunks of 200 steps: the sheet has reached the particles


def tiny_text():
    with open(TINY) as f:
        return f.read()


def json_file(path):
    with open(path) as f:
        return json.load(f)


def cli(*args, check=True):
    r = subprocess.run([DELAM, *args], capture_output=True, text=True)
    if check and r.returncode != 0:
        raise AssertionError(f"delam {' '.join(args)}: exit {r.returncode}: {r.stderr}")
    return r


def setUpModule():
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(os.path.join(WORK, "cli"))
    os.makedirs(os.path.join(WORK, "py"))
    # The same run through both: the CLI's and the module's (same directory name: same labels).
    cli("coarse", "run", TINY, "-o", os.path.join(WORK, "cli", "run"), "--steps", str(STEPS),
        "--threads", "1", "-q")
    delam.coarse.run(delam.Scenario.read(TINY), os.path.join(WORK, "py", "run"), steps=STEPS)
    cli("measure", os.path.join(WORK, "cli", "run"), "-o", os.path.join(WORK, "cli", "measure"),
        "--no-plots", "-q")
    delam.measure(os.path.join(WORK, "py", "run"), os.path.join(WORK, "py", "measure"),
                  plots=False)


def without_paths(d):
    """A metrics dict without the values naming the (different) run directories."""
    if isinstance(d, dict):
        return {k: without_paths(v) for k, v in d.items() if k not in ("source", "wall_seconds")}
    if isinstance(d, list):
        return [without_paths(v) for v in d]
    if isinstance(d, str):
        return d.replace(os.path.join(WORK, "cli"), "X").replace(os.path.join(WORK, "py"), "X")
    return d


def dump_columns(path):
    """final.dump parsed here, independently of the C++ reader: (ids, {column: values})."""
    with open(path) as f:
        lines = f.read().splitlines()
    start = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    names = lines[start].split()[2:]
    rows = np.array([[float(x) for x in l.split()] for l in lines[start + 1:]])
    return rows[:, 0].astype(np.int64), {n: rows[:, k] for k, n in enumerate(names)}


class SameAsCli(unittest.TestCase):
    def setUp(self):
        self.a = delam.read_run(os.path.join(WORK, "cli", "run"))
        self.b = delam.read_run(os.path.join(WORK, "py", "run"))

    def test_final_state_identical(self):
        self.assertEqual(self.a.status, "complete")
        self.assertEqual(self.b.status, "complete")
        self.assertEqual(self.b.model, "coarse")
        for what in ("ids", "positions", "energy", "stress", "forces"):
            x, y = getattr(self.a, what), getattr(self.b, what)
            self.assertTrue(np.array_equal(x, y), what)
        n = len(self.a.ids)
        self.assertEqual(self.a.positions.shape, (n, 3))
        self.assertEqual(self.a.stress.shape, (n, 6))
        self.assertEqual(self.a.positions.dtype, np.float64)
        # The arrays are the file's values (parsed here independently), not a re-computation.
        ids, cols = dump_columns(os.path.join(WORK, "cli", "run", "final.dump"))
        self.assertTrue(np.array_equal(self.a.ids, ids))
        self.assertTrue(np.array_equal(self.a.positions[:, 2], cols["z"]))
        self.assertTrue(np.array_equal(self.a.stress[:, 3], cols["sxy"]))
        self.assertTrue(np.array_equal(self.a.energy, cols["pe"]))
        # The sheet lifted: the run is not a flat start.
        self.assertGreater(np.ptp(self.a.positions[:, 2]), 0.5)

    def test_summary_and_provenance(self):
        sa, sb = self.a.summary, self.b.summary
        for k in ("steps", "energy_eV", "criterion", "z_range_A", "stopped_by", "scenario"):
            self.assertEqual(sa[k], sb[k], k)
        self.assertEqual(sb["steps"], STEPS)
        p = self.b.provenance
        self.assertEqual(p["integrator"], "damped")
        self.assertEqual(p["delam_version"], delam.__version__)
        self.assertEqual(p["scenario"]["name"], "py-tiny")

    def test_trajectory_lazy(self):
        t = self.b.trajectory
        # the flat start plus one frame per chunk (the last one is the final state)
        self.assertEqual(len(t), 1 + STEPS // 200)
        self.assertTrue(np.array_equal(t[0]["positions"], delam.Scenario.read(TINY).lattice()))
        self.assertEqual(t[-1]["step"], STEPS)
        self.assertTrue(np.allclose(t[-1]["positions"], self.b.positions, atol=1e-12))
        self.assertEqual(list(t.steps), list(range(0, STEPS + 1, 200)))
        self.assertTrue(np.array_equal(t[-1]["positions"],
                                       delam.read_run(os.path.join(WORK, "cli", "run"))
                                       .trajectory[-1]["positions"]))

    def test_measurement_identical(self):
        ma = delam.read_measurement(os.path.join(WORK, "cli", "measure"))
        mb = delam.read_measurement(os.path.join(WORK, "py", "measure"))
        self.assertEqual(without_paths(ma.metrics), without_paths(mb.metrics))
        self.assertTrue(np.array_equal(ma.height, mb.height, equal_nan=True))
        ny, nx = mb.height.shape
        self.assertEqual((len(mb.grid["y_A"]), len(mb.grid["x_A"])), (ny, nx))
        self.assertGreater(np.nanmax(mb.height), 1.0)
        self.assertIn("parallel", " ".join(mb.profiles))
        for p in mb.profiles.values():
            self.assertEqual(p["h_A"].shape, p["s_nm"].shape)
        # read_run finds the measurement made inside a study layout / RUN/measure only
        self.assertIsNone(self.b.measurement)

    def test_compare_identical_runs(self):
        c = delam.compare([os.path.join(WORK, "cli", "run"), os.path.join(WORK, "py", "run")],
                          os.path.join(WORK, "py", "compare"), plots=False,
                          label="")
        self.assertTrue(c.passed)
        (name, dh), = c.differences.items()
        self.assertEqual(np.nanmax(np.abs(dh)), 0.0)

    def test_ase(self):
        atoms = self.b.to_ase()
        self.assertEqual(len(atoms), len(self.b.ids))
        self.assertEqual(set(atoms.get_chemical_symbols()), {"C"})
        self.assertFalse(any(atoms.pbc))  # open sheet
        self.assertTrue(np.allclose(atoms.positions + atoms.info["origin_A"], self.b.positions))
        self.assertTrue(np.array_equal(atoms.arrays["energy"], self.b.energy))

    def test_ase_periodic(self):
        text = tiny_text().replace('boundary = "open"', 'boundary = "periodic"')
        text = text.replace("edge_band_nm = 1.5\n", "")
        run = delam.coarse.run(delam.Scenario.from_toml(text, "periodic.toml"),
                               os.path.join(WORK, "periodic"), steps=200)
        atoms = run.to_ase()
        self.assertEqual(list(atoms.pbc), [True, True, False])
        lx, ly, _ = run.trajectory[-1]["box_lengths"]
        self.assertAlmostEqual(atoms.cell[0][0], lx, places=9)
        self.assertAlmostEqual(atoms.cell[1][1], ly, places=9)
        # wrapped into the cell, as the dump has them
        frac = atoms.get_scaled_positions(wrap=False)[:, :2]
        self.assertTrue(((frac >= -1e-9) & (frac <= 1 + 1e-9)).all())

    def test_mdanalysis(self):
        u = self.b.to_mdanalysis()
        t = self.b.trajectory
        self.assertEqual(len(u.trajectory), len(t))
        self.assertEqual(len(u.atoms), len(self.b.ids))
        self.assertTrue(np.allclose(u.trajectory[-1].positions, t[-1]["positions"], atol=1e-4))


class Errors(unittest.TestCase):
    BAD = 'schema = 1\nname = "bad"\n[sheet]\nsize_nm = [8.0, 8.0]\nlayers = 0\n'

    def test_scenario_error_as_cli(self):
        path = os.path.join(WORK, "bad.toml")
        with open(path, "w") as f:
            f.write(self.BAD)
        with self.assertRaises(delam.Error) as e:
            delam.Scenario.read(path)
        r = cli("scenario", "check", path, check=False)
        self.assertEqual(r.returncode, 1)
        self.assertEqual("delam: error: " + str(e.exception), r.stderr.strip())
        self.assertEqual(e.exception.file, path)
        self.assertEqual(e.exception.line, 5)
        self.assertEqual(e.exception.key, "sheet.layers")
        self.assertEqual(e.exception.value, "0")

    def test_from_toml_unknown_key(self):
        with self.assertRaises(delam.Error) as e:
            delam.Scenario.from_toml(self.BAD.replace("layers = 0", "layer = 2"), "nb.toml")
        self.assertEqual((e.exception.file, e.exception.line), ("nb.toml", 5))
        self.assertIn("sheet.layer", str(e.exception))

    def test_run_refuses_existing_output(self):
        out = os.path.join(WORK, "cli", "run")
        before = sorted(os.listdir(out))
        with self.assertRaises(delam.Error):
            delam.coarse.run(TINY, out, steps=10)
        self.assertEqual(sorted(os.listdir(out)), before)

    def test_measure_bad_option(self):
        with self.assertRaises(delam.Error) as e:
            delam.measure(os.path.join(WORK, "py", "run"), os.path.join(WORK, "m-bad"),
                          label="../x")
        self.assertIn("label", str(e.exception))
        self.assertFalse(os.path.exists(os.path.join(WORK, "m-bad")))

    def test_not_a_run(self):
        with self.assertRaises(delam.Error) as e:
            delam.read_run(WORK)
        self.assertIn("run.json", str(e.exception))


class InterruptResume(unittest.TestCase):
    def test_keyboard_interrupt_then_resume(self):
        out = os.path.join(WORK, "interrupted")
        seen = []

        def progress(step, displacement, eta):
            seen.append((step, displacement, eta))
            if step >= 600:
                raise KeyboardInterrupt

        with self.assertRaises(KeyboardInterrupt):
            delam.coarse.run(TINY, out, steps=STEPS, progress=progress)
        self.assertEqual([s for s, _, _ in seen], [200, 400, 600])
        self.assertTrue(all(d > 0 for _, d, _ in seen))
        self.assertTrue(all(e is not None and e >= 0 for _, _, e in seen))
        self.assertFalse(os.path.exists(out))
        partial = out + ".partial"
        self.assertTrue(os.path.isfile(os.path.join(partial, "checkpoint.bin")))
        m = json_file(os.path.join(partial, "run.json"))
        self.assertEqual(m["status"], "failed")
        self.assertIn("stopped by the caller at step 600", m["message"])
        # The resumed run ends exactly where the uninterrupted CLI run did.
        run = delam.coarse.run(TINY, out, steps=STEPS, resume=True, progress=progress_none)
        self.assertTrue(run.summary["resumed"])
        ref = delam.read_run(os.path.join(WORK, "cli", "run"))
        self.assertTrue(np.array_equal(run.positions, ref.positions))
        self.assertTrue(np.array_equal(run.stress, ref.stress))
        self.assertEqual(len(run.trajectory), len(ref.trajectory))

    def test_interrupt_on_the_last_chunk_completes_the_run(self):
        out = os.path.join(WORK, "last-chunk")

        def progress(step, displacement, eta):
            if step == STEPS:
                raise KeyboardInterrupt

        with self.assertRaises(KeyboardInterrupt):
            delam.coarse.run(TINY, out, steps=STEPS, progress=progress)
        run = delam.read_run(out)  # complete: a checkpoint at the end would resume to nothing
        self.assertEqual(run.status, "complete")
        ref = delam.read_run(os.path.join(WORK, "cli", "run"))
        self.assertTrue(np.array_equal(run.positions, ref.positions))

    def test_sigint_stops_at_a_chunk_end(self):
        out = os.path.join(WORK, "sigint")
        timer = threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT))
        timer.start()
        with self.assertRaises(KeyboardInterrupt):
            delam.coarse.run(TINY, out, steps=2_000_000, trajectory_every=0)
        timer.join()
        m = json_file(os.path.join(out + ".partial", "run.json"))
        self.assertEqual(m["status"], "failed")
        self.assertIn("stopped by the caller", m["message"])
        self.assertTrue(os.path.isfile(os.path.join(out + ".partial", "checkpoint.bin")))

    def test_second_sigint_stops_inside_a_chunk(self):
        # One criterion chunk longer than the run: the first Ctrl-C waits for its end, the
        # second stops the run at once (polled every 1024 steps), keeping no new checkpoint.
        text = tiny_text().replace("snapshot_interval = 200",
                                         "snapshot_interval = 2000000")
        scenario = delam.Scenario.from_toml(text, "one-chunk.toml")
        out = os.path.join(WORK, "sigint-twice")
        timers = [threading.Timer(t, os.kill, (os.getpid(), signal.SIGINT)) for t in (0.3, 0.6)]
        for t in timers:
            t.start()
        t0 = time.monotonic()
        with self.assertRaises(KeyboardInterrupt):
            delam.coarse.run(scenario, out, steps=2_000_000, trajectory_every=0)
        elapsed = time.monotonic() - t0
        for t in timers:
            t.join()
        self.assertLess(elapsed, 30)  # far from the 2,000,000 steps
        m = json_file(os.path.join(out + ".partial", "run.json"))
        self.assertEqual(m["status"], "failed")
        self.assertIn("interrupted inside a criterion chunk", m["message"])
        self.assertFalse(os.path.exists(os.path.join(out + ".partial", "checkpoint.bin")))

    def test_gil_released(self):
        # One long criterion chunk: were the GIL held while C++ runs, the thread would not tick
        # at all during it (only before and after).
        text = tiny_text().replace("snapshot_interval = 200", "snapshot_interval = 8000")
        scenario = delam.Scenario.from_toml(text, "one-chunk.toml")
        ticks = [0]
        stop = threading.Event()

        def count():
            while not stop.is_set():
                ticks[0] += 1
                time.sleep(0.01)

        t = threading.Thread(target=count)
        t.start()
        t0 = time.monotonic()
        delam.coarse.run(scenario, os.path.join(WORK, "gil"), steps=8000, trajectory_every=0)
        elapsed = time.monotonic() - t0
        stop.set()
        t.join()
        self.assertGreater(elapsed, 0.2)
        self.assertGreater(ticks[0], max(10, 0.2 * elapsed / 0.01))


class Properties(unittest.TestCase):
    def test_properties_as_cli(self):
        a, b = os.path.join(WORK, "cli", "properties"), os.path.join(WORK, "py", "properties")
        cli("properties", TINY, "-o", a, "--models", "coarse", "--no-plots", "-q")
        p = delam.properties(TINY, b, models=["coarse"], plots=False)
        ref = delam.read_properties(a)
        for d in (p, ref):
            d.pop("wall_seconds")
        self.assertEqual(without_paths(p), without_paths(ref))
        self.assertGreater(p["models"]["coarse"]["adhesion"]["curve"]["energy_per_area_eV_per_A2"][0],
                           0)
        with self.assertRaises(delam.Error) as e:
            delam.properties(TINY, os.path.join(WORK, "py", "p-bad"), models=["nope"])
        self.assertIn("unknown model 'nope'", str(e.exception))


def progress_none(step, displacement, eta):
    pass


if __name__ == "__main__":
    unittest.main(verbosity=2)
