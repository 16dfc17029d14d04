#include "support.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "delam/common/error.hpp"

namespace delam::test {
namespace fs = std::filesystem;

TempDir::TempDir(const std::string& tag) {
  std::string templ = (fs::temp_directory_path() / (tag + "-XXXXXX")).string();
  if (!::mkdtemp(templ.data())) throw std::runtime_error("mkdtemp failed");
  path_ = templ;
}

TempDir::~TempDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  if (info && info->result()->Failed()) {
    std::fprintf(stderr, "[keeping %s for inspection]\n", path_.c_str());
    return;
  }
  std::error_code ec;
  fs::remove_all(path_, ec);
}

void write_text(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + file.string());
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string lammps_executable() {
  const char* env = std::getenv("DELAM_LMP");
  auto found = find_executable(env && *env ? env : "lmp");
  if (!found) {
    ADD_FAILURE() << "LAMMPS executable not found (install lammps, or set DELAM_LMP)";
    return "lmp";
  }
  return found->string();
}

CommandOutput run_command(const std::vector<std::string>& argv, const fs::path& dir) {
  CommandOutput out;
  ProcessOptions opt;
  opt.working_dir = dir;
  out.result = run_process(argv, opt, [&](std::string_view line) {
    out.output.append(line);
    out.output.push_back('\n');
  });
  return out;
}

CommandOutput run_lammps(const fs::path& dir, const std::string& input,
                         const std::vector<std::string>& extra) {
  std::vector<std::string> argv{lammps_executable(), "-in", input, "-nocite"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  CommandOutput out = run_command(argv, dir);
  if (!out.result.ok()) {
    std::string tail =
        out.output.size() > 3000 ? out.output.substr(out.output.size() - 3000) : out.output;
    ADD_FAILURE() << "lmp failed (" << out.result.describe() << ") in " << dir << ":\n" << tail;
  }
  return out;
}

CommandOutput run_delam(const std::vector<std::string>& args, const fs::path& dir) {
  std::vector<std::string> argv{DELAM_BINARY};
  argv.insert(argv.end(), args.begin(), args.end());
  return run_command(argv, dir);
}

int spawn_quietly(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  EXPECT_EQ(posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  return pid;
}

std::vector<double> tagged_values(const std::string& output, const std::string& tag) {
  std::istringstream in(output);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(tag + " ", 0) != 0) continue;
    std::istringstream fields(line.substr(tag.size()));
    std::vector<double> v;
    double x;
    while (fields >> x) v.push_back(x);
    return v;
  }
  ADD_FAILURE() << "no line starting with " << tag << " in output";
  return {};
}

std::vector<double> dump_column(const io::DumpFrame& frame, const std::string& name) {
  const int c = io::column_index(frame, name);
  if (c < 0) {
    ADD_FAILURE() << "dump has no column " << name;
    return {};
  }
  std::vector<double> out(frame.ids.size());
  const std::size_t nc = frame.columns.size();
  for (std::size_t i = 0; i < out.size(); ++i)
    out[i] = frame.values[i * nc + static_cast<std::size_t>(c)];
  return out;
}

double Random::uniform(double lo, double hi) {
  std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  z ^= z >> 31;
  return lo + (hi - lo) * (static_cast<double>(z >> 11) * 0x1.0p-53);
}

void perturb_into_contact(coarse::System& sys, std::uint64_t seed, double inplane, double vertical,
                          double velocity) {
  Random rng(seed);
  const auto& m = sys.model;
  for (std::size_t i = 0; i < sys.state.x.size(); ++i) {
    Vec3& x = sys.state.x[i];
    x.x += rng.uniform(-inplane, inplane);
    x.y += rng.uniform(-inplane, inplane);
    // Height of the substrate "surface": the spheres, else inside the wall's range.
    double surface = 0.5 * m.wall.cutoff;
    for (const auto& s : m.indenters) {
      const Vec3 d = m.box.delta(x, s.center);
      const double rho2 = d.x * d.x + d.y * d.y;
      if (rho2 < s.radius * s.radius)
        surface = std::max(surface, s.center.z + std::sqrt(s.radius * s.radius - rho2) - 0.3);
    }
    x.z = surface + rng.uniform(-vertical, vertical);
    if (x.z < 0.05) x.z = 0.05 + rng.uniform(0.0, 0.3);
    if (velocity > 0)
      sys.state.v[i] = {rng.uniform(-velocity, velocity), rng.uniform(-velocity, velocity),
                        rng.uniform(-velocity, velocity)};
  }
}

void flat_in_contact(coarse::System& sys, std::uint64_t seed, double noise, double velocity) {
  Random rng(seed);
  for (std::size_t i = 0; i < sys.state.x.size(); ++i) {
    Vec3& x = sys.state.x[i];
    x.x += rng.uniform(-noise, noise);
    x.y += rng.uniform(-noise, noise);
    x.z = 0.6 + rng.uniform(-noise, noise);
    if (velocity > 0)
      sys.state.v[i] = {rng.uniform(-velocity, velocity), rng.uniform(-velocity, velocity),
                        rng.uniform(-velocity, velocity)};
  }
}

}  // namespace delam::test
