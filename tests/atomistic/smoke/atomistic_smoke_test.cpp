// `delam atomistic ...` end to end: the reduced scenarios run the full protocol on 2 ranks and end
// in contact with the substrate away from the particles; every bad input fails in one line,
// marks the run directory failed and loses nothing else; --emit slurm writes a script that runs.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "delam/common/run_manifest.hpp"
#include "delam/io/lammps_data.hpp"
#include "delam/io/lammps_dump.hpp"
#include "support.hpp"

namespace delam::test {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

// CI here runs as root, where Open MPI refuses to start without these.
const bool kMpiAsRoot = [] {
  if (::geteuid() == 0) {
    ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 0);
    ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 0);
  }
  return true;
}();

std::string input(const std::string& name) {
  return std::string(DELAM_SOURCE_DIR) + "/inputs/" + name;
}

json read_json(const fs::path& file) { return json::parse(read_text(file)); }

/// Lines of a command's output that look like delam's one-line error.
std::vector<std::string> error_lines(const std::string& output) {
  std::vector<std::string> out;
  std::istringstream in(output);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("delam: error: ", 0) == 0) out.push_back(line);
  return out;
}

struct Contact {
  std::size_t away = 0, contacted = 0;
  double mean_height = 0;  ///< of the contacted atoms, A
  double max_height = 0;   ///< of every sheet atom, A
  double fraction() const {
    return away ? static_cast<double>(contacted) / static_cast<double>(away) : 0.0;
  }
};

/// Measured from final.dump and setup.json alone (not from the deck's own numbers): sheet atoms
/// farther in-plane than clearance x R from every sphere (and image) centre, and those of them
/// below contact_distance above the substrate plane z = 0.
Contact measure_contact(const fs::path& run) {
  const json setup = read_json(run / "setup.json");
  const double clearance = setup["contact_criterion"]["particle_clearance_radii"];
  const double dc = setup["contact_criterion"]["contact_distance_A"];
  EXPECT_EQ(setup["frame"]["substrate_plane_z_A"].get<double>(), 0.0);
  const auto frames = io::read_dump((run / "final.dump").string());
  EXPECT_EQ(frames.size(), 1u);
  const auto& f = frames.front();
  const auto x = dump_column(f, "x"), y = dump_column(f, "y"), z = dump_column(f, "z");
  Contact c;
  double sum = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    c.max_height = std::max(c.max_height, z[i]);
    bool away = true;
    for (const auto& sp : setup["spheres"]) {
      const double r = sp["radius_A"], cx = sp["center_A"][0], cy = sp["center_A"][1];
      away = away && std::hypot(x[i] - cx, y[i] - cy) > clearance * r;
    }
    if (!away) continue;
    ++c.away;
    if (z[i] < dc) {
      ++c.contacted;
      sum += z[i];
    }
  }
  c.mean_height = c.contacted ? sum / static_cast<double>(c.contacted) : 0.0;
  return c;
}

