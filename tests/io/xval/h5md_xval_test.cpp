// delam's H5MD files opened by h5py and by Debian's MDAnalysis H5MDReader: shapes, units, the
// open box and the in-plane periodic box (written as all-periodic with a vacuum period in z).
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "delam/io/h5md.hpp"
#include "support.hpp"

namespace delam::test {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

void write_file(const fs::path& path, bool periodic, bool with_force) {
  const std::size_t n = 60;
  io::H5mdHeader h;
  h.creator_version = "test";
  for (std::size_t i = 0; i < n; ++i) h.ids.push_back(static_cast<std::int64_t>(i + 1));
  h.box = {periodic, 50.0, 43.30127018922193, 2000.0};
  h.scenario_toml = "schema = 1\n";
  io::H5mdWriter w(path, h);
  for (int f = 0; f < 4; ++f) {
    std::vector<Vec3> x(n), v(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double d = static_cast<double>(i);
      x[i] = {5.0 * std::fmod(d, 10.0), 4.33 * std::floor(d / 10.0), 1.0 + 0.1 * f * std::sin(d)};
      v[i] = {0.0, 0.0, 0.01 * d};
    }
    const std::int64_t step = 10000 * f;
    const double t = 0.0005 * static_cast<double>(step);
    w.append_position(step, t, x.data());
    w.append_velocity(step, t, v.data());
    if (with_force) w.append_force(step, t, v.data());
    w.append_observable("energy_bond", step, t, 0.5 * f, "eV");
    w.append_observable("max_force", step, t, 1e-3 / (f + 1), "eV angstrom-1");
  }
  std::vector<std::array<double, 6>> s(n, {1, 2, 3, 4, 5, 6});
  w.write_stress(30000, 15.0, s.data());
  w.close();
}

TEST(H5mdXval, H5pyAndMdanalysisOpenOpenAndPeriodicFiles) {
  TempDir dir("delam-xval-h5md");
  write_file(dir / "open.h5md", false, false);
  write_file(dir / "periodic.h5md", true, false);
  write_file(dir / "forces.h5md", true, true);
  const CommandOutput out =
      run_command({"/usr/bin/python3", DELAM_SOURCE_DIR "/tests/python/h5md_check.py",
                   (dir / "open.h5md").string(), (dir / "periodic.h5md").string(),
                   (dir / "forces.h5md").string()});
  ASSERT_TRUE(out.result.ok()) << out.output;
  const json r = json::parse(out.output.substr(out.output.find('[')));
  ASSERT_EQ(r.size(), 3u);
  for (const json& f : r) {
    SCOPED_TRACE(f["file"].get<std::string>());
    EXPECT_EQ(f["h5md_version"], json({1, 1}));
    EXPECT_EQ(f["creator"], "delam");
    EXPECT_EQ(f["shapes"]["position"], json({4, 60, 3}));
    EXPECT_EQ(f["shapes"]["velocity"], json({4, 60, 3}));
    EXPECT_EQ(f["shapes"]["stress"], json({1, 60, 6}));
    EXPECT_EQ(f["units"]["position"], "angstrom");
    EXPECT_EQ(f["units"]["velocity"], "Angstrom ps-1");
    EXPECT_EQ(f["units"]["stress"], "bar angstrom3");
    EXPECT_EQ(f["time_unit"], "ps");
    EXPECT_EQ(f["id_shape"], json({60}));
    EXPECT_EQ(f["observables"]["energy_bond"], json({4}));
    EXPECT_EQ(f["model"], "coarse");
    EXPECT_EQ(f["mda_n_atoms"], 60);
    EXPECT_EQ(f["mda_n_frames"], 4);
    EXPECT_EQ(f["mda_step"], 30000);
    EXPECT_DOUBLE_EQ(f["mda_time"].get<double>(), 15.0);
    EXPECT_LT(f["mda_max_position_error"].get<double>(), 1e-5);  // float32 in MDAnalysis
    EXPECT_EQ(f["mda_observables"], json({"energy_bond", "max_force"}));
  }
  // Open sheet: no edges, MDAnalysis has no unit cell.
  EXPECT_EQ(r[0]["boundary"], json({"none", "none", "none"}));
  EXPECT_FALSE(r[0]["has_edges"].get<bool>());
  EXPECT_TRUE(r[0]["mda_dimensions"].is_null());
  EXPECT_EQ(r[0]["mda_default"], "ok");
  EXPECT_EQ(r[0]["mda_units"]["length"], "Angstrom");
  EXPECT_EQ(r[0]["mda_units"]["velocity"], "Angstrom/ps");
  // In-plane periodic sheet: all-periodic for MDAnalysis with the vacuum period, true boundary
  // kept.
  EXPECT_EQ(r[1]["boundary"], json({"periodic", "periodic", "periodic"}));
  EXPECT_EQ(r[1]["delam_boundary"], json({"periodic", "periodic", "none"}));
  EXPECT_EQ(r[1]["mda_default"], "ok");
  const json dims = r[1]["mda_dimensions"];
  ASSERT_EQ(dims.size(), 6u);
  EXPECT_NEAR(dims[0].get<double>(), 50.0, 1e-4);
  EXPECT_NEAR(dims[1].get<double>(), 43.30127, 1e-4);
  EXPECT_NEAR(dims[2].get<double>(), 2000.0, 1e-3);
  EXPECT_NEAR(dims[3].get<double>(), 90.0, 1e-6);
  // Forces: stored in kJ mol-1 Angstrom-1 so that MDAnalysis (which has no eV) opens the file.
  EXPECT_EQ(r[2]["shapes"]["force"], json({4, 60, 3}));
  EXPECT_EQ(r[2]["units"]["force"], "kJ mol-1 Angstrom-1");
  EXPECT_EQ(r[2]["mda_default"], "ok");
  EXPECT_EQ(r[2]["mda_units"]["force"], "kJ/(mol*Angstrom)");
  EXPECT_NEAR(r[2]["mda_force_z_59"].get<double>(), 0.59 * io::kEvToKjPerMol, 1e-4);
}

}  // namespace
}  // namespace delam::test
