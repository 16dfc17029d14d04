#include "delam/scalar/commands.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <chrono>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>

#include "delam/common/atomic_output.hpp"
#include "delam/common/error.hpp"
#include "delam/common/input_file.hpp"
#include "delam/common/progress.hpp"
#include "delam/common/run_manifest.hpp"
#include "delam/common/version.hpp"
#include "delam/io/lammps_dump.hpp"
#include "delam/io/vtu.hpp"
#include "delam/scalar/model.hpp"
#include "delam/scenario/identity.hpp"
#include "delam/scenario/lattice.hpp"

namespace delam::scalar {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

/// LAMMPS text dump of the sites, A: positions on the lattice, z the height.
std::string format_dump(const Grid& g, const Solution& sol, const std::vector<double>& sub) {
  io::DumpFrame f;
  f.timestep = sol.iterations;
  const double hx = g.nx * g.a * 5.0, hy = g.ny * g.a * 5.0;  // half sizes, A
  double zlo = 0, zhi = 0;
  for (double z : sol.z) {
    zlo = std::min(zlo, 10 * z);
    zhi = std::max(zhi, 10 * z);
  }
  if (g.periodic) {
    f.box.flags = {"pp", "pp", "mm"};
    f.box.lo = {-hx, -hy, zlo};
    f.box.hi = {hx, hy, zhi};
  } else {
    // Open sheets: the bounding box of the sites, as coarse dumps do.
    f.box.flags = {"mm", "mm", "mm"};
    f.box.lo = {10 * g.x(0), 10 * g.y(0), zlo};
    f.box.hi = {10 * g.x(g.nx - 1), 10 * g.y(g.ny - 1), zhi};
  }
  f.columns = {"type", "x", "y", "z", "substrate_z", "attachment"};
  const auto n = static_cast<std::size_t>(g.count());
  f.ids.reserve(n);
  f.values.reserve(n * f.columns.size());
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const auto k = static_cast<std::size_t>(j * g.nx + i);
      f.ids.push_back(static_cast<std::int64_t>(k) + 1);
      for (double v : {1.0, 10 * g.x(i), 10 * g.y(j), 10 * sol.z[k], 10 * sub[k],
                       static_cast<double>(sol.attachment[k])})
        f.values.push_back(v);
    }
  std::string out;
  io::append_dump_frame(out, f);
  return out;
}

/// The height field as a quad mesh (VTK XML UnstructuredGrid, io::write_vtu): the N sites as
/// points (A) and the lattice cells within the sheet as VTK_QUAD cells (periodic seams are not
/// closed, as in coarse meshes); point data height_A, substrate_A (A) and attachment (the branch
/// of f: 0 contact, 1 adhered, 2 free; Int64), each of N values, ids j nx + i + 1 as in final.dump.
void write_mesh(const fs::path& file, const Grid& g, const Solution& sol,
                const std::vector<double>& sub, const std::string& title) {
  const auto n = static_cast<std::size_t>(g.count());
  std::vector<double> points, height, substrate;
  std::vector<std::int64_t> attachment, ids;
  points.reserve(3 * n);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const auto k = static_cast<std::size_t>(j * g.nx + i);
      points.insert(points.end(), {10 * g.x(i), 10 * g.y(j), 10 * sol.z[k]});
      height.push_back(10 * sol.z[k]);
      substrate.push_back(10 * sub[k]);
      attachment.push_back(static_cast<std::int64_t>(sol.attachment[k]));
      ids.push_back(static_cast<std::int64_t>(k) + 1);
    }
  std::vector<std::int64_t> quads;
  quads.reserve(4 * static_cast<std::size_t>(g.nx - 1) * static_cast<std::size_t>(g.ny - 1));
  for (int j = 0; j + 1 < g.ny; ++j)
    for (int i = 0; i + 1 < g.nx; ++i)
      for (int v : {j * g.nx + i, j * g.nx + i + 1, (j + 1) * g.nx + i + 1, (j + 1) * g.nx + i})
        quads.push_back(v);
  io::VtuMesh mesh;
  mesh.points = points;
  mesh.connectivity = quads;
  mesh.vertices_per_cell = 4;
  mesh.cell_type = 9;  // VTK_QUAD
  mesh.point_data = {{"height_A", std::span<const double>(height)},
                     {"substrate_A", std::span<const double>(substrate)},
                     {"attachment", std::span<const std::int64_t>(attachment)},
                     {"id", std::span<const std::int64_t>(ids)}};
  io::write_vtu(file, mesh, title);
}

constexpr int kCheckpointVersion = 1;
constexpr const char* kCheckpointFormat = "delam-scalar-checkpoint";