/// Generate and run a reduced scenario on 2 ranks; check the run directory and return its contact.
Contact run_smoke(const std::string& scenario, const std::string& model, const TempDir& dir) {
  const fs::path run = dir / "run";
  const auto gen = run_delam({"atomistic", "generate", input(scenario), "-o", run.string()});
  EXPECT_TRUE(gen.result.ok()) << gen.output;
  EXPECT_EQ(read_run_manifest(run).status, "generated");
  const auto out = run_delam({"atomistic", "run", run.string(), "--np", "2"});
  EXPECT_TRUE(out.result.ok()) << out.output;
  EXPECT_NE(out.output.find("atomistic run: stage 3/4 (contact)"), std::string::npos)
      << "no progress lines";
  const RunManifest m = read_run_manifest(run);
  EXPECT_EQ(m.model, model);
  EXPECT_EQ(m.status, "complete") << m.message;
  for (const char* key : {"final_dump", "final_data", "log", "trajectory_dump", "geometry"})
    EXPECT_TRUE(fs::exists(run / m.outputs.at(key))) << key;
  EXPECT_FALSE(fs::exists(run / "final.dump.partial"));
  const json summary = read_json(run / "summary.json");
  EXPECT_TRUE(summary["contact"]["reached"].get<bool>()) << summary.dump(2);
  EXPECT_TRUE(summary["relax"]["met"].get<bool>()) << summary.dump(2);
  EXPECT_NE(read_text(run / "log.lammps").find("Total wall time"), std::string::npos);

  const json setup = read_json(run / "setup.json");
  const auto data = io::read_lammps_data(run / "final.data");
  EXPECT_EQ(data.atoms.size(), setup["atoms"]["total"].get<std::size_t>());
  const auto dump = io::read_dump((run / "final.dump").string());
  EXPECT_EQ(dump.front().ids.size(), setup["atoms"]["sheet"].get<std::size_t>());
  for (int k = 1; k <= 6; ++k)
    EXPECT_GE(io::column_index(dump.front(), fmt::format("c_stress[{}]", k)), 0);
  EXPECT_TRUE(std::is_sorted(dump.front().ids.begin(), dump.front().ids.end()));

  const Contact c = measure_contact(run);
  fmt::print(
      "{}: {} of {} sheet atoms away from the particles are in contact ({:.4f}), mean height "
      "{:.3f} A, "
      "highest atom {:.2f} A; delam reports {:.4f} at step {}\n",
      scenario, c.contacted, c.away, c.fraction(), c.mean_height, c.max_height,
      summary["final"]["contacted_fraction"].get<double>(), summary["final_step"].get<long>());
  EXPECT_NEAR(c.fraction(), summary["final"]["contacted_fraction"].get<double>(), 1e-5);
  return c;
}

TEST(AtomisticSmoke, ModelAOpenSheetEndsInContactAwayFromTheParticles) {
  TempDir dir("delam-smoke-A-open");
  const Contact c = run_smoke("atomistic-A-open-smoke.toml", "atomistic-A", dir);
  EXPECT_GE(c.fraction(), 0.95);
  EXPECT_NEAR(c.mean_height, std::pow(2.0, 1.0 / 6.0), 0.1);  // the LJ minimum, sigma = 1 A
  EXPECT_GT(c.max_height, 6.0);                               // draped over the 0.6 nm particles
  // ctest keeps this run as the fixture of the coarse-vs-atomistic comparison
  // (tests/CMakeLists.txt, tests/atomistic/CMakeLists.txt).
  if (const char* keep = std::getenv("DELAM_ATOMISTIC_KEEP_RUN"); keep && *keep && !HasFailure()) {
    const fs::path target(keep);
    fs::remove_all(target);
    fs::create_directories(target.parent_path());
    fs::copy(dir / "run", target, fs::copy_options::recursive);
  }
}

TEST(AtomisticSmoke, ModelAPeriodicSheetEndsInContactAwayFromTheParticles) {
  TempDir dir("delam-smoke-A-periodic");
  const Contact c = run_smoke("atomistic-A-periodic-smoke.toml", "atomistic-A", dir);
  EXPECT_GE(c.fraction(), 0.95);
  EXPECT_NEAR(c.mean_height, std::pow(2.0, 1.0 / 6.0), 0.1);
  EXPECT_GT(c.max_height, 6.0);
}

TEST(AtomisticSmoke, ModelBOpenSheetEndsInContactAwayFromTheParticles) {
  TempDir dir("delam-smoke-B-open");
  const Contact c = run_smoke("atomistic-B-open-smoke.toml", "atomistic-B", dir);
  EXPECT_GE(c.fraction(), 0.95);
  EXPECT_GT(c.mean_height, 0.5);  // adsorbed on the Si(001) top layer, not through it
  EXPECT_LT(c.mean_height, 2.5);
}

// ---- bad input: one line, non-zero exit, nothing half-written, run directory marked failed ----

fs::path generate_tiny(const TempDir& dir, const std::string& name = "atomistic-A-tiny.toml") {
  const fs::path run = dir / "run";
  const auto gen = run_delam({"atomistic", "generate", input(name), "-o", run.string()});
  EXPECT_TRUE(gen.result.ok()) << gen.output;
  return run;
}

void expect_one_line_failure(const CommandOutput& out, const std::string& needle) {
  EXPECT_FALSE(out.result.ok());
  const auto errors = error_lines(out.output);
  ASSERT_EQ(errors.size(), 1u) << out.output;
  EXPECT_NE(errors[0].find(needle), std::string::npos) << errors[0];
}

