#include "delam/compare/sheet.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <set>

#include "delam/coarse/constants.hpp"
#include "delam/common/confined_path.hpp"
#include "delam/common/error.hpp"
#include "delam/common/run_manifest.hpp"
#include "delam/io/h5md.hpp"
#include "delam/io/hdf5.hpp"
#include "delam/io/lammps_data.hpp"
#include "delam/io/lammps_dump.hpp"
#include "delam/io/mapped_file.hpp"
#include "delam/scenario/lattice.hpp"
#include "delam/scenario/models.hpp"

namespace delam::compare {
namespace fs = std::filesystem;

void check_model_name(const std::string& where, const std::string& key, const std::string& model) {
  if (model.empty() || scenario::model_by_run_id(model)) return;
  const std::string what =
      fmt::format("{} = {}: unknown model (known: {})", key, model, scenario::run_model_ids());
  throw Error(where.empty() ? what : where + ": " + what);
}

void check_label(const std::string& key, const std::string& label) {
  const bool ok_chars = std::all_of(label.begin(), label.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-' ||
           c == '+';
  });
  if (label.empty() || label.size() > 64 || !ok_chars || label[0] == '.' || label[0] == '-')
    throw Error(fmt::format(
        "{} = {}: a label names HDF5 groups, CSV columns and figure files: use 1-64 letters, "
        "digits, '.', '_', '+', '-' (not starting with '.' or '-')",
        key, label));
}

fs::path confined_run_path(const fs::path& run_dir, const std::string& key,
                           const std::string& relative) {
  return confined_path(run_dir, "run directory", run_dir / "run.json", key, relative);
}

double coarse_atom_volume(const scenario::Scenario& s) {
  return coarse::derive_constants(s).stress_volume;
}

