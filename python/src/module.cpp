// delam._delam: the C++ libraries as a Python extension (issue 28). The pure-Python package
// (python/delam/) wraps these functions into Run, Measurement, ... objects; every file is read
// here, by the same C++ readers as the CLI.
#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <nlohmann/json.hpp>

#include "bindings.hpp"
#include "delam/coarse/model.hpp"
#include "delam/common/error.hpp"
#include "delam/common/run_manifest.hpp"
#include "delam/common/version.hpp"
#include "delam/compare/sheet.hpp"
#include "delam/io/h5md.hpp"
#include "delam/io/lammps_dump.hpp"
#include "delam/scenario/identity.hpp"
#include "delam/scenario/lattice.hpp"
#include "delam/scenario/scenario.hpp"
#include "delam/study/manifest.hpp"

namespace delam::python {
namespace {

namespace fs = std::filesystem;
using Array = py::array_t<double>;

PyObject* g_error = nullptr;

/// An (n, k) float64 array copied from n*k doubles (row-major).
Array matrix(const double* data, std::size_t n, std::size_t k) {
  Array a({n, k});
  std::copy(data, data + n * k, a.mutable_data());
  return a;
}

py::array_t<std::int64_t> int_array(const std::vector<std::int64_t>& v) {
  py::array_t<std::int64_t> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

/// delam::InputError -> delam.Error(message) with file, line, key, value, reason attributes
/// (None when the message has no such part); any other delam::Error: the same class, attributes
/// None. The message is the CLI's one line, without its "delam: error: " prefix.
void translate(std::exception_ptr p) {
  try {
    if (p) std::rethrow_exception(p);
  } catch (const InputError& e) {
    py::object exc = py::reinterpret_borrow<py::object>(g_error)(e.what());
    auto opt = [](const std::string& s) -> py::object {
      return s.empty() ? py::object(py::none()) : py::object(py::str(s));
    };
    exc.attr("file") = opt(e.file());
    exc.attr("line") = e.line() > 0 ? py::object(py::int_(e.line())) : py::object(py::none());
    exc.attr("key") = opt(e.key());
    exc.attr("value") = opt(e.value());
    exc.attr("reason") = opt(e.reason());
    PyErr_SetObject(g_error, exc.ptr());
  } catch (const Error& e) {
    py::object exc = py::reinterpret_borrow<py::object>(g_error)(e.what());
    PyErr_SetObject(g_error, exc.ptr());
  }
}

/// The CG start state's positions (coarse::build_flat_sheet), A, shape (N, 3).
Array lattice_positions(const scenario::Scenario& s) {
  const coarse::System sys = coarse::build_flat_sheet(s);
  return matrix(&sys.state.x.data()->x, sys.state.x.size(), 3);
}

py::dict manifest_dict(const RunManifest& m) {
  py::dict d;
  d["model"] = m.model;
  d["scenario"] = m.scenario;
  d["outputs"] = m.outputs;
  d["status"] = m.status;
  d["message"] = m.message;
  return d;
}

/// One frame of a LAMMPS text dump: timestep, ids (N,), every column as an (N,) array, box.
py::dict dump_frame(const fs::path& file, std::int64_t frame) {
  io::DumpReadOptions o;
  o.frame = frame;
  const io::DumpFrame f = [&] {
    py::gil_scoped_release unlocked;
    return io::read_dump_frame(file.string(), o);
  }();
  py::dict columns;
  const std::size_t n = f.ids.size(), nc = f.columns.size();
  for (std::size_t c = 0; c < nc; ++c) {
    Array a(static_cast<py::ssize_t>(n));
    for (std::size_t i = 0; i < n; ++i) a.mutable_data()[i] = f.values[i * nc + c];
    columns[py::str(f.columns[c])] = a;
  }
  py::dict box;
  box["lo"] = std::vector<double>{f.box.lo.x, f.box.lo.y, f.box.lo.z};
  box["hi"] = std::vector<double>{f.box.hi.x, f.box.hi.y, f.box.hi.z};
  box["tilt"] = std::vector<double>{f.box.xy, f.box.xz, f.box.yz};
  box["triclinic"] = f.box.triclinic;
  box["flags"] = std::vector<std::string>(f.box.flags.begin(), f.box.flags.end());
  py::dict d;
  d["timestep"] = f.timestep;
  d["ids"] = int_array(f.ids);
  d["columns"] = columns;
  d["box"] = box;
  return d;
}

/// One position frame of a delam H5MD file (io::read_h5md_frame): positions (N,3) A, ids,
/// stress (N,6) bar*A^3 or None, step, time_ps, frame, frames, periodic box.
py::dict h5md_frame(const fs::path& file, std::int64_t frame) {
  const io::H5mdFrame f = [&] {
    py::gil_scoped_release unlocked;
    return io::read_h5md_frame(file, frame);
  }();
  py::dict d;
  d["frame"] = f.frame;
  d["frames"] = f.frames;
  d["step"] = f.step;
  d["time_ps"] = f.time_ps;
  d["ids"] = int_array(f.ids);
  d["positions"] = matrix(&f.x.data()->x, f.x.size(), 3);
  d["stress"] = f.stress.empty() ? py::object(py::none())
                                 : py::object(matrix(f.stress.data()->data(), f.stress.size(), 6));
  d["stress_step"] = f.stress_step;
  d["periodic_xy"] = f.box.periodic_xy;
  d["box_lengths"] = std::vector<double>{f.box.lx, f.box.ly, f.box.lz_vacuum};
  d["model"] = f.model;
  d["scenario_toml"] = f.scenario_toml;
  d["creator_version"] = f.creator_version;
  return d;
}

void bind_scenario(py::module_& m) {
  py::class_<scenario::Scenario>(m, "Scenario",
                                 "A validated scenario (scenario TOML, schema as the CLI reads it)")
      .def_static("read", &scenario::read_scenario, py::arg("path"),
                  "Read and validate a scenario file (raises delam.Error as the CLI does)")
      .def_static(
          "from_toml",
          [](const std::string& text, const std::string& origin) {
            return scenario::parse_scenario(text, origin);
          },
          py::arg("text"), py::arg("origin") = "<string>",
          "Parse scenario text; `origin` names it in error messages")
      .def_static("builtin",
                  [] {
                    return scenario::parse_scenario(scenario::builtin_two_particles_toml(),
                                                    "<built-in two-particles>");
                  })
      .def_readonly("name", &scenario::Scenario::name)
      .def_readonly("schema", &scenario::Scenario::schema)
      .def_readonly("description", &scenario::Scenario::description)
      .def_readonly("text", &scenario::Scenario::text)
      .def_property_readonly("source",
                             [](const scenario::Scenario& s) { return s.source.string(); })
      .def_property_readonly("layers", [](const scenario::Scenario& s) { return s.sheet.layers; })
      .def_property_readonly("periodic",
                             [](const scenario::Scenario& s) {
                               return s.sheet.boundary == scenario::Boundary::periodic;
                             })
      .def_property_readonly("size_nm",
                             [](const scenario::Scenario& s) {
                               return py::make_tuple(s.sheet.size_nm.x, s.sheet.size_nm.y);
                             })
      .def_property_readonly(
          "particles",
          [](const scenario::Scenario& s) {
            py::list l;
            for (const auto& p : s.particles)
              l.append(py::make_tuple(p.center_nm.x, p.center_nm.y, p.diameter_nm));
            return l;
          },
          "[(x_nm, y_nm, diameter_nm)] of every nanoparticle")
      .def_property_readonly(
          "identity", [](const scenario::Scenario& s) { return scenario::identity_json(s).dump(); },
          "identity (name, schema, hash) as JSON text")
      .def("lattice", &lattice_positions,
           "The CG particles' start positions (the flat sheet), A, float64 array (N, 3)")
      .def("describe_lattice", [](const scenario::Scenario& s) {
        return scenario::describe_lattice(s, scenario::coarse_lattice(s));
      });
}

}  // namespace

py::handle error_class() { return g_error; }

void bind_scenario_and_readers(py::module_& m) {
  bind_scenario(m);
  m.def(
      "read_run_manifest",
      [](const fs::path& dir) { return manifest_dict(read_run_manifest(dir)); }, py::arg("dir"),
      "DIR/run.json (format delam-run v1) as a dict");
  m.def("read_dump_frame", &dump_frame, py::arg("file"), py::arg("frame") = -1,
        "One frame (0 first, -1 last) of a LAMMPS text dump");
  m.def("read_h5md_frame", &h5md_frame, py::arg("file"), py::arg("frame") = -1,
        "One position frame (0 first, -1 last) of a delam H5MD file");
  m.def(
      "read_study_manifest",
      [](const fs::path& file) { return study::read_study_manifest(file).dump(); }, py::arg("file"),
      "A study's manifest.json (format delam-study), validated, as JSON text");
  m.def(
      "confined_run_path",
      [](const fs::path& dir, const std::string& key, const std::string& relative) {
        return compare::confined_run_path(dir, key, relative).string();
      },
      py::arg("dir"), py::arg("key"), py::arg("relative"),
      "`relative` (read from DIR's run.json under `key`) inside DIR, or delam.Error");
  m.def("version", [] { return std::string(version()); });
}

}  // namespace delam::python

PYBIND11_MODULE(_delam, m) {
  namespace dp = delam::python;
  m.doc() = "delam's C++ libraries (scenario, io, coarse, compare, properties, study)";
  // delam.Error: a plain Exception subclass whose instances carry file/line/key/value/reason.
  dp::g_error = PyErr_NewException("delam.Error", PyExc_Exception, nullptr);
  for (const char* a : {"file", "line", "key", "value", "reason"})
    PyObject_SetAttrString(dp::g_error, a, Py_None);
  m.add_object("Error", pybind11::handle(dp::g_error));
  pybind11::register_exception_translator(&dp::translate);
  dp::bind_scenario_and_readers(m);
  dp::bind_runs(m);
}
