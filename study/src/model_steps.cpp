#include "model_steps.hpp"

#include <fmt/format.h>

#include "delam/common/error.hpp"

namespace delam::study {
namespace {

std::string rel(const std::filesystem::path& p) { return p.generic_string(); }

std::vector<Step> coarse_steps(const StepContext& x) {
  Step s = x.step("run");
  s.argv = {x.delam,        "coarse",
            "run",          x.scen,
            "-o",           rel(x.run_dir),
            "--integrator", x.study.run.coarse_integrator,
            "--threads",    std::to_string(x.o.threads)};
  s.output = x.run_dir;
  s.cores = x.o.threads;
  return {s};
}

std::vector<Step> coarse_lammps_steps(const StepContext& x) {
  Step e = x.step("export");
  e.argv = {x.delam, "coarse", "export-lammps", x.scen, "-o", rel(x.run_dir)};
  e.output = x.run_dir;
  Step l = x.step("lammps");
  if (x.o.np > 1) l.argv = {x.o.mpirun, "-np", std::to_string(x.o.np)};
  for (const std::string& a :
       {x.o.lmp, std::string("-in"), std::string("in.coarse.lmp"), std::string("-log"),
        std::string("log.lammps"), std::string("-nocite")})
    l.argv.push_back(a);
  l.cwd = x.run_dir;
  l.output = x.run_dir / "final.dump";
  l.cores = x.o.np;
  return {e, l};
}

/// Models A and B: `delam atomistic generate` writes the deck and its potential files, `delam
/// atomistic run` runs it (the potential files are hashed into the manifest).
std::vector<Step> atomistic_steps(const StepContext& x, bool silicon) {
  Step g = x.step("generate");
  g.argv = {x.delam, "atomistic", "generate", x.scen, "-o", rel(x.run_dir)};
  g.output = x.run_dir;
  Step r = x.step("run");
  r.argv = {x.delam, "atomistic", "run",      rel(x.run_dir), "--np", std::to_string(x.o.np),
            "--lmp", x.o.lmp,     "--mpirun", x.o.mpirun};
  r.output = x.run_dir / "final.dump";
  r.cores = x.o.np;
  r.hashed = {"CH.airebo"};
  if (silicon) r.hashed.push_back("SiC_CSi.tersoff");
  return {g, r};
}
std::vector<Step> model_a_steps(const StepContext& x) { return atomistic_steps(x, false); }
std::vector<Step> model_b_steps(const StepContext& x) { return atomistic_steps(x, true); }

std::vector<Step> scalar_steps(const StepContext& x) {
  Step s = x.step("run");
  s.argv = {x.delam, "scalar", "run", x.scen, "-o", rel(x.run_dir), "-q"};
  s.output = x.run_dir;
  return {s};
}

/// Once per distinct material: the first case with its material key runs `delam properties`,
/// the others share its table (the report lists them).
std::vector<Step> properties_steps(const StepContext& x) {
  if (!x.c.properties_run_by.empty()) return {};
  Step p = x.step("properties");
  p.argv = {x.delam,
            "properties",
            x.scen,
            "-o",
            rel(x.cdir / "properties"),
            "--models",
            fmt::format("{}", fmt::join(x.c.properties_models, ",")),
            "--lmp",
            x.o.lmp,
            "-q"};
  p.output = x.cdir / "properties";
  return {p};
}

// In scenario::kModels order (a unit test checks it entry by entry).
constexpr StudyModel kStudyModels[] = {
    {"coarse", coarse_steps}, {"coarse-lammps", coarse_lammps_steps},
    {"A", model_a_steps},     {"B", model_b_steps},
    {"scalar", scalar_steps}, {"properties", properties_steps},
};

}  // namespace

std::span<const StudyModel> study_models() { return kStudyModels; }

const StudyModel& study_model(std::string_view name) {
  for (const StudyModel& m : kStudyModels)
    if (m.study_name == name) return m;
  throw Error(fmt::format("model {}: the study runner has no steps for it", name));
}

}  // namespace delam::study