namespace {

enum class FileKind { dump, data, h5md };

FileKind detect(const fs::path& file) {
  if (!fs::exists(file)) throw InputError(file.string(), 0, "no such file");
  if (fs::is_directory(file)) throw InputError(file.string(), 0, "is a directory without run.json");
  // Mapped through delam::open_input_file: a FIFO or device is refused at once, not read.
  const io::MappedFile map(file, "data, dump or H5MD file");
  if (io::h5::is_hdf5_file(file)) return FileKind::h5md;
  const std::string_view text = map.text();
  const auto p = text.find_first_not_of(" \t\r\n");
  if (p == std::string_view::npos) throw InputError(file.string(), 0, "empty file");
  return text.compare(p, 5, "ITEM:") == 0 ? FileKind::dump : FileKind::data;
}

/// Raw per-atom data of one frame before sheet selection.
struct Raw {
  std::vector<std::int64_t> ids;
  std::vector<Vec3> x;
  std::vector<int> lines, types;
  std::vector<std::array<double, 6>> stress;
  std::map<int, double> masses;  ///< data files
  bool have_box = false;
  double lo_x = 0, lo_y = 0, lx = 0, ly = 0;
  std::int64_t step = 0;
  std::string coordinates, scenario_text, model;
  int count_line = 0;  ///< line of the atom count (dump) for messages
};

/// The six stress/atom columns: c_<name>[1..6] for a compute whose name contains "stress", or
/// the native coarse dump's sxx syy szz sxy sxz syz.
std::optional<std::array<std::string, 6>> stress_columns(const io::DumpFrame& f) {
  if (io::column_index(f, "sxx") >= 0) {
    std::array<std::string, 6> c{"sxx", "syy", "szz", "sxy", "sxz", "syz"};
    for (const auto& n : c)
      if (io::column_index(f, n) < 0) return std::nullopt;
    return c;
  }
  for (const std::string& col : f.columns) {
    if (col.rfind("c_", 0) != 0 || col.size() < 6 || col.substr(col.size() - 3) != "[1]") continue;
    const std::string base = col.substr(0, col.size() - 3);
    if (base.find("stress") == std::string::npos) continue;
    std::array<std::string, 6> c;
    bool ok = true;
    for (int k = 0; k < 6; ++k) {
      c[static_cast<std::size_t>(k)] = fmt::format("{}[{}]", base, k + 1);
      ok = ok && io::column_index(f, c[static_cast<std::size_t>(k)]) >= 0;
    }
    if (ok) return c;
  }
  return std::nullopt;
}

Raw read_dump_raw(const fs::path& file, const LoadOptions& opt) {
  io::DumpReadOptions ro;
  ro.frame = opt.frame;
  ro.threads = opt.threads;
  const io::DumpFrame f = io::read_dump_frame(file.string(), ro);
  const io::DumpPositions p = io::dump_positions(f);
  Raw r;
  r.step = f.timestep;
  r.ids = p.ids;
  r.x = p.x;
  r.coordinates = io::to_string(p.style);
  r.count_line = f.first_atom_line - 6;
  r.lines.resize(p.rows.size());
  for (std::size_t k = 0; k < p.rows.size(); ++k)
    r.lines[k] = f.first_atom_line + static_cast<int>(p.rows[k]);
  const auto types = io::dump_column_sorted(f, p, "type");
  for (double t : types) r.types.push_back(static_cast<int>(std::lround(t)));
  if (auto cols = stress_columns(f)) {
    std::array<std::vector<double>, 6> c;
    for (std::size_t k = 0; k < 6; ++k) c[k] = io::dump_column_sorted(f, p, (*cols)[k]);
    r.stress.resize(p.ids.size());
    for (std::size_t i = 0; i < p.ids.size(); ++i)
      for (std::size_t k = 0; k < 6; ++k) r.stress[i][k] = c[k][i];
  }
  if (f.box.periodic(0) && f.box.periodic(1)) {
    if (f.box.triclinic && f.box.xy != 0)
      throw InputError(file.string(), f.first_atom_line - 5,
                       "tilted (xy != 0) periodic boxes are not supported");
    r.have_box = true;
    r.lo_x = f.box.lo.x;
    r.lo_y = f.box.lo.y;
    r.lx = f.box.hi.x - f.box.lo.x;
    r.ly = f.box.hi.y - f.box.lo.y;
  }
  return r;
}

Raw read_data_raw(const fs::path& file) {
  const io::LammpsData d = io::read_lammps_data(file);
  Raw r;
  std::vector<std::size_t> order(d.atoms.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](auto a, auto b) { return d.atoms[a].id < d.atoms[b].id; });
  for (std::size_t k : order) {
    const io::DataAtom& a = d.atoms[k];
    r.ids.push_back(a.id);
    r.x.push_back(io::unwrapped_position(d.box, a));
    r.lines.push_back(a.line);
    r.types.push_back(a.type);
  }
  for (std::size_t t = 0; t < d.masses.size(); ++t)
    if (d.masses[t] > 0) r.masses[static_cast<int>(t + 1)] = d.masses[t];
  r.coordinates = "data file x y z + image flags";
  if (d.box.xy != 0) throw InputError(file.string(), 0, "tilted (xy != 0) boxes are not supported");
  r.have_box = true;
  r.lo_x = d.box.lo.x;
  r.lo_y = d.box.lo.y;
  r.lx = d.box.hi.x - d.box.lo.x;
  r.ly = d.box.hi.y - d.box.lo.y;
  return r;
}

Raw read_h5md_raw(const fs::path& file, const LoadOptions& opt) {
  const io::H5mdFrame h = io::read_h5md_frame(file, opt.frame);
  Raw r;
  r.step = h.step;
  std::vector<std::size_t> order(h.ids.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return h.ids[a] < h.ids[b]; });
  for (std::size_t k : order) {
    r.ids.push_back(h.ids[k]);
    r.x.push_back(h.x[k]);
    r.lines.push_back(0);
    if (!h.stress.empty()) r.stress.push_back(h.stress[k]);
  }
  r.coordinates = fmt::format("H5MD position frame {} of {}", h.frame, h.frames);
  if (h.box.periodic_xy) {
    r.have_box = true;
    r.lx = h.box.lx;
    r.ly = h.box.ly;
    r.lo_x = -r.lx / 2;  // delam's periodic boxes are centred on the scenario origin
    r.lo_y = -r.ly / 2;
  }
  r.scenario_text = h.scenario_toml;
  r.model = h.model;
  for (std::size_t i = 1; i < r.ids.size(); ++i)
    if (r.ids[i] == r.ids[i - 1])
      throw InputError(file.string(), 0, fmt::format("duplicate particle id {}", r.ids[i]));
  return r;
}

