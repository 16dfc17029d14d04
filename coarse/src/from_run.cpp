#include "delam/coarse/from_run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <system_error>

#include "delam/coarse/interpolate.hpp"
#include "delam/common/error.hpp"
#include "delam/common/run_manifest.hpp"
#include "delam/io/lammps_data.hpp"

namespace delam::coarse {
namespace fs = std::filesystem;

namespace {

/// `relative` (read from RUN/run.json under `key`) inside `run`: refused when absolute, when it
/// climbs out with "..", or when it resolves (symlinks followed) outside the run directory.
fs::path confined(const fs::path& run, const std::string& key, const std::string& relative) {
  const std::string manifest = (run / "run.json").string();
  const fs::path rel(relative);
  if (relative.empty() || rel.is_absolute())
    throw InputError(manifest, 0, key, relative, "must be a path inside the run directory");
  for (const auto& part : rel)
    if (part == "..")
      throw InputError(manifest, 0, key, relative, "leaves the run directory (\"..\")");
  std::error_code ec;
  const fs::path root = fs::canonical(run, ec);
  const fs::path target = fs::weakly_canonical(run / rel, ec);
  const auto mismatch = std::mismatch(root.begin(), root.end(), target.begin(), target.end());
  if (ec || mismatch.first != root.end())
    throw InputError(manifest, 0, key, relative,
                     "resolves outside the run directory (through a symbolic link)");
  return target;
}

}  // namespace

FromRunStart load_from_run(const fs::path& run, const scenario::Scenario& target,
                           const scenario::SheetLattice& target_lattice) {
  std::error_code ec;
  if (!fs::is_directory(run, ec))
    throw InputError(run.string(), 0, "--from", run.string(), "not a run directory");
  const RunManifest m = read_run_manifest(run);
  const std::string manifest = (run / "run.json").string();
  if (m.model != "coarse")
    throw InputError(manifest, 0, "model", m.model,
                     "--from needs a native coarse run (delam coarse run)");
  if (m.status != "complete")
    throw InputError(manifest, 0, "status", m.status,
                     "--from needs a complete run (its final state)");
  const auto data_key = m.outputs.find("final_data");
  if (data_key == m.outputs.end())
    throw InputError(manifest, 0, "outputs.final_data", "(missing)", "the run has no final state");
  const scenario::Scenario source = scenario::read_scenario(confined(run, "scenario", m.scenario));
  const fs::path data_file = confined(run, "outputs.final_data", data_key->second);
  const io::LammpsData data = io::read_lammps_data(data_file);
  const scenario::SheetLattice lat = scenario::coarse_lattice(source);
  if (static_cast<std::int64_t>(data.atoms.size()) != lat.count())
    throw InputError(data_file.string(), 0,
                     fmt::format("{} atoms, but the run's scenario has a {} x {} lattice ({} "
                                 "particles): not this run's final state",
                                 data.atoms.size(), lat.nx, lat.ny, lat.count()));
  std::vector<Vec3> xs(static_cast<std::size_t>(lat.count()));
  std::vector<bool> seen(xs.size(), false);
  for (const io::DataAtom& a : data.atoms) {
    if (a.id < 1 || a.id > lat.count() || seen[static_cast<std::size_t>(a.id - 1)])
      throw InputError(data_file.string(), a.line, "atom id", std::to_string(a.id),
                       "not a site of the run's lattice (ids 1..N, once each)");
    seen[static_cast<std::size_t>(a.id - 1)] = true;
    xs[static_cast<std::size_t>(a.id - 1)] = io::unwrapped_position(data.box, a);
  }
  if (const std::string why = sheets_compatible(lat, target_lattice); !why.empty())
    throw InputError(run.string(), 0, "--from", run.string(),
                     fmt::format("its sheet cannot start {}: {}", target.source.string(), why));
  const InterpolatedState st = interpolate_sheet(lat, xs, target_lattice, lat.a);
  if (st.gap)
    throw InputError(
        run.string(), 0, "--from", run.string(),
        fmt::format("its sheet ({:.2f} x {:.2f} nm, lattice {:g} A) does not cover {}'s "
                    "({:.2f} x {:.2f} nm): site {} at ({:.1f}, {:.1f}) A is {:.2f} A outside it "
                    "(at most one source spacing is allowed)",
                    lat.size_x() / 10, lat.size_y() / 10, lat.a, target.source.string(),
                    target_lattice.size_x() / 10, target_lattice.size_y() / 10, st.gap->site + 1,
                    st.gap->reference.x, st.gap->reference.y, st.gap->distance));
  FromRunStart out;
  out.run = fs::absolute(run);
  out.scenario_name = source.name;
  out.scenario_hash = source.source_hash;
  out.lattice_A = lat.a;
  out.particles = lat.count();
  out.x = st.x;
  return out;
}

}  // namespace delam::coarse
