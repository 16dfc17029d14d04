"""delam from Python: runs, measurements, comparisons and studies as numpy arrays and pandas
tables, and the coarse model, the measurement and the comparison run in-process.

Everything delam writes is read by delam's own C++ readers (the compiled ``delam._delam``);
the in-process runs call the library functions the ``delam`` command calls, with its
semantics: an output directory built as DIR.partial and renamed when complete, run.json, the
same one-line errors (raised as :class:`delam.Error`). See docs/python.md.
"""
from ._delam import Error, Scenario, version
from ._readers import (Comparison, Measurement, Run, Trajectory, compare, measure, properties,
                       read_comparison, read_measurement, read_properties, read_run, read_study)
from . import coarse, study

__version__ = version()

__all__ = ["Error", "Scenario", "Run", "Trajectory", "Measurement", "Comparison", "read_run",
           "read_measurement", "read_comparison", "read_properties", "read_study", "measure",
           "compare", "properties", "coarse", "study", "version"]