/// Keep the sheet atoms: explicit types, else carbon by mass (data files), else type 1 when
/// several types are present.
void select_sheet(Raw& r, const LoadOptions& opt, SheetState& s, const std::string& file) {
  if (r.types.empty()) {
    if (!opt.sheet_types.empty())
      s.notes.push_back("the file has no atom types; --sheet-types ignored");
    return;
  }
  std::set<int> present(r.types.begin(), r.types.end());
  std::set<int> keep;
  if (!opt.sheet_types.empty()) {
    keep.insert(opt.sheet_types.begin(), opt.sheet_types.end());
  } else if (present.size() > 1) {
    for (const auto& [t, m] : r.masses)
      if (std::abs(m - 12.011) < 0.5) keep.insert(t);
    if (keep.empty()) keep.insert(1);
    s.notes.push_back(fmt::format("sheet = atom type(s) {} of types {} (choose with --sheet-types)",
                                  fmt::join(keep, ","), fmt::join(present, ",")));
  } else {
    return;
  }
  Raw out;
  for (std::size_t i = 0; i < r.ids.size(); ++i) {
    if (!keep.count(r.types[i])) continue;
    out.ids.push_back(r.ids[i]);
    out.x.push_back(r.x[i]);
    out.lines.push_back(r.lines[i]);
    out.types.push_back(r.types[i]);
    if (!r.stress.empty()) out.stress.push_back(r.stress[i]);
  }
  if (out.ids.empty())
    throw InputError(file, 0,
                     fmt::format("no atoms of the sheet type(s) {} (types present: {})",
                                 fmt::join(keep, ","), fmt::join(present, ",")));
  r.ids.swap(out.ids);
  r.x.swap(out.x);
  r.lines.swap(out.lines);
  r.types.swap(out.types);
  r.stress.swap(out.stress);
}

/// The sheet kind of a run: its model's registry entry, or (model unknown or empty: a raw file
/// without one) the lattice whose size matches the number of atoms.
SheetKind kind_of(const std::string& model, std::size_t atoms, const scenario::Scenario& s) {
  if (const scenario::ModelInfo* m = scenario::model_by_run_id(model)) switch (m->sheet) {
      case scenario::ModelSheet::coarse:
        return SheetKind::coarse;
      case scenario::ModelSheet::scalar:
        return SheetKind::scalar;
      case scenario::ModelSheet::atomistic:
        return SheetKind::atomistic;
      case scenario::ModelSheet::none:
        break;
    }
  if (atoms == static_cast<std::size_t>(scenario::coarse_lattice(s).count()))
    return SheetKind::coarse;
  if (atoms == static_cast<std::size_t>(scenario::scalar_lattice(s).count()))
    return SheetKind::scalar;
  return SheetKind::atomistic;
}

/// Coarse runs: the lattice of the scenario, ids 1..N, each particle near its site.
void check_coarse_layout(const SheetState& s, const scenario::Scenario& sc,
                         const scenario::SheetLattice& lat, int count_line) {
  const std::size_t n = s.ids.size();
  if (n != static_cast<std::size_t>(lat.count()))
    throw InputError(
        s.source, count_line,
        fmt::format(
            "{} particles, but scenario \"{}\" has a {} x {} coarse lattice of {} particles", n,
            sc.name, lat.nx, lat.ny, lat.count()));
  const double limit = 0.2 * std::min(lat.size_x(), lat.size_y());
  for (std::size_t k = 0; k < n; ++k) {
    if (s.ids[k] != static_cast<std::int64_t>(k + 1))
      throw InputError(
          s.source, s.lines[k],
          fmt::format("particle ids must be 1..{} (the coarse lattice order); found id {}", n,
                      s.ids[k]));
    const int i = static_cast<int>(k) % lat.nx, j = static_cast<int>(k) / lat.nx;
    const Vec3 site = lat.position(i, j, 0);
    double dx = s.x[k].x - site.x, dy = s.x[k].y - site.y;
    if (s.periodic) {
      dx -= s.box_lx * std::round(dx / s.box_lx);
      dy -= s.box_ly * std::round(dy / s.box_ly);
    }
    if (std::hypot(dx, dy) > limit)
      throw InputError(
          s.source, s.lines[k],
          fmt::format("particle {} at ({:.1f}, {:.1f}) A is {:.1f} A from its lattice site "
                      "({:.1f}, {:.1f}) "
                      "A: the file does not match scenario \"{}\"'s lattice",
                      s.ids[k], s.x[k].x, s.x[k].y, std::hypot(dx, dy), site.x, site.y, sc.name));
  }
}