/// checkpoint.json: format, version, the scenario file's hash, the lattice, the SolveProgress
/// (branches as one character per site, '0' contact, '1' adhered, '2' free, index j nx + i).
std::string checkpoint_text(const scenario::Scenario& s, const Grid& g, const SolveProgress& p,
                            double elapsed_s) {
  std::string branches(p.attachment.size(), '0');
  for (std::size_t i = 0; i < p.attachment.size(); ++i)
    branches[i] = static_cast<char>('0' + static_cast<int>(p.attachment[i]));
  const json j = {{"format", kCheckpointFormat},
                  {"version", kCheckpointVersion},
                  {"scenario_hash", fmt::format("{:016x}", s.source_hash)},
                  {"nx", g.nx},
                  {"ny", g.ny},
                  {"iterations", p.iterations},
                  {"factorizations", p.factorizations},
                  {"changes", p.changes},
                  {"seen", p.seen},
                  {"solve_seconds", p.solve_seconds},
                  {"elapsed_seconds", elapsed_s},
                  {"branches", branches}};
  return j.dump() + "\n";
}

struct Resumed {
  SolveProgress progress;
  double elapsed_s = 0;
};

/// Reads `file` and refuses (InputError naming it) another format or version, another scenario,
/// another lattice or a damaged branch string.
Resumed read_checkpoint(const fs::path& file, const scenario::Scenario& s, const Grid& g) {
  const std::string text = read_input_file(file, "scalar checkpoint", 64ll << 20);
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw InputError(file.string(), 0, fmt::format("not a delam scalar checkpoint: {}", e.what()));
  }
  const auto field = [&](const char* key) -> const json& {
    if (!j.is_object() || !j.contains(key))
      throw InputError(file.string(), 0,
                       fmt::format("no \"{}\": not a whole delam scalar checkpoint", key));
    return j.at(key);
  };
  try {
    if (field("format") != kCheckpointFormat)
      throw InputError(file.string(), 0, "format", field("format").dump(),
                       fmt::format("is not \"{}\"", kCheckpointFormat));
    if (field("version") != kCheckpointVersion)
      throw InputError(
          file.string(), 0, "version", field("version").dump(),
          fmt::format("is not supported (this delam reads version {})", kCheckpointVersion));
    if (field("scenario_hash") != fmt::format("{:016x}", s.source_hash))
      throw InputError(file.string(), 0,
                       "the checkpoint belongs to another scenario (its input hash differs)");
    if (field("nx") != g.nx || field("ny") != g.ny)
      throw InputError(file.string(), 0, "nx, ny",
                       fmt::format("{}, {}", field("nx").dump(), field("ny").dump()),
                       fmt::format("do not match the scenario's {} x {} lattice", g.nx, g.ny));
    Resumed r;
    const std::string branches = field("branches").get<std::string>();
    if (branches.size() != static_cast<std::size_t>(g.count()))
      throw InputError(file.string(), 0, "branches", fmt::format("{} sites", branches.size()),
                       fmt::format("the lattice has {}", g.count()));
    r.progress.attachment.reserve(branches.size());
    for (char c : branches) {
      if (c < '0' || c > '2')
        throw InputError(file.string(), 0, "branches", fmt::format("'{}'", c),
                         "is not a branch (0 contact, 1 adhered, 2 free)");
      r.progress.attachment.push_back(static_cast<Attachment>(c - '0'));
    }
    r.progress.iterations = field("iterations").get<std::int64_t>();
    r.progress.factorizations = field("factorizations").get<std::int64_t>();
    r.progress.changes = field("changes").get<std::vector<std::int64_t>>();
    r.progress.seen = field("seen").get<std::vector<std::uint64_t>>();
    r.progress.solve_seconds = field("solve_seconds").get<double>();
    r.elapsed_s = field("elapsed_seconds").get<double>();
    if (r.progress.changes.size() != static_cast<std::size_t>(r.progress.iterations) ||
        r.progress.seen.size() != r.progress.changes.size() + 1)
      throw InputError(
          file.string(), 0, "changes, seen",
          fmt::format("{}, {} entries", r.progress.changes.size(), r.progress.seen.size()),
          fmt::format("do not fit {} iterations", r.progress.iterations));
    if (r.progress.iterations >= s.scalar.max_iterations)
      throw InputError(s.source.string(), 0, "scalar.max_iterations",
                       fmt::format("{}", s.scalar.max_iterations),
                       fmt::format("leaves nothing to resume: the checkpoint has {} iterations "
                                   "done",
                                   r.progress.iterations));
    return r;
  } catch (const json::exception& e) {
    throw InputError(file.string(), 0,
                     fmt::format("damaged delam scalar checkpoint: {}", e.what()));
  }
}