void expect_marked_failed(const fs::path& run, const std::string& needle) {
  const RunManifest m = read_run_manifest(run);
  EXPECT_EQ(m.status, "failed");
  EXPECT_NE(m.message.find(needle), std::string::npos) << m.message;
  EXPECT_EQ(m.message.find('\n'), std::string::npos);
  // the setup is intact: it can be rerun once the cause is fixed
  for (const char* f :
       {"in.atomistic.lmp", "system.lmp", "substrate.lmp", "setup.json", "scenario.toml"})
    EXPECT_TRUE(fs::exists(run / f)) << f;
  EXPECT_FALSE(fs::exists(run / "final.dump"));
  EXPECT_FALSE(fs::exists(run / "final.data"));
  EXPECT_FALSE(fs::exists(run / "final.dump.partial"));
}

TEST(AtomisticBadInput, UnknownModelNamesTheKeyAndWritesNothing) {
  TempDir dir("delam-bad-model");
  std::string text = read_text(input("atomistic-A-tiny.toml"));
  text.replace(text.find("model = \"A\""), 11, "model = \"C\"");
  write_text(dir / "bad.toml", text);
  const auto out = run_delam(
      {"atomistic", "generate", (dir / "bad.toml").string(), "-o", (dir / "run").string()});
  expect_one_line_failure(out,
                          "bad.toml:19: atomistic.model = \"C\": expected one of \"A\" | \"B\"");
  EXPECT_FALSE(fs::exists(dir / "run"));
  EXPECT_FALSE(fs::exists(dir / "run.partial"));
}

TEST(AtomisticBadInput, ImpossibleGeometryNamesTheKey) {
  TempDir dir("delam-bad-geometry");
  std::string text = read_text(input("atomistic-A-tiny.toml"));
  text.replace(text.find("center_nm = [0.3, 0.2]"), 22,
               "center_nm = [0.9, 0.9]");  // rotated 10 deg: off the sheet
  write_text(dir / "off.toml", text);
  auto out = run_delam(
      {"atomistic", "generate", (dir / "off.toml").string(), "-o", (dir / "run").string()});
  expect_one_line_failure(
      out,
      "off.toml: particles[0].center_nm = [0.9, 0.9]: rotated by "
      "atomistic.particle_rotation_deg = 10 to (0.730, 1.043) nm, the particle (diameter 0.4 nm) "
      "is off the");
  text = read_text(input("atomistic-A-tiny.toml"));
  text.replace(text.find("size_nm = [2.5, 2.5]"), 20, "size_nm = [0.8, 2.5]");
  write_text(dir / "small.toml", text);
  out = run_delam(
      {"atomistic", "generate", (dir / "small.toml").string(), "-o", (dir / "run").string()});
  EXPECT_FALSE(out.result.ok());
  EXPECT_EQ(error_lines(out.output).size(), 1u) << out.output;
  EXPECT_FALSE(fs::exists(dir / "run"));
}

TEST(AtomisticBadInput, MissingPotentialAtGenerateAndAtRun) {
  TempDir dir("delam-bad-potential");
  auto out = run_delam({"atomistic", "generate", input("atomistic-B-tiny.toml"), "-o",
                        (dir / "run").string(), "--potentials", (dir / "nowhere").string()});
  expect_one_line_failure(out,
                          (dir / "nowhere" / "CH.airebo").string() + ": potential file not found");
  EXPECT_FALSE(fs::exists(dir / "run"));
  const fs::path run = generate_tiny(dir, "atomistic-B-tiny.toml");
  fs::remove(run / "SiC_CSi.tersoff");
  out = run_delam({"atomistic", "run", run.string()});
  expect_one_line_failure(out, (run / "SiC_CSi.tersoff").string() + ": missing potential file");
  expect_marked_failed(run, "SiC_CSi.tersoff: missing potential file");
  EXPECT_FALSE(fs::exists(run / "log.lammps"));  // nothing started
}

