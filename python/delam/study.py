"""Studies in-process: ``delam study run`` as a function."""
import os

from . import _delam


def _executable():
    """The delam binary the study's steps run: $DELAM_EXECUTABLE, else the one built with
    this module."""
    exe = os.environ.get("DELAM_EXECUTABLE")
    if exe:
        return exe
    from ._build import delam_executable
    return delam_executable


def run(study, out, jobs=0, cores=0, threads=1, resume=False, lmp="lmp", quiet=True):
    """Run (or, with resume, continue) the study file `study` into `out`, as
    ``delam study run STUDY -o OUT --jobs J`` does: every step a child ``delam`` process on a
    local pool of `jobs` (0: one per core), OUT/manifest.json resumable. Returns the
    :func:`delam.read_study` tables (cases, comparisons)."""
    from ._readers import read_study
    _delam.study_run(os.fspath(study), os.fspath(out), jobs=jobs, cores=cores, threads=threads,
                     resume=resume, executable=_executable(), lmp=lmp, quiet=quiet)
    return read_study(out)
