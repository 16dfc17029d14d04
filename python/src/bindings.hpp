#pragma once
// The parts of the delam._delam extension module (python/src/*.cpp).
#include <pybind11/pybind11.h>

#include <string>

namespace delam::python {

namespace py = pybind11;

/// delam.Error, the Python class every delam::Error becomes (module.cpp).
py::handle error_class();

/// Scenario, the readers (module.cpp).
void bind_scenario_and_readers(py::module_& m);
/// coarse_run, measure, compare, properties, study_run (run_bindings.cpp).
void bind_runs(py::module_& m);

}  // namespace delam::python
