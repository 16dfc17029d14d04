// `delam fvk` end to end on a coarse grid, and `delam fvk --from-run` on a tiny coarse run.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "delam/io/hdf5.hpp"
#include "support.hpp"

namespace fs = std::filesystem;
using delam::test::run_delam;
using delam::test::TempDir;
using nlohmann::json;

namespace {

json read_json(const fs::path& p) {
  std::ifstream in(p);
  return json::parse(in);
}

// Converged values over the same ranges ([10, 50] nm along and across), measured with
// `delam fvk --grid 4096 --extent-nm 1024 --fit-along-nm 10,50 --fit-across-nm 10,50` (image
// correction on; 8192 / 2048 nm agrees to 5e-4): front 0.8509, behind 1.1184, across 2.0103.
// The coarse grid (1024 points, 256 nm, the same 0.25 nm spacing) must be within 0.02 of them.
constexpr double kFront = 0.8509, kBehind = 1.1184, kAcross = 2.0103, kTolerance = 0.02;

TEST(FvkSmoke, CoarseGridExponentsAreWithinToleranceOfTheConvergedOnes) {
  TempDir tmp("delam-fvk-smoke");
  const fs::path out = tmp / "fvk";
  const auto r = run_delam({"fvk", "--grid", "1024", "--extent-nm", "256", "--fit-along-nm",
                            "10,50", "--fit-across-nm", "10,50", "-o", out.string()});
  ASSERT_TRUE(r.result.ok()) << r.output;
  for (const char* f :
       {"summary.json", "decay.h5", "slices.csv", "trace_map.csv", "slices.png", "trace_map.png"}) {
    ASSERT_TRUE(fs::exists(out / f)) << f;
    EXPECT_GT(fs::file_size(out / f), 1000u) << f;
  }
  EXPECT_FALSE(fs::exists(tmp / "fvk.partial"));
  const json s = read_json(out / "summary.json");
  EXPECT_EQ(s["format"], "delam-fvk");
  EXPECT_EQ(s["parameters"]["width_nm"], 2.0);
  EXPECT_EQ(s["parameters"]["youngs_modulus_GPa"], 2400.0);
  const json& d = s["decay"];
  ASSERT_TRUE(d["along_front"]["valid"].get<bool>());
  EXPECT_NEAR(d["along_front"]["exponent"].get<double>(), kFront, kTolerance);
  EXPECT_NEAR(d["along_behind"]["exponent"].get<double>(), kBehind, kTolerance);
  EXPECT_NEAR(d["across"]["exponent"].get<double>(), kAcross, kTolerance);
  // Compressive in front of the tip, tensile behind it (the paper's Fig. 3).
  EXPECT_EQ(d["along_front"]["sign"], -1);
  EXPECT_EQ(d["along_behind"]["sign"], 1);
  // The far field along the axis approaches the analytic dipole E p_y / (2 pi y).
  const double c = s["far_field_analytic"]["along_axis_coefficient_GPa_nm"].get<double>();
  EXPECT_NEAR(c, -478.7307, 1e-3);
  const double t50 = s["trace_GPa_at_r_nm"]["along_front"]["50"].get<double>();
  EXPECT_NEAR(t50 * 50 / c, 1.0, 0.1);
  // The ladder has the main case last and the other equation is reported.
  ASSERT_EQ(s["convergence"].size(), 5u);
  EXPECT_EQ(s["convergence"][4]["grid_points"], 1024);
  // As printed (one Laplacian), Tr(sigma) = -E K_G is local: zero to round-off beyond 10 nm.
  EXPECT_EQ(s["other_equation"]["equation"], "laplacian");
  EXPECT_LT(s["other_equation"]["max_abs_trace_on_slices_beyond_10nm_GPa"].get<double>(), 1e-6);
  EXPECT_FALSE(s["other_equation"]["decay"]["along_front"]["valid"].get<bool>());
  // The HDF5 file carries its format and version, and the slices.
  auto f = delam::io::h5::open_file(out / "decay.h5");
  EXPECT_EQ(f.attr_string("format"), "delam-fvk-decay");
  EXPECT_EQ(f.attr_double("format_version"), 1.0);
  std::vector<std::uint64_t> dims;
  const auto tr = f.group("map").read_doubles("trace_GPa", &dims);
  ASSERT_EQ(dims.size(), 2u);
  EXPECT_EQ(tr.size(), dims[0] * dims[1]);
  EXPECT_EQ(f.group("slices").children().size(), 3u);
}

TEST(FvkSmoke, BadInputIsRefusedBeforeAnyOutput) {
  TempDir tmp("delam-fvk-bad");
  const fs::path out = tmp / "fvk";
  auto r = run_delam({"fvk", "--grid", "1023", "-o", out.string()});
  EXPECT_FALSE(r.result.ok());
  EXPECT_NE(r.output.find("delam: error: --grid = 1023: must be even"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(tmp / "fvk.partial"));
  r = run_delam({"fvk", "--grid", "256", "--extent-nm", "256", "-o", out.string()});
  EXPECT_FALSE(r.result.ok());
  EXPECT_NE(r.output.find("does not resolve the wrinkle"), std::string::npos) << r.output;
  r = run_delam({"fvk", "--fit-along-nm", "50,20", "-o", out.string()});
  EXPECT_FALSE(r.result.ok());
  EXPECT_NE(r.output.find("--fit-along-nm = 50,20"), std::string::npos) << r.output;
  fs::create_directories(out);
  delam::test::write_text(out / "mine.txt", "user data\n");
  r = run_delam({"fvk", "--grid", "256", "--extent-nm", "64", "--fit-along-nm", "5,15",
                 "--fit-across-nm", "5,15", "--no-plots", "-o", out.string()});
  EXPECT_FALSE(r.result.ok()) << r.output;
  EXPECT_EQ(delam::test::read_text(out / "mine.txt"), "user data\n");
}

TEST(FvkSmoke, FromRunSlicesACoarseRunWithTheSameFitter) {
  TempDir tmp("delam-fvk-fromrun");
  delam::test::write_text(tmp / "s.toml", R"(schema = 1
name = "tiny-nucleus"
[sheet]
size_nm = [24.0, 24.0]
[[nuclei]]
from_nm = [-9.0, 0.0]
to_nm = [-2.0, 0.0]
width_nm = 1.0
force = 0.01
)");
  const fs::path run = tmp / "run";
  auto r = run_delam({"coarse", "run", (tmp / "s.toml").string(), "--steps", "4000", "--threads",
                      "1", "-q", "-o", run.string()});
  ASSERT_TRUE(r.result.ok()) << r.output;
  const fs::path out = tmp / "decay";
  r = run_delam({"fvk", "--from-run", run.string(), "--grid", "512", "--extent-nm", "128",
                 "--fit-along-nm", "1,6", "--fit-across-nm", "1,6", "-q", "-o", out.string()});
  ASSERT_TRUE(r.result.ok()) << r.output;
  const json s = read_json(out / "summary.json");
  EXPECT_EQ(s["format"], "delam-fvk-from-run");
  EXPECT_EQ(s["scenario"], "tiny-nucleus");
  for (const char* k : {"along_front", "along_behind", "across"}) {
    ASSERT_TRUE(s["coarse_decay"].contains(k)) << k;
    ASSERT_TRUE(s["fvk_decay_same_ranges"].contains(k)) << k;
    EXPECT_EQ(s["coarse_decay"][k]["fit_range_nm"][1], 6.0);
  }
  EXPECT_TRUE(fs::exists(out / "slices.png"));
  EXPECT_TRUE(fs::exists(out / "trace_map.png"));
  EXPECT_TRUE(fs::exists(out / "fvk" / "summary.json"));
  auto f = delam::io::h5::open_file(out / "decay.h5");
  EXPECT_EQ(f.attr_string("source"), "coarse");
  EXPECT_GT(f.group("slices").group("along_front").read_doubles("r_nm").size(), 10u);
}

}  // namespace