/// Scalar runs: the scenario's square lattice, ids 1..N, each site exactly at its lattice point
/// (the model moves sites only vertically).
void check_scalar_layout(const SheetState& s, const scenario::Scenario& sc,
                         const scenario::ScalarLattice& lat, int count_line) {
  const std::size_t n = s.ids.size();
  if (n != static_cast<std::size_t>(lat.count()))
    throw InputError(
        s.source, count_line,
        fmt::format("{} sites, but scenario \"{}\" has a {} x {} scalar lattice of {} sites", n,
                    sc.name, lat.nx, lat.ny, lat.count()));
  for (std::size_t k = 0; k < n; ++k) {
    if (s.ids[k] != static_cast<std::int64_t>(k + 1))
      throw InputError(s.source, s.lines[k],
                       fmt::format("site ids must be 1..{} (the scalar lattice order); found id {}",
                                   n, s.ids[k]));
    const int i = static_cast<int>(k) % lat.nx, j = static_cast<int>(k) / lat.nx;
    const Vec3 site = lat.position(i, j, 0);
    const double off = std::hypot(s.x[k].x - site.x, s.x[k].y - site.y);
    if (off > 0.01 * lat.a)
      throw InputError(
          s.source, s.lines[k],
          fmt::format("site {} at ({:.2f}, {:.2f}) A is {:.2f} A from its lattice point ({:.2f}, "
                      "{:.2f}) A: the file does not match scenario \"{}\"'s scalar lattice",
                      s.ids[k], s.x[k].x, s.x[k].y, off, site.x, site.y, sc.name));
  }
}

/// Atomistic runs: about as many atoms as graphene of the scenario's size holds.
void check_atomistic_count(const SheetState& s, const scenario::Scenario& sc, int count_line) {
  const double area = sc.sheet.size_nm.x * sc.sheet.size_nm.y * 100.0 * sc.sheet.layers;
  const double expected = area / kGrapheneAreaPerAtom_A2;
  const double n = static_cast<double>(s.ids.size());
  if (std::abs(n / expected - 1.0) > 0.15)
    throw InputError(
        s.source, count_line,
        fmt::format(
            "{} sheet atoms, but scenario \"{}\" ({} x {} nm, {} layer(s)) holds about {:.0f} "
            "graphene atoms: the file does not match the scenario",
            s.ids.size(), sc.name, sc.sheet.size_nm.x, sc.sheet.size_nm.y, sc.sheet.layers,
            expected));
}

/// No sheet atom deep inside a scenario nanoparticle (a sphere resting on z = 0): otherwise the
/// run was made with other particles than the scenario lists.
void check_particles(const SheetState& s, const scenario::Scenario& sc) {
  for (std::size_t p = 0; p < sc.particles.size(); ++p) {
    const auto& part = sc.particles[p];
    const double R = part.radius_A(), cx = part.center_A().x, cy = part.center_A().y;
    const double depth_limit = std::max(3.0, 0.25 * R);
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      double dx = s.x[k].x - cx, dy = s.x[k].y - cy;
      if (s.periodic) {
        dx -= s.box_lx * std::round(dx / s.box_lx);
        dy -= s.box_ly * std::round(dy / s.box_ly);
      }
      const double r = std::sqrt(dx * dx + dy * dy + (s.x[k].z - R) * (s.x[k].z - R));
      if (R - r > depth_limit)
        throw InputError(
            s.source, s.lines[k],
            fmt::format("atom {} at ({:.1f}, {:.1f}, {:.1f}) A is {:.1f} A inside particles[{}] of "
                        "scenario "
                        "\"{}\" (centre ({}, {}) nm, diameter {} nm): the run does not match the "
                        "scenario's particle layout",
                        s.ids[k], s.x[k].x, s.x[k].y, s.x[k].z, R - r, p, sc.name, part.center_nm.x,
                        part.center_nm.y, part.diameter_nm));
    }
  }
}