TEST(AtomisticBadInput, MissingLammpsIsReportedBeforeAnythingStarts) {
  TempDir dir("delam-bad-lmp");
  const fs::path run = generate_tiny(dir);
  const auto out =
      run_delam({"atomistic", "run", run.string(), "--lmp", (dir / "no-lmp").string()});
  expect_one_line_failure(out, "--lmp = " + (dir / "no-lmp").string() +
                                   ": LAMMPS executable not found");
  // Refused before the work (issue 23): the generated deck is left as it was, still runnable.
  const std::string before = read_text(run / "run.json");
  EXPECT_EQ(read_run_manifest(run).status, "generated");
  EXPECT_FALSE(fs::exists(run / "log.lammps"));
  EXPECT_FALSE(fs::exists(run / "final.dump"));
  EXPECT_FALSE(run_delam({"atomistic", "run", run.string(), "--lmp", (dir / "no-lmp").string()})
                   .result.ok());
  EXPECT_EQ(read_text(run / "run.json"), before);
}

TEST(AtomisticBadInput, LammpsErrorIsReportedWithTheLogAndTheDirectoryRecovers) {
  TempDir dir("delam-bad-run");
  const fs::path run = generate_tiny(dir);
  const std::string good = read_text(run / "start.data");
  write_text(run / "start.data", good.substr(0, good.size() / 2));  // truncated
  auto out = run_delam({"atomistic", "run", run.string(), "-q"});
  expect_one_line_failure(out, "ERROR: ");
  expect_one_line_failure(out, "(log: " + (run / "log.lammps").string() + ")");
  expect_marked_failed(run, "LAMMPS failed before stage 1 (reading the setup): ERROR: ");
  EXPECT_TRUE(fs::exists(run / "log.lammps"));
  // fixed input: the same directory runs to completion
  write_text(run / "start.data", good);
  out = run_delam({"atomistic", "run", run.string(), "-q"});
  EXPECT_TRUE(out.result.ok()) << out.output;
  EXPECT_EQ(read_run_manifest(run).status, "complete");
  EXPECT_TRUE(fs::exists(run / "final.dump"));
  // a complete directory is not overwritten by accident
  const std::string dump = read_text(run / "final.dump");
  out = run_delam({"atomistic", "run", run.string(), "-q"});
  expect_one_line_failure(out, "already complete (run.json); --force runs it again");
  EXPECT_EQ(read_text(run / "final.dump"), dump);
  EXPECT_EQ(read_run_manifest(run).status, "complete");
  out = run_delam({"atomistic", "run", run.string(), "-q", "--force"});
  EXPECT_TRUE(out.result.ok()) << out.output;
}

TEST(AtomisticBadInput, KilledLammpsMarksTheRunFailed) {
  TempDir dir("delam-bad-kill");
  const fs::path run = generate_tiny(dir);
  // a real lmp, killed with SIGKILL shortly after it started (as by an OOM killer or a scheduler)
  const fs::path wrapper = dir / "lmp-killed";
  write_text(
      wrapper,
      fmt::format("#!/bin/sh\n{} \"$@\" &\nchild=$!\nsleep 0.5\nkill -KILL $child\nwait $child\n"
                  "kill -KILL $$\n",
                  lammps_executable()));
  ::chmod(wrapper.c_str(), 0755);
  const auto out = run_delam({"atomistic", "run", run.string(), "-q", "--lmp", wrapper.string()});
  expect_one_line_failure(out, "killed by signal 9");
  expect_marked_failed(run, "killed by signal 9");
}

TEST(AtomisticBadInput, InterruptedDelamMarksTheRunFailed) {
  TempDir dir("delam-bad-interrupt");
  const fs::path run = generate_tiny(dir);
  // LAMMPS starts, then delam itself receives SIGTERM (as from a scheduler or `kill`)
  const fs::path wrapper = dir / "lmp-interrupt";
  write_text(
      wrapper,
      fmt::format("#!/bin/sh\n{} \"$@\" &\nchild=$!\nsleep 0.5\nkill -TERM $PPID\nsleep 0.2\n"
                  "kill -KILL $child\nwait $child\n",
                  lammps_executable()));
  ::chmod(wrapper.c_str(), 0755);
  const auto out = run_delam({"atomistic", "run", run.string(), "-q", "--lmp", wrapper.string()});
  EXPECT_EQ(out.result.term_signal, SIGTERM) << out.output;
  const RunManifest m = read_run_manifest(run);
  EXPECT_EQ(m.status, "failed");
  EXPECT_NE(m.message.find("interrupted: delam was stopped by a signal while LAMMPS ran"),
            std::string::npos)
      << m.message;
  EXPECT_FALSE(fs::exists(run / ".delam-interrupted" / "run.json"));
  EXPECT_FALSE(fs::exists(run / "final.dump"));
}