json parameters_json(const scenario::Scenario& s, const Material& m) {
  return {{"layers", s.sheet.layers},
          {"boundary", s.sheet.boundary == scenario::Boundary::open ? "open" : "periodic"},
          {"lattice_nm", s.scalar.lattice_nm},
          {"bending_eV", m.bending},
          {"tension_eV_per_nm2", m.tension},
          {"adhesion_k_eV_per_nm4", m.adhesion_k},
          {"contact_kappa_eV_per_nm4", m.contact_kappa},
          {"z_star_nm", m.z_star},
          {"pressure_eV_per_nm3", m.pressure},
          {"max_iterations", s.scalar.max_iterations}};
}

}  // namespace

void run_scenario(const scenario::Scenario& s, const fs::path& dir, const RunOptions& options,
                  std::ostream& report) {
  // Refuse what the model cannot do before any output exists.
  if (!s.nuclei.empty())
    throw InputError(s.source.string(), 0,
                     "nuclei: the scalar model has no nuclei (it has no in-plane lattice to pull "
                     "up); remove [[nuclei]] or use `delam coarse run`");
  const Grid g = grid_of(s);
  if (g.nx < 3 || g.ny < 3)
    throw InputError(s.source.string(), 0, "scalar.lattice_nm",
                     fmt::format("{}", s.scalar.lattice_nm),
                     fmt::format("gives a {} x {} lattice; the scalar model needs at least 3 x 3 "
                                 "sites",
                                 g.nx, g.ny));
  if (static_cast<long long>(g.nx) * g.ny > kMaxSites)
    throw InputError(s.source.string(), 0, "scalar.lattice_nm",
                     fmt::format("{}", s.scalar.lattice_nm),
                     fmt::format("gives {} x {} = {} sites, above the {} this solver accepts", g.nx,
                                 g.ny, static_cast<long long>(g.nx) * g.ny, kMaxSites));
  StagedDirectory staged(dir, options.resume ? ExistingOutput::resume : ExistingOutput::refuse);
  const fs::path tmp = staged.path();
  const fs::path checkpoint_file = tmp / "checkpoint.json";
  // Everything --resume needs is checked before anything is written: a refused resume leaves
  // DIR.partial as it was.
  std::optional<Resumed> resumed;
  if (options.resume) {
    staged.require_resumable(s.text, s.source);
    if (fs::exists(checkpoint_file)) resumed = read_checkpoint(checkpoint_file, s, g);
  }
  staged.keep_on_failure();
  const auto t0 = std::chrono::steady_clock::now();
  const double elapsed_before = resumed ? resumed->elapsed_s : 0.0;
  const auto elapsed_total = [&] {
    return elapsed_before +
           std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  write_file_atomically(tmp / "scenario.toml", s.text);
  RunManifest manifest;
  manifest.model = "scalar";
  manifest.status = "running";
  write_run_manifest(tmp, manifest);

  const Material m = material_of(s);
  const std::vector<double> sub = substrate_height(s, g);
  fmt::print(report,
             "scenario {}: scalar lattice {} x {} = {} sites, a = {} nm, {:.2f} x {:.2f} nm, {}\n",
             s.name, g.nx, g.ny, g.count(), g.a, g.nx * g.a, g.ny * g.a,
             g.periodic ? "periodic" : "open (free edges)");
  if (resumed)
    fmt::print(report, "resuming {} after {} solves ({:.1f} s of earlier wall time)\n",
               tmp.string(), resumed->progress.iterations, resumed->elapsed_s);
  Progress progress("scalar", 0, 0.0, options.quiet);
  SolveOptions opt;
  opt.max_iterations = s.scalar.max_iterations;
  std::vector<std::int64_t> changes =
      resumed ? resumed->progress.changes : std::vector<std::int64_t>{};
  const std::int64_t first_iteration = resumed ? resumed->progress.iterations : 0;
  opt.on_progress = [&](const SolveProgress& now) {
    write_file_atomically(checkpoint_file, checkpoint_text(s, g, now, elapsed_total()));
  };
  opt.progress = [&](std::int64_t it, std::int64_t changed) {
    changes.push_back(changed);
    const double elapsed = progress.elapsed_s();  // this process's: the rate of its solves
    const auto left = remaining_iterations(changes, opt.max_iterations - it);
    std::string eta = "ETA unknown (the changes are not decreasing yet)";
    if (left && *left == 0)
      eta = "done";
    else if (left)
      eta = fmt::format("{}, about {} more solve{} (extrapolated from the decay of the changes)",
                        eta_text(elapsed / static_cast<double>(it - first_iteration) *
                                 static_cast<double>(*left)),
                        *left, *left == 1 ? "" : "s");
    progress.message(fmt::format("iteration {}: {} sites changed branch ({:.1f} s); {}", it,
                                 changed, elapsed, eta),
                     true);
  };
  Solution sol;
  double wall = 0, zmin = 0, zmax = 0;
  const double a2 = g.a * g.a;
  run_with_failure_status(tmp, manifest, [&] {
    RunManifest interrupted = manifest;
    interrupted.message = fmt::format(
        "interrupted by a signal; {} keeps the last checkpoint: run again with --resume",
        tmp.string());
    InterruptedRunGuard interrupt_guard(tmp, interrupted);
    sol = resumed ? solve(g, m, sub, opt, std::move(resumed->progress)) : solve(g, m, sub, opt);
    wall = elapsed_total();
    // The outputs too: a failure while writing them leaves run.json "failed", not "running".
    write_file_atomically(tmp / "final.dump", format_dump(g, sol, sub));
    write_mesh(tmp / "final.vtu", g, sol, sub,
               fmt::format("delam {} scalar height field, scenario {}", version(), s.name));
    zmin = sol.z.empty() ? 0 : sol.z[0], zmax = zmin;
    for (double z : sol.z) {
      zmin = std::min(zmin, z);
      zmax = std::max(zmax, z);
    }
    json summary = {
        {"format", "delam-scalar-summary"},
        {"version", 1},
        {"delam_version", std::string(version())},
        {"scenario", scenario::identity_json(s)},
        {"model", "scalar height field (paper Appendix B)"},
        {"lattice",
         {{"nx", g.nx},
          {"ny", g.ny},
          {"sites", g.count()},
          {"spacing_nm", g.a},
          {"size_nm", {g.nx * g.a, g.ny * g.a}}}},
        {"parameters", parameters_json(s, m)},
        {"solver",
         "CHOLMOD supernodal LLT through Eigen (CholmodSupernodalLLT): one symbolic analysis, one "
         "numeric factorization per "
         "iteration"},
        {"iterations", sol.iterations},
        {"factorizations", sol.factorizations},
        {"converged", sol.converged},
        {"cycled", sol.cycled},
        {"changes_per_iteration", sol.changes},
        {"residual_eV_per_nm3", sol.residual},
        {"linear_relative_residual", sol.linear_residual},
        {"solve_seconds", sol.solve_seconds},
        {"wall_seconds", wall},
        {"resumed", resumed.has_value()},
        {"sites",
         {{"contact", sol.contact_sites},
          {"adhered", sol.adhered_sites},
          {"free", sol.free_sites}}},
        {"delaminated_area_nm2", static_cast<double>(sol.free_sites) * a2},
        {"energy_eV",
         {{"bending", sol.energy.bending},
          {"tension", sol.energy.tension},
          {"contact", sol.energy.contact},
          {"adhesion", sol.energy.adhesion},
          {"load", sol.energy.load},
          {"total", sol.energy.total()}}},
        {"z_range_nm", {zmin, zmax}},
    };
    write_file_atomically(tmp / "summary.json", summary.dump(2) + "\n");
    manifest.outputs = {
        {"final_dump", "final.dump"}, {"final_vtu", "final.vtu"}, {"summary", "summary.json"}};
    manifest.status = "complete";
    manifest.message = sol.converged ? fmt::format("converged after {} iterations", sol.iterations)
                       : sol.cycled
                           ? fmt::format(
                                 "NOT converged: the attachment set cycles (after {} "
                                 "iterations)",
                                 sol.iterations)
                           : fmt::format("NOT converged after {} iterations", sol.iterations);
    write_run_manifest(tmp, manifest);
  });
  std::error_code ec;
  fs::remove(checkpoint_file, ec);  // the run is complete: nothing is left to resume
  staged.commit();
  fmt::print(report,
             "{} in {:.2f} s ({} factorizations); residual {:.3g} eV/nm^3; sites: {} contact, {} "
             "adhered, {} free (delaminated {:.1f} nm^2); z {:.4g} .. {:.4g} nm\n",
             manifest.message, wall, sol.factorizations, sol.residual, sol.contact_sites,
             sol.adhered_sites, sol.free_sites, static_cast<double>(sol.free_sites) * a2, zmin,
             zmax);
  fmt::print(report,
             "energy (eV): bending {:.10g}  tension {:.10g}  contact {:.10g}  adhesion {:.10g}  "
             "load {:.10g}  total {:.10g}\n",
             sol.energy.bending, sol.energy.tension, sol.energy.contact, sol.energy.adhesion,
             sol.energy.load, sol.energy.total());
  fmt::print(report, "results written to {}\n", fs::absolute(dir).string());
}

}  // namespace delam::scalar