/// Where the particles of a run really are, from the run's own record: setup.json's
/// (non-image) sphere centres for atomistic runs, summary.json's "particles" for coarse runs.
/// Replaces the scenario's centres (noted when they differ by more than 0.01 A, e.g. a run made
/// before particle_rotation_deg applied to every model). No record: the scenario's centres.
void particles_from_record(const fs::path& run_dir, const RunManifest& m, scenario::Scenario& sc,
                           std::vector<std::string>& notes) {
  using nlohmann::json;
  std::vector<std::pair<std::size_t, scenario::Vec2>> centres;  // particle index, nm
  std::string key;
  for (const char* k : {"geometry", "summary"}) {
    auto it = m.outputs.find(k);
    if (it == m.outputs.end()) continue;
    const fs::path file = confined_run_path(run_dir, std::string("outputs.") + k, it->second);
    if (!fs::is_regular_file(file)) continue;
    std::ifstream in(file);
    json j;
    try {
      in >> j;
    } catch (const json::exception& e) {
      throw InputError(file.string(), 0, fmt::format("malformed JSON: {}", one_line(e.what())));
    }
    try {
      if (j.contains("spheres")) {
        for (const json& sp : j.at("spheres"))
          if (!sp.at("image").get<bool>())
            centres.push_back({sp.at("particle").get<std::size_t>(),
                               {sp.at("center_A").at(0).get<double>() / 10,
                                sp.at("center_A").at(1).get<double>() / 10}});
      } else if (j.contains("particles") && j.at("particles").is_array()) {
        std::size_t k2 = 0;
        for (const json& p : j.at("particles"))
          centres.push_back(
              {k2++,
               {p.at("center_nm").at(0).get<double>(), p.at("center_nm").at(1).get<double>()}});
      } else {
        continue;
      }
    } catch (const json::exception& e) {
      throw InputError(file.string(), 0, fmt::format("particle centres: {}", one_line(e.what())));
    }
    key = file.string();
    break;
  }
  if (key.empty()) return;
  if (centres.size() != sc.particles.size())
    throw InputError(key, 0,
                     fmt::format("records {} particles, but scenario \"{}\" has {}: the run "
                                 "does not match the scenario",
                                 centres.size(), sc.name, sc.particles.size()));
  for (const auto& [k, c] : centres) {
    if (k >= sc.particles.size())
      throw InputError(key, 0, fmt::format("particle index {} out of range", k));
    scenario::Particle& p = sc.particles[k];
    const double moved_A = 10 * std::hypot(c.x - p.center_nm.x, c.y - p.center_nm.y);
    if (moved_A > 0.01)
      notes.push_back(fmt::format(
          "particle {} at ({:.3f}, {:.3f}) nm as {} records (the scenario now places it at "
          "({:.3f}, {:.3f}) nm, {:.2f} A away); measured where the run had it",
          k, c.x, c.y, fs::path(key).filename().string(), p.center_nm.x, p.center_nm.y, moved_A));
    p.center_nm = c;
  }
}

std::string stem_label(const fs::path& p) {
  fs::path q = p;
  while (!q.empty() && q.filename().empty()) q = q.parent_path();
  return q.filename().string();
}

/// What a run directory's run.json says about its final state: the file to measure, the model
/// that wrote it, the scenario it ran (with the particle centres the run recorded) and notes.
struct RunDirectory {
  fs::path file;
  std::string model;
  scenario::Scenario scenario;
  std::vector<std::string> notes;
};