TEST(AtomisticSlurm, EmittedScriptRunsTheDeckUnmodified) {
  TempDir dir("delam-slurm");
  const fs::path run = generate_tiny(dir);
  auto out =
      run_delam({"atomistic", "run", run.string(), "--emit", "slurm", "--nodes", "2", "--ntasks",
                 "8", "--time", "02:00:00", "--partition", "short", "--module", "lammps/2021"});
  ASSERT_TRUE(out.result.ok()) << out.output;
  const std::string script = read_text(run / "job.slurm");
  for (const char* line :
       {"#!/bin/bash\n", "#SBATCH --nodes=2\n", "#SBATCH --ntasks=8\n", "#SBATCH --time=02:00:00\n",
        "#SBATCH --partition=short\n", "module load 'lammps/2021'\n",
        "srun 'lmp' -in in.atomistic.lmp -log log.lammps -nocite\n"})
    EXPECT_NE(script.find(line), std::string::npos) << line << "\n" << script;
  EXPECT_EQ(read_run_manifest(run).outputs.at("slurm_script"), "job.slurm");
  EXPECT_EQ(read_run_manifest(run).status, "generated");

  // run it as Slurm would: srun and module stand-ins on PATH, the submit directory set
  const fs::path bin = dir / "bin";
  fs::create_directories(bin);
  write_text(bin / "srun", "#!/bin/sh\nexec \"$@\"\n");  // one task, the command as given
  write_text(bin / "lmp", fmt::format("#!/bin/sh\nexec {} \"$@\"\n", lammps_executable()));
  write_text(bin / "module", "#!/bin/sh\nexit 0\n");
  for (const char* f : {"srun", "lmp", "module"}) ::chmod((bin / f).c_str(), 0755);
  const std::string path = bin.string() + ":" + std::getenv("PATH");
  out = run_command({"/usr/bin/env", "PATH=" + path, "SLURM_SUBMIT_DIR=" + run.string(),
                     "/bin/bash", (run / "job.slurm").string()},
                    dir.path());
  ASSERT_TRUE(out.result.ok()) << out.output;
  const std::string log = read_text(run / "log.lammps");
  EXPECT_NE(log.find("delam-complete"), std::string::npos);
  EXPECT_NE(log.find("Total wall time"), std::string::npos);
  EXPECT_EQ(io::read_dump((run / "final.dump").string()).front().ids.size(),
            read_json(run / "setup.json")["atoms"]["sheet"].get<std::size_t>());

  // mpirun flavour
  out = run_delam({"atomistic", "run", run.string(), "--emit", "slurm", "--ntasks", "4",
                   "--launcher", "mpirun"});
  ASSERT_TRUE(out.result.ok()) << out.output;
  EXPECT_NE(read_text(run / "job.slurm")
                .find("mpirun -np \"${SLURM_NTASKS:-4}\" 'lmp' -in in.atomistic.lmp"),
            std::string::npos);
  // Values that cannot go into the script are usage errors (exit 2), refused before writing
  // (issue 23: a newline in --partition or `--module 'x; cmd'` became a shell command).
  const std::string before = read_text(run / "job.slurm");
  for (const std::vector<std::string>& bad : {std::vector<std::string>{"--time", "banana"},
                                              {"--partition", "a\nrm -rf ~"},
                                              {"--module", "x; cmd"},
                                              {"--account", "a b"},
                                              {"--lmp", "lmp\nreboot"}}) {
    std::vector<std::string> args = {"atomistic", "run", run.string(), "--emit", "slurm"};
    args.insert(args.end(), bad.begin(), bad.end());
    out = run_delam(args);
    EXPECT_EQ(out.result.exit_code, 2) << bad[0] << ": " << out.output;
    EXPECT_NE(out.output.find("delam: error: " + bad[0] + " = "), std::string::npos) << out.output;
    EXPECT_EQ(read_text(run / "job.slurm"), before) << bad[0];
  }
  // options that only make sense for --emit are refused when running
  out = run_delam({"atomistic", "run", run.string(), "--nodes", "2"});
  expect_one_line_failure(out, "--nodes applies to --emit slurm only");
}

}  // namespace
}  // namespace delam::test
