// In-process runs with the CLI's semantics: the same library entry points as cli/*.cpp
// (coarse::run_scenario, compare::run_measure / run_compare, properties::run_properties,
// study::run_study), the same output-path checks (normalize_output_path), the GIL released
// while C++ works.
#include <fmt/format.h>
#include <pybind11/functional.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <optional>
#include <sstream>

#include "bindings.hpp"
#include "delam/coarse/commands.hpp"
#include "delam/common/output_path.hpp"
#include "delam/compare/report.hpp"
#include "delam/properties/properties.hpp"
#include "delam/study/runner.hpp"
#include "delam/study/study.hpp"

namespace delam::python {
namespace {

namespace fs = std::filesystem;

coarse::Integrator integrator_named(const std::string& name) {
  if (name == "damped") return coarse::Integrator::damped;
  if (name == "fast") return coarse::Integrator::fast;
  if (name == "fire") return coarse::Integrator::fire;
  throw Error(fmt::format("integrator = {}: unknown (known: damped, fast, fire)", name));
}

/// coarse::RunSettings::progress for a Python callable progress(step, displacement_A,
/// eta_seconds) (None: no callback). Runs with the GIL reacquired; PyErr_CheckSignals first, so
/// that Ctrl-C (SIGINT: Python's handler only sets a flag while C++ runs) raises
/// KeyboardInterrupt here. A raised exception (or one kept by the in-chunk poll) is kept in
/// `pending` and stops the run at this chunk end (checkpointed: resume=True continues it).
/// The callable is held by the caller (a borrowed handle: the settings are copied without the
/// GIL, which must not touch reference counts).
std::function<bool(const coarse::RunProgress&)> progress_hook(
    py::handle callback, std::optional<py::error_already_set>& pending) {
  return [callback, &pending](const coarse::RunProgress& p) {
    py::gil_scoped_acquire locked;
    if (pending) return false;  // Ctrl-C came inside the chunk: stop here
    try {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (!callback.is_none())
        callback(p.step, p.max_displacement,
                 std::isnan(p.eta_seconds) ? py::object(py::none()) : py::float_(p.eta_seconds));
      return true;
    } catch (py::error_already_set& e) {
      pending.emplace(std::move(e));
      return false;
    }
  };
}

/// coarse_run: `delam coarse run SCENARIO -o OUT [--resume] ...` in-process; returns the report
/// text the CLI prints. Raises what the progress callback raised (KeyboardInterrupt), after the
/// run stopped with OUT.partial resumable.
std::string coarse_run(const scenario::Scenario& s, const std::string& out,
                       const std::string& integrator, std::optional<std::int64_t> steps,
                       int threads, bool resume, py::object progress, std::int64_t checkpoint_steps,
                       double checkpoint_minutes, double fire_tolerance,
                       std::int64_t trajectory_every, bool quiet) {
  coarse::RunOptions opt;
  opt.run.integrator = integrator_named(integrator);
  if (steps) {
    if (*steps < 0) throw Error(fmt::format("steps = {}: must be at least 0", *steps));
    opt.run.steps = *steps;
  }
  if (threads < 1) throw Error(fmt::format("threads = {}: must be at least 1", threads));
  opt.run.threads = threads;
  opt.run.quiet = quiet;
  opt.run.checkpoint_steps = checkpoint_steps;
  opt.run.checkpoint_minutes = checkpoint_minutes;
  opt.run.fire_tolerance = fire_tolerance;
  opt.trajectory_every = trajectory_every;
  opt.resume = resume;
  opt.signal_guard = false;  // SIGINT stays Python's: KeyboardInterrupt via the hook
  std::optional<py::error_already_set> pending;
  opt.run.progress = progress_hook(progress, pending);
  // Ctrl-C inside a chunk (a large sheet's chunk can take minutes) is kept and the run stops
  // at the chunk end, checkpointed; a second Ctrl-C stops it at once (the last checkpoint stays).
  opt.run.interrupted = [&pending] {
    py::gil_scoped_acquire locked;
    if (PyErr_CheckSignals() == 0) return false;
    const bool again = pending.has_value();
    pending.emplace();  // takes the KeyboardInterrupt just raised
    return again;
  };
  std::ostringstream report;
  try {
    py::gil_scoped_release unlocked;
    const fs::path dir = normalize_output_path(
        out, resume ? OutputKind::resumable_directory : OutputKind::new_directory,
        {{"scenario", s.source}});
    coarse::run_scenario(s, dir, opt, report);
  } catch (const coarse::RunStopped&) {
    if (pending) pending->restore();
    throw py::error_already_set();
  }
  // Raised on the last chunk: the run is complete, and the exception still reaches the caller.
  if (pending) {
    pending->restore();
    throw py::error_already_set();
  }
  return report.str();
}

/// Python's measure options: the compare library's typed request (the CLI's too).
using MeasureArgs = compare::MeasureRequest;

/// compare::measure_options (label and model checked there), then the range checks the CLI's
/// validators make; always quiet.
compare::MeasureOptions measure_options(const MeasureArgs& a) {
  MeasureArgs quiet = a;
  quiet.quiet = true;
  const compare::MeasureOptions o = compare::measure_options(quiet, "");
  auto positive = [](const char* key, double v) {
    if (!(v > 0) || !std::isfinite(v)) throw Error(fmt::format("{} = {}: must be > 0", key, v));
  };
  positive("grid_spacing", a.grid_spacing);
  positive("threshold", a.threshold);
  if (a.profile_step != 0) positive("profile_step", a.profile_step);
  return o;
}

std::string measure(const std::string& run, const std::string& out, const MeasureArgs& a) {
  const compare::MeasureOptions o = measure_options(a);
  std::ostringstream report;
  py::gil_scoped_release unlocked;
  const fs::path dir = normalize_output_path(out, OutputKind::new_directory,
                                             {{"RUN", run}, {"scenario", a.scenario}});
  compare::run_measure(run, dir, o, report);
  return report.str();
}

/// `delam compare RUNS -o OUT`: returns (pass, report text) instead of exit status 2.
py::tuple compare_runs(const std::vector<std::string>& runs, const std::string& out,
                       const MeasureArgs& a, const std::string& tolerances,
                       const std::vector<std::string>& overrides, bool register_runs,
                       double max_shift_nm, double max_rotation_deg) {
  if (runs.size() < 2) throw Error("runs: compare needs two or more runs");
  compare::CompareOptions o;
  o.measure = measure_options(a);
  o.tolerances = tolerances;
  o.overrides = overrides;
  o.register_runs = register_runs;
  o.registration.max_shift_A = max_shift_nm * scenario::kAngstromPerNm;
  o.registration.max_rotation_deg = max_rotation_deg;
  std::ostringstream report;
  compare::CompareResult r;
  {
    py::gil_scoped_release unlocked;
    std::vector<fs::path> paths(runs.begin(), runs.end());
    std::vector<NamedInput> inputs{{"scenario", a.scenario}, {"tolerances", tolerances}};
    for (const auto& p : paths) inputs.push_back({"RUN", p});
    const fs::path dir = normalize_output_path(out, OutputKind::new_directory, inputs);
    r = compare::run_compare(paths, dir, o, report);
  }
  return py::make_tuple(r.pass, report.str(), r.failures);
}

std::string properties_run(const scenario::Scenario& s, const std::string& out,
                           const std::vector<std::string>& models, const std::string& lmp,
                           bool plots) {
  properties::PropertiesOptions o;
  o.models = models;
  o.experiments.lmp = lmp;
  o.plots = plots;
  o.quiet = true;
  std::ostringstream report;
  py::gil_scoped_release unlocked;
  properties::run_properties(s, out, o, report);
  return report.str();
}

/// `delam study run STUDY -o OUT`: the steps run as child processes of `delam` (the binary at
/// `executable`), as they do from the CLI. Returns the report text.
std::string study_run(const std::string& file, const std::string& out, int jobs, int cores,
                      int threads, bool resume, const std::string& executable,
                      const std::string& lmp, bool quiet) {
  study::RunOptions o;
  o.jobs = jobs;
  o.cores = cores;
  o.threads = threads;
  o.resume = resume;
  o.quiet = quiet;
  o.delam = executable;
  o.lmp = lmp;
  o.command_line = {"python:delam.study.run", file, "-o", out};
  std::ostringstream report;
  py::gil_scoped_release unlocked;
  const study::Study st = study::read_study(file);
  study::run_study(st, out, o, report);
  return report.str();
}

}  // namespace

void bind_runs(py::module_& m) {
  m.def("coarse_run", &coarse_run, py::arg("scenario"), py::arg("out"),
        py::arg("integrator") = "damped", py::arg("steps") = py::none(), py::arg("threads") = 1,
        py::arg("resume") = false, py::arg("progress") = py::none(),
        py::arg("checkpoint_steps") = 0, py::arg("checkpoint_minutes") = 5.0,
        py::arg("fire_tolerance") = 1e-6, py::arg("trajectory_every") = 1, py::arg("quiet") = true);
  py::class_<MeasureArgs>(m, "MeasureArgs")
      .def(py::init<>())
      .def_readwrite("scenario", &MeasureArgs::scenario)
      .def_readwrite("model", &MeasureArgs::model)
      .def_readwrite("label", &MeasureArgs::label)
      .def_readwrite("frame", &MeasureArgs::frame)
      .def_readwrite("grid_spacing", &MeasureArgs::grid_spacing)
      .def_readwrite("threshold", &MeasureArgs::threshold)
      .def_readwrite("min_ridge_length", &MeasureArgs::min_ridge_length)
      .def_readwrite("profile_step", &MeasureArgs::profile_step)
      .def_readwrite("z_conformed", &MeasureArgs::z_conformed)
      .def_readwrite("pair", &MeasureArgs::pair)
      .def_readwrite("lines", &MeasureArgs::lines)
      .def_readwrite("sheet_types", &MeasureArgs::sheet_types)
      .def_readwrite("threads", &MeasureArgs::threads)
      .def_readwrite("plots", &MeasureArgs::plots)
      .def_readwrite("allow_incomplete", &MeasureArgs::allow_incomplete);
  m.def("measure", &measure, py::arg("run"), py::arg("out"), py::arg("options"));
  m.def("compare", &compare_runs, py::arg("runs"), py::arg("out"), py::arg("options"),
        py::arg("tolerances") = "", py::arg("overrides") = std::vector<std::string>{},
        py::arg("register_runs") = false, py::arg("max_shift_nm") = 5.0,
        py::arg("max_rotation_deg") = 5.0);
  m.def("properties", &properties_run, py::arg("scenario"), py::arg("out"), py::arg("models"),
        py::arg("lmp") = "lmp", py::arg("plots") = true);
  m.def("study_run", &study_run, py::arg("study"), py::arg("out"), py::arg("jobs") = 0,
        py::arg("cores") = 0, py::arg("threads") = 1, py::arg("resume") = false,
        py::arg("executable"), py::arg("lmp") = "lmp", py::arg("quiet") = true);
}

}  // namespace delam::python