/// Reads `run`/run.json: refuses an unknown model, a running or failed run (unless
/// opt.allow_incomplete: then a note says so), paths outside the directory and a run without a
/// final state (final_dump, final_h5md, h5md, trajectory_h5md, final_data; the first present).
RunDirectory read_run_directory(const fs::path& run, const LoadOptions& opt) {
  RunDirectory out;
  const RunManifest m = read_run_manifest(run);
  const fs::path manifest = run / "run.json";
  check_model_name(manifest.string(), "model", m.model);
  out.model = m.model;
  // A run that is still going (or died) has no final state: measuring its last file would
  // present an intermediate or broken state as a result.
  if (m.status == "running" || m.status == "failed") {
    const std::string why =
        m.status == "running"
            ? "the run has not finished (or was killed)"
            : fmt::format("the run failed{}", m.message.empty() ? "" : ": " + m.message);
    if (!opt.allow_incomplete)
      throw InputError(manifest.string(), 0, "status", m.status,
                       why + " (--allow-incomplete measures it anyway)");
    out.notes.push_back(fmt::format(
        "INCOMPLETE RUN: run.json status \"{}\" ({}); measured because of --allow-incomplete",
        m.status, why));
  }
  if (m.status == "snapshot")  // measured as it is, and said to be what it is
    out.notes.push_back(fmt::format("SNAPSHOT OF AN UNFINISHED RUN: {}", m.message));
  const fs::path sfile =
      opt.scenario.empty() ? confined_run_path(run, "scenario", m.scenario) : opt.scenario;
  out.scenario = scenario::read_scenario(sfile);
  particles_from_record(run, m, out.scenario, out.notes);
  for (const char* key : {"final_dump", "final_h5md", "h5md", "trajectory_h5md", "final_data"}) {
    auto it = m.outputs.find(key);
    if (it == m.outputs.end()) continue;
    const fs::path candidate = confined_run_path(run, std::string("outputs.") + key, it->second);
    if (fs::exists(candidate)) {
      out.file = candidate;
      break;
    }
  }
  if (out.file.empty()) {
    std::vector<std::string> listed;
    for (const char* key : {"final_dump", "final_h5md", "h5md", "trajectory_h5md", "final_data"})
      if (m.outputs.count(key)) listed.push_back(fmt::format("{} = {}", key, m.outputs.at(key)));
    throw InputError(
        manifest.string(), 0,
        fmt::format("no final state to measure: {} (status \"{}\"{})",
                    listed.empty() ? std::string("outputs names none of final_dump, final_h5md, "
                                                 "h5md, trajectory_h5md, final_data")
                                   : fmt::format("{} not found", fmt::join(listed, ", ")),
                    m.status, m.message.empty() ? "" : "; " + m.message));
  }
  return out;
}

/// The scenario of a file given on its own: --scenario, else the one an H5MD file carries.
scenario::Scenario scenario_of_file(const fs::path& file, const Raw& raw, const LoadOptions& opt) {
  if (!opt.scenario.empty()) return scenario::read_scenario(opt.scenario);
  if (!raw.scenario_text.empty())
    return scenario::parse_scenario(raw.scenario_text,
                                    file.string() + ":/parameters/delam/scenario");
  throw InputError(file.string(), 0,
                   "a raw dump or data file needs --scenario (the scenario it was run with)");
}

/// The periodic box of a periodic scenario's sheet, from the file (refused when it has none).
void take_periodic_box(SheetState& st, const Raw& raw, const scenario::Scenario& s,
                       const fs::path& file) {
  st.periodic = s.sheet.boundary == scenario::Boundary::periodic;
  if (!st.periodic) return;
  if (!raw.have_box)
    throw InputError(
        file.string(), 0,
        fmt::format("scenario \"{}\" is periodic but the file's box is not periodic in x and y",
                    s.name));
  st.box_lo_x = raw.lo_x;
  st.box_lo_y = raw.lo_y;
  st.box_lx = raw.lx;
  st.box_ly = raw.ly;
}

/// Checks the sheet against the scenario for its kind (lattice layout or atom count) and sets
/// the per-atom volume of the stress conversion (A^3) with the note that says where it is from.
void check_layout_and_volume(SheetState& st, const scenario::Scenario& s,
                             const scenario::SheetLattice& lat, int count_line) {
  if (st.kind == SheetKind::coarse) {
    check_coarse_layout(st, s, lat, count_line);
    st.atom_volume_A3 = coarse_atom_volume(s);
    st.atom_volume_note = fmt::format(
        "coarse: stress_area {} A^2 x layer_thickness {} A x {} layer(s)",
        coarse::derive_constants(s).stress_area, s.coarse.layer_thickness, s.sheet.layers);
  } else if (st.kind == SheetKind::scalar) {
    check_scalar_layout(st, s, scenario::scalar_lattice(s), count_line);
    st.atom_volume_note = "scalar height field: no in-plane stress";
  } else {
    check_atomistic_count(st, s, count_line);
    st.atom_volume_A3 = kGrapheneAreaPerAtom_A2 * kGrapheneThickness_A;
    st.atom_volume_note = fmt::format("atomistic graphene: {} A^2 per atom x {} A thickness",
                                      kGrapheneAreaPerAtom_A2, kGrapheneThickness_A);
  }
}

