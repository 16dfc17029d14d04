#!/usr/bin/python3
"""One frame of an unfinished coarse run as a LAMMPS text dump, for `delam measure`.

    scripts/coarse_record_frame.py RUN.partial/trajectory.record N OUT.dump [FRAME]

RUN.partial/trajectory.record is the scratch record a running `delam coarse run` appends one
frame to per recorded criterion chunk (coarse/src/trajectory.cpp; it becomes trajectory.h5 when
the run completes). It has no header, so this reads it only as far as it checks out: a frame is
int64 step, float64 time (ps), 10 float64 observables (the 7 term energies, the potential,
max |F|, max displacement; eV, eV/A, A) and N x 3 float64 positions (A), ids 1..N in order.
Every frame up to the one asked for must have step >= 0, non-decreasing steps and the same
time / step ratio (the timestep), or the record is refused (wrong N, or another layout).
FRAME: 0 = the first, default -1 = the last complete one (the run may be writing the next).

Then: delam measure OUT.dump --scenario SCENARIO.toml --model coarse -o DIR
"""
import os
import sys

import numpy as np

OBSERVABLES = 10


def main():
    if len(sys.argv) not in (4, 5):
        sys.exit(__doc__)
    record, out = sys.argv[1], sys.argv[3]
    try:
        n = int(sys.argv[2])
        want = int(sys.argv[4]) if len(sys.argv) == 5 else -1
    except ValueError as e:
        sys.exit(f"{sys.argv[0]}: N and FRAME must be integers ({e})")
    if n <= 0:
        sys.exit(f"{sys.argv[0]}: N = {n}: must be positive")
    if not os.path.isfile(record):
        sys.exit(f"{record}: no such file")
    frame_bytes = 16 + 8 * OBSERVABLES + 24 * n
    frames = os.path.getsize(record) // frame_bytes
    if frames == 0:
        sys.exit(f"{record}: no complete frame of {frame_bytes} bytes (N = {n})")
    k = frames + want if want < 0 else want
    if not 0 <= k < frames:
        sys.exit(f"{record}: frame {want} not there ({frames} complete frames)")
    if os.path.exists(out):
        sys.exit(f"{out}: exists; not overwritten")
    dt, last = None, -1
    with open(record, "rb") as f:
        for i in range(k + 1):
            f.seek(i * frame_bytes)
            step = int(np.frombuffer(f.read(8), np.int64)[0])
            time = float(np.frombuffer(f.read(8), np.float64)[0])
            if step < last or step < 0 or (step > 0 and dt is not None and
                                           abs(time / step - dt) > 1e-9 * dt):
                sys.exit(f"{record}: frame {i} (step {step}, t {time} ps) does not fit a record "
                         f"of N = {n} particles")
            if step > 0 and dt is None:
                dt = time / step
            last = step
        obs = np.frombuffer(f.read(8 * OBSERVABLES), np.float64)
        x = np.frombuffer(f.read(24 * n), np.float64).reshape(n, 3)
    print(f"frame {k} of {frames}: step {step}, t {time:g} ps, potential {obs[7]:.6f} eV, "
          f"max |F| {obs[8]:.3e} eV/A, max displacement {obs[9]:.3e} A per chunk")
    lo, hi = x.min(axis=0), x.max(axis=0)
    tmp = out + ".tmp"
    with open(tmp, "w") as f:
        f.write(f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{n}\nITEM: BOX BOUNDS mm mm mm\n")
        for a in range(3):
            f.write(f"{lo[a] - 1:.10g} {hi[a] + 1:.10g}\n")
        f.write("ITEM: ATOMS id type x y z\n")
        np.savetxt(f, np.column_stack([np.arange(1, n + 1), np.ones(n), x]),
                   fmt=["%d", "%d", "%.10g", "%.10g", "%.10g"])
    os.replace(tmp, out)


if __name__ == "__main__":
    main()
