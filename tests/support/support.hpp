#pragma once
// Shared helpers of the delam test suites.
#include <filesystem>
#include <string>
#include <vector>

#include "delam/coarse/model.hpp"
#include "delam/common/process.hpp"
#include "delam/io/lammps_dump.hpp"

namespace delam::test {

/// A fresh directory under the system temp dir, removed on destruction unless the test failed.
class TempDir {
 public:
  explicit TempDir(const std::string& tag = "delam-test");
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

void write_text(const std::filesystem::path& file, const std::string& text);
std::string read_text(const std::filesystem::path& file);

/// The LAMMPS executable: $DELAM_LMP, else `lmp` on PATH. Fails the test if there is none.
std::string lammps_executable();

struct CommandOutput {
  ProcessResult result;
  std::string output;  ///< merged stdout+stderr
};
/// Run a program (argument vector) in `dir` and collect its output.
CommandOutput run_command(const std::vector<std::string>& argv,
                          const std::filesystem::path& dir = {});
/// Run `lmp -in input` in `dir`; asserts success (and prints the log tail on failure).
CommandOutput run_lammps(const std::filesystem::path& dir, const std::string& input,
                         const std::vector<std::string>& extra_args = {});
/// Run the delam CLI.
CommandOutput run_delam(const std::vector<std::string>& args,
                        const std::filesystem::path& dir = {});

/// Start a program (argument vector, argv[0] a path) with stdout and stderr to /dev/null and
/// return its pid without waiting: for tests that kill a run part way (kill, waitpid).
int spawn_quietly(const std::vector<std::string>& argv);

/// Parse "TAG v1 v2 ..." from LAMMPS output lines.
std::vector<double> tagged_values(const std::string& output, const std::string& tag);

/// Values of one dump column in frame order.
std::vector<double> dump_column(const io::DumpFrame& frame, const std::string& name);

/// A deterministic pseudo-random generator for perturbations (splitmix64).
class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed) {}
  double uniform(double lo, double hi);

 private:
  std::uint64_t state_;
};

/// Deform a built sheet into contact with the substrate and the spheres: in-plane noise of
/// +-inplane A, heights draped over the spheres (slightly inside them) or inside the wall range,
/// plus +-vertical A of noise. Velocities get +-velocity A/ps noise.
void perturb_into_contact(coarse::System& sys, std::uint64_t seed, double inplane = 0.3,
                          double vertical = 0.3, double velocity = 0.0);

/// A gently perturbed flat sheet lying inside the wall's range (z = 0.6 +- noise A), so that it
/// touches the substrate everywhere and sits up to 0.6 A inside every sphere's footprint: contact
/// with wall and spheres at moderate forces, suitable for running dynamics. In-plane noise +-noise
/// A.
void flat_in_contact(coarse::System& sys, std::uint64_t seed, double noise = 0.05,
                     double velocity = 0.0);

}  // namespace delam::test