/// Reference positions: the lattice for coarse and scalar sheets, else the start state the run
/// directory names (start_data, initial_data; none for a file given on its own).
void set_reference_positions(SheetState& st, const scenario::Scenario& s,
                             const scenario::SheetLattice& lat, const fs::path& run_dir,
                             const LoadOptions& opt) {
  if (st.kind == SheetKind::coarse) {
    st.reference.resize(static_cast<std::size_t>(lat.count()));
    for (int j = 0; j < lat.ny; ++j)
      for (int i = 0; i < lat.nx; ++i)
        st.reference[static_cast<std::size_t>(lat.index(i, j))] = lat.position(i, j, 0);
    st.reference_source = "the scenario's coarse lattice";
  } else if (st.kind == SheetKind::scalar) {
    const scenario::ScalarLattice sl = scenario::scalar_lattice(s);
    st.reference.resize(static_cast<std::size_t>(sl.count()));
    for (int j = 0; j < sl.ny; ++j)
      for (int i = 0; i < sl.nx; ++i)
        st.reference[static_cast<std::size_t>(sl.index(i, j))] = sl.position(i, j, 0);
    st.reference_source = "the scenario's scalar lattice";
  } else if (!run_dir.empty()) {
    const RunManifest m = read_run_manifest(run_dir);
    for (const char* key : {"start_data", "initial_data"}) {
      auto it = m.outputs.find(key);
      if (it == m.outputs.end()) continue;
      const fs::path start = confined_run_path(run_dir, std::string("outputs.") + key, it->second);
      if (!fs::exists(start)) continue;
      Raw ref = read_data_raw(start);
      SheetState tmp;
      select_sheet(ref, opt, tmp, start.string());
      st.reference = std::move(ref.x);
      st.reference_source = start.string();
      break;
    }
  }
}

}  // namespace

LoadedRun load_run(const fs::path& run, const LoadOptions& opt) {
  LoadedRun out;
  check_model_name("", "--model", opt.model);
  if (!opt.label.empty()) check_label("--label", opt.label);
  fs::path file = run;
  std::string model = opt.model;
  std::optional<RunDirectory> dir;
  if (fs::is_directory(run)) {
    out.run_dir = run;
    dir = read_run_directory(run, opt);
    file = dir->file;
    if (model.empty()) model = dir->model;
  }

  const FileKind kind = detect(file);
  Raw raw = kind == FileKind::dump   ? read_dump_raw(file, opt)
            : kind == FileKind::data ? read_data_raw(file)
                                     : read_h5md_raw(file, opt);
  out.scenario = dir ? std::move(dir->scenario) : scenario_of_file(file, raw, opt);
  if (model.empty()) model = raw.model;
  check_model_name(file.string(), "model", raw.model);
  // An alias ("A") is recorded as its run.json id ("atomistic-A"): one model, one name.
  if (const scenario::ModelInfo* m = scenario::model_by_run_id(model)) model = m->run_id;
  const scenario::Scenario& s = out.scenario;
  const scenario::SheetLattice lat = scenario::coarse_lattice(s);

  SheetState& st = out.sheet;
  st.source = file.string();
  st.label =
      opt.label.empty() ? stem_label(out.run_dir.empty() ? file.stem() : out.run_dir) : opt.label;
  st.step = raw.step;
  st.coordinates = raw.coordinates;
  if (dir) st.notes = std::move(dir->notes);
  select_sheet(raw, opt, st, file.string());
  st.ids = std::move(raw.ids);
  st.x = std::move(raw.x);
  st.lines = std::move(raw.lines);
  st.stress = std::move(raw.stress);
  st.kind = kind_of(model, st.ids.size(), s);
  st.model = model.empty() ? (st.kind == SheetKind::coarse   ? "coarse"
                              : st.kind == SheetKind::scalar ? "scalar"
                                                             : "atomistic")
                           : model;
  if (st.ids.empty()) throw InputError(file.string(), 0, "no atoms");

  take_periodic_box(st, raw, s, file);
  check_layout_and_volume(st, s, lat, raw.count_line);
  check_particles(st, s);
  set_reference_positions(st, s, lat, out.run_dir, opt);
  return out;
}

}  // namespace delam::compare
