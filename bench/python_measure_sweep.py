#!/usr/bin/python3
"""A 100-case measurement sweep (issue 28): delam.measure in-process against the same sweep as
`delam measure` CLI calls, in one invocation, medians of 3, and their ratio.

One CG run of SCENARIO (default inputs/smoke-two-particles.toml, fast integrator) is measured
100 times, the delamination threshold swept over 0.5 ... 3.0 A (a threshold study), with no
figures (--no-plots / plots=False), each case into its own new output directory; the outputs of
the two ways are checked to be identical (metrics.json) before anything is reported.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_measure_sweep.py --build build
"""
import argparse
import json
import os
import platform
import shutil
import statistics
import subprocess
import sys
import time


def cpu_name():
    for line in open("/proc/cpuinfo"):
        if line.startswith("model name"):
            return line.split(":", 1)[1].strip()
    return platform.processor()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default="build")
    ap.add_argument("--scenario", default="inputs/smoke-two-particles.toml")
    ap.add_argument("--work", default=None, help="scratch directory (default BUILD/bench-py-sweep)")
    ap.add_argument("--cases", type=int, default=100)
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args()
    sys.path.insert(0, os.path.join(a.build, "python"))
    import delam
    exe = os.path.abspath(os.path.join(a.build, "bin", "delam"))
    work = os.path.abspath(a.work or os.path.join(a.build, "bench-py-sweep"))
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    run = os.path.join(work, "run")
    delam.coarse.run(a.scenario, run, integrator="fast")
    thresholds = [0.5 + 2.5 * k / (a.cases - 1) for k in range(a.cases)]

    def in_process(dest):
        for k, t in enumerate(thresholds):
            delam.measure(run, os.path.join(dest, f"m{k:03d}"), threshold=t, plots=False)

    def cli(dest):
        for k, t in enumerate(thresholds):
            subprocess.run([exe, "measure", run, "-o", os.path.join(dest, f"m{k:03d}"),
                            "--threshold", repr(t), "--no-plots", "-q"], check=True,
                           stdout=subprocess.DEVNULL)

    times = {"in-process": [], "cli": []}
    for r in range(a.repeat):
        for name, sweep in (("in-process", in_process), ("cli", cli)):
            dest = os.path.join(work, f"{name}-{r}")
            os.makedirs(dest)
            t0 = time.perf_counter()
            sweep(dest)
            times[name].append(time.perf_counter() - t0)
    # Same results both ways (the source path and nothing else may differ).
    for k in (0, a.cases // 2, a.cases - 1):
        x = json.load(open(os.path.join(work, "in-process-0", f"m{k:03d}", "metrics.json")))
        y = json.load(open(os.path.join(work, "cli-0", f"m{k:03d}", "metrics.json")))
        x.pop("run"), y.pop("run")
        assert x == y, f"case {k}: in-process and CLI metrics differ"
    med = {k: statistics.median(v) for k, v in times.items()}
    n = len(delam.read_run(run).ids)
    print(f"measurement sweep: {a.cases} cases of {a.scenario} ({n} CG particles), "
          f"medians of {a.repeat}")
    for k, v in times.items():
        print(f"  {k:10s} {med[k]:7.2f} s  ({med[k] / a.cases * 1e3:.1f} ms/case; runs "
              f"{', '.join(f'{x:.2f}' for x in v)} s)")
    print(f"  ratio CLI / in-process: {med['cli'] / med['in-process']:.2f}")
    print(f"  CPU: {cpu_name()}, {os.cpu_count()} logical cores; load average "
          f"{os.getloadavg()[0]:.1f} (shared machine)")
    print(f"  delam {delam.__version__}, Python {platform.python_version()}")
    print(f"  command: PYTHONPATH={a.build}/python /usr/bin/python3 "
          f"bench/python_measure_sweep.py --build {a.build}")
    shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
