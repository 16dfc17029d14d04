"""The native coarse-grained model in-process: ``delam coarse run`` as a function."""
import os

from . import _delam
from ._readers import Run


def run(scenario, out, integrator="damped", steps=None, threads=1, progress=None, resume=False,
        checkpoint_steps=0, checkpoint_minutes=5.0, fire_tolerance=1e-6, trajectory_every=1,
        quiet=True):
    """Run `scenario` (a :class:`delam.Scenario` or a TOML path) into the new directory `out`,
    as ``delam coarse run SCENARIO -o OUT`` does (OUT.partial until complete, run.json,
    final.dump, trajectory.h5, summary.json); returns the :class:`delam.Run`.

    integrator: "damped" (the paper's protocol), "fast" or "fire"; steps: run exactly this many
    timesteps (fire: iterations) instead of the stop criterion; threads: force-kernel threads
    (results do not depend on it).

    progress: called as ``progress(step, displacement_A, eta_s)`` after every criterion chunk
    (fire: every 1000 iterations); displacement_A is the chunk's largest particle move, A;
    eta_s the wall-clock seconds left (None when unknown). An exception it raises, and Ctrl-C
    (KeyboardInterrupt, polled every 1024 steps, acted on at the chunk's end; a second Ctrl-C
    stops a long chunk at once, keeping the last checkpoint), stops the run there: that state
    is checkpointed in OUT.partial, run.json says "failed" with the reason, the exception
    propagates, and ``run(..., resume=True)`` continues the run to the same final state. On the
    chunk that ends the run anyway the run completes first and the exception is raised after.
    The GIL is released while the model runs.
    """
    if not isinstance(scenario, _delam.Scenario):
        scenario = _delam.Scenario.read(os.fspath(scenario))
    _delam.coarse_run(scenario, os.fspath(out), integrator=integrator, steps=steps,
                      threads=threads, resume=resume, progress=progress,
                      checkpoint_steps=checkpoint_steps, checkpoint_minutes=checkpoint_minutes,
                      fire_tolerance=fire_tolerance, trajectory_every=trajectory_every,
                      quiet=quiet)
    return Run(out)
