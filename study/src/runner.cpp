#include "delam/study/runner.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <openssl/evp.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <ctime>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include "delam/common/atomic_output.hpp"
#include "delam/common/error.hpp"
#include "delam/common/input_file.hpp"
#include "delam/common/process.hpp"
#include "delam/common/progress.hpp"
#include "delam/common/run_manifest.hpp"
#include "delam/common/version.hpp"
#include "delam/scenario/models.hpp"
#include "delam/scenario/scenario.hpp"
#include "delam/study/manifest.hpp"
#include "model_steps.hpp"

namespace delam::study {
namespace fs = std::filesystem;
using json = nlohmann::json;

std::string sha256_text(std::string_view bytes) {
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int n = 0;
  EVP_Digest(bytes.data(), bytes.size(), md, &n, EVP_sha256(), nullptr);
  std::string hex;
  for (unsigned int i = 0; i < n; ++i) hex += fmt::format("{:02x}", md[i]);
  return hex;
}

std::string sha256_file(const fs::path& file) {
  // Checked as every input: a device (/dev/zero), FIFO or directory is refused before a byte is
  // read, and the hash stops at the size the file had when opened.
  const InputFile in = open_input_file(file, "study input (for its sha256)", kMaxDataFileBytes);
  EVP_MD_CTX* ctx = EVP_MD_CTX_new();
  EVP_DigestInit_ex(ctx, EVP_sha256(), nullptr);
  std::vector<char> buf(1 << 20);
  for (std::uint64_t left = in.size(); left > 0;) {
    const ssize_t got = ::read(in.fd(), buf.data(), std::min<std::uint64_t>(left, buf.size()));
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) {
      EVP_MD_CTX_free(ctx);
      throw InputError(file.string(), 0, "cannot read (for its sha256)");
    }
    EVP_DigestUpdate(ctx, buf.data(), static_cast<std::size_t>(got));
    left -= static_cast<std::uint64_t>(got);
  }
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int n = 0;
  EVP_DigestFinal_ex(ctx, md, &n);
  EVP_MD_CTX_free(ctx);
  std::string hex;
  for (unsigned int i = 0; i < n; ++i) hex += fmt::format("{:02x}", md[i]);
  return hex;
}

fs::path self_executable() {
  std::error_code ec;
  fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw Error("cannot find the delam executable (/proc/self/exe)");
  return p;
}

namespace {

std::string now_utc() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string host_name() {
  char buf[256] = {0};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

// Children run in their own process groups; a signal to the study ends them too.
constexpr int kMaxChildren = 256;
std::atomic<int> g_children[kMaxChildren];

void remember_child(int pid) {
  for (auto& slot : g_children) {
    int expected = 0;
    if (slot.compare_exchange_strong(expected, pid)) return;
  }
}
void forget_child(int pid) {
  for (auto& slot : g_children) {
    int expected = pid;
    if (slot.compare_exchange_strong(expected, 0)) return;
  }
}
// The signal that ended the study (SIGTERM from Slurm's time limit or scancel, SIGINT), or 0.
volatile std::sig_atomic_t g_ended_by = 0;
// Ends the children; run_study then records them as failed (not `running`), marks its steps
// not started as skipped, writes the manifest and re-raises the signal. Slurm sends SIGKILL
// KillWait (default 30 s) after SIGTERM: the manifest write takes milliseconds.
extern "C" void end_children_and_exit(int sig) {
  g_ended_by = sig;
  for (auto& slot : g_children)
    if (int pid = slot.load(); pid > 0) ::kill(-pid, SIGTERM);
}

/// The LAMMPS version string `lmp -h` prints ("29 Sep 2021 - Update 2"), or why not.
std::string lammps_version(const std::string& lmp) {
  std::string version;
  try {
    run_process({lmp, "-h"}, {}, [&](std::string_view line) {
      const std::string_view tag = "Large-scale Atomic/Molecular Massively Parallel Simulator - ";
      if (version.empty())
        if (auto p = line.find(tag); p != std::string_view::npos)
          version = std::string(line.substr(p + tag.size()));
    });
  } catch (const Error& e) {
    return fmt::format("unknown ({})", e.what());
  }
  while (!version.empty() && version.back() == ' ') version.pop_back();
  return version.empty() ? "unknown" : version;
}

std::string rel(const fs::path& p) { return p.generic_string(); }

struct Plan {
  std::vector<Step> steps;
  std::map<std::string, std::size_t> last_run_step;  ///< "case/model" -> its final run step
};

/// Seconds a step other than a model's run is expected to take before one of its kind has
/// finished: measured on tour.toml (smoke two particles, 12 x 12 nm) on the 2-core VM of
/// 2026-12-25 under load: export 0.5 s, generate (model B smoke) 0.7 s, measure 9.9 s, compare
/// 13.7 s. 0 (properties): no estimate.
double aux_step_estimate_s(const std::string& kind) {
  if (kind == "export" || kind == "generate") return 1;
  if (kind == "measure") return 10;
  if (kind == "compare") return 14;
  return 0;
}

/// scenario::model_seconds_estimate of `model` on the scenario text of its case; 0 when the
/// model has none.
double run_estimate_s(const scenario::ModelInfo& model, const std::string& scenario_text,
                      int cores) {
  if (model.cost == scenario::CostBasis::none) return 0;
  const scenario::Scenario s = scenario::parse_scenario(scenario_text, "study case");
  return scenario::model_seconds_estimate(model, s, cores);
}

/// The --grid-spacing and --z-conformed arguments of the study's [measure] table, the same for
/// delam measure and delam compare (none when the table gives neither).
std::vector<std::string> measure_grid_args(const Study& st) {
  std::vector<std::string> args;
  if (st.measure.grid_spacing_A)
    for (const std::string& a :
         {std::string("--grid-spacing"), fmt::format("{}", *st.measure.grid_spacing_A)})
      args.push_back(a);
  if (st.measure.z_conformed_A)
    for (const std::string& a :
         {std::string("--z-conformed"), fmt::format("{}", *st.measure.z_conformed_A)})
      args.push_back(a);
  return args;
}

/// Appends model `m`'s steps of case `c` to `plan` (model_steps.cpp; each after the one before,
/// the last its run, whose estimate is the registry's cost of the case) and, when the model
/// has a run directory, the measure step after it, recorded in plan.last_run_step.
void plan_model(Plan& plan, const Study& st, const Case& c, const std::string& m,
                const RunOptions& o) {
  const std::string delam = o.delam.string();
  const fs::path cdir = fs::path("cases") / c.name;
  const scenario::ModelInfo& info = *scenario::model_by_study_name(m);
  const std::string scen_name =
      c.model_scenarios.at(m) == c.scenario_text ? "scenario.toml" : "scenario-" + m + ".toml";
  const std::string scen = rel(cdir / scen_name);
  const std::string sha = sha256_text(c.model_scenarios.at(m));
  const fs::path run_dir = cdir / m;
  auto step = [&](const std::string& kind) {
    Step s;
    s.id = fmt::format("{}/{}/{}", c.name, m, kind);
    s.kind = kind;
    s.case_name = c.name;
    s.model = m;
    s.log = cdir / "logs" / fmt::format("{}-{}.log", m, kind);
    s.scenario_sha256 = sha;
    return s;
  };
  const StepContext x{st, c, o, delam, scen, cdir, run_dir, step};
  std::vector<Step> steps = study_model(m).steps(x);
  if (steps.empty()) return;
  std::size_t last = 0;
  for (std::size_t k = 0; k < steps.size(); ++k) {
    if (k > 0) steps[k].deps = {last};
    steps[k].estimate_s = aux_step_estimate_s(steps[k].kind);
    plan.steps.push_back(std::move(steps[k]));
    last = plan.steps.size() - 1;
  }
  // The model's run: its cost from the case (registry), until one has been measured.
  plan.steps[last].estimate_s =
      run_estimate_s(info, c.model_scenarios.at(m), plan.steps[last].cores);
  if (info.run_id.empty()) return;  // a property table: neither measured nor compared
  plan.last_run_step[c.name + "/" + m] = last;
  Step ms = step("measure");
  ms.argv = {delam, "measure", rel(run_dir), "-o", rel(cdir / ("measure-" + m)), "-q"};
  for (const std::string& a : measure_grid_args(st)) ms.argv.push_back(a);
  ms.output = cdir / ("measure-" + m);
  ms.deps = {last};
  ms.estimate_s = aux_step_estimate_s(ms.kind);
  plan.steps.push_back(std::move(ms));
}

/// The compare step of comparison `cmp` (delam compare of its two runs, with its tolerances),
/// after the run steps of both sides, which `plan` already holds.
Step compare_step(const Study& st, const Comparison& cmp, const Plan& plan,
                  const std::string& delam) {
  Step s;
  s.id = "compare/" + cmp.id;
  s.kind = "compare";
  s.comparison = cmp.id;
  s.output = fs::path("comparisons") / cmp.id;
  s.log = fs::path("comparisons") / "logs" / (cmp.id + ".log");
  s.estimate_s = aux_step_estimate_s(s.kind);
  const fs::path ref = fs::path("cases") / cmp.reference.case_name / cmp.reference.model;
  const fs::path oth = fs::path("cases") / cmp.other.case_name / cmp.other.model;
  s.argv = {delam, "compare", rel(ref), rel(oth), "-o", rel(s.output), "-q"};
  if (cmp.across_cases)
    // Cases differ in one scenario key: both runs are measured on the reference case's grid
    // (delam compare compares runs of one scenario).
    for (const std::string& a : {std::string("--scenario"), rel(ref / "scenario.toml")})
      s.argv.push_back(a);
  for (const std::string& t : cmp.tolerances)
    for (const std::string& a : {std::string("--tol"), t}) s.argv.push_back(a);
  if (!cmp.tolerances_file.empty())
    for (const std::string& a : {std::string("--tolerances"), cmp.tolerances_file.string()})
      s.argv.push_back(a);
  for (const std::string& a : measure_grid_args(st)) s.argv.push_back(a);
  s.deps = {plan.last_run_step.at(cmp.reference.id()), plan.last_run_step.at(cmp.other.id())};
  return s;
}

/// Every step of the study: per case and model its steps and measure step, then one compare
/// step per comparison.
Plan make_plan(const Study& st, const RunOptions& o) {
  Plan plan;
  for (const Case& c : st.cases)
    for (const std::string& m : c.models) plan_model(plan, st, c, m, o);
  for (const Comparison& cmp : st.comparisons)
    plan.steps.push_back(compare_step(st, cmp, plan, o.delam.string()));
  return plan;
}

/// The lines of two texts that differ first, for "the study file changed" messages.
std::string first_difference(const std::string& a, const std::string& b) {
  std::istringstream x(a), y(b);
  std::string la, lb;
  for (int line = 1;; ++line) {
    const bool ea = !std::getline(x, la), eb = !std::getline(y, lb);
    if (ea && eb) return "";
    if (ea || eb || la != lb)
      return fmt::format("line {}: was \"{}\", now \"{}\"", line, ea ? "(end of file)" : la,
                         eb ? "(end of file)" : lb);
  }
}

json step_json(const Step& s) {
  json j = {{"id", s.id},        {"kind", s.kind},    {"status", "pending"},
            {"command", s.argv}, {"log", rel(s.log)}, {"output", rel(s.output)},
            {"wall_s", nullptr}, {"reason", ""}};
  if (!s.cwd.empty()) j["cwd"] = rel(s.cwd);
  if (!s.scenario_sha256.empty()) j["scenario_sha256"] = s.scenario_sha256;
  return j;
}

/// A case's manifest entry, pending: its axes, models, scenario and its steps of `plan`, and
/// where its material's properties run writes (null when it measures no properties).
json case_json(const Case& c, const Plan& plan) {
  json axes = json::array();
  for (const AxisSetting& a : c.axes)
    axes.push_back({{"key", a.key}, {"label", a.label}, {"value", a.value}});
  json steps = json::array();
  for (const Step& s : plan.steps)
    if (s.case_name == c.name) steps.push_back(step_json(s));
  json properties = nullptr;
  if (!c.material_key.empty()) {
    const std::string owner = c.properties_run_by.empty() ? c.name : c.properties_run_by;
    properties = {{"models", c.properties_models},
                  {"run_by", owner},
                  {"output", rel(fs::path("cases") / owner / "properties")},
                  {"material_key", c.material_key}};
  }
  return {{"properties", properties},
          {"name", c.name},
          {"group", c.group},
          {"axes", axes},
          {"models", c.models},
          {"scenario", rel(fs::path("cases") / c.name / "scenario.toml")},
          {"scenario_sha256", sha256_text(c.scenario_text)},
          {"status", "pending"},
          {"steps", steps}};
}

/// A comparison's manifest entry, not yet run: its sides, rule, tolerances and its step of
/// `plan`.
json comparison_json(const Comparison& c, const Plan& plan) {
  json j = {{"id", c.id},
            {"rule", c.rule},
            {"reference", {{"case", c.reference.case_name}, {"model", c.reference.model}}},
            {"other", {{"case", c.other.case_name}, {"model", c.other.model}}},
            {"across_cases", c.across_cases},
            {"axis", c.axis},
            {"required", c.required},
            {"reason_not_required", c.reason},
            {"tolerances", c.tolerances},
            {"verdict", nullptr},
            {"failures", json::array()}};
  for (const Step& s : plan.steps)
    if (s.comparison == c.id) j["step"] = step_json(s);
  return j;
}

/// A new manifest for the plan (every step pending).
json new_manifest(const Study& st, const Plan& plan, const std::string& lammps) {
  json m = {{"format", "delam-study"}, {"version", kManifestVersion}};
  m["study"] = {{"name", st.name},
                {"description", st.description},
                {"file", fs::absolute(st.file).string()},
                {"sha256", sha256_text(st.text)},
                {"size", st.size},
                {"cluster_sized", st.cluster_sized},
                {"text", st.text}};
  json inputs = json::array();
  for (const fs::path& p : st.inputs)
    inputs.push_back({{"path", p.string()}, {"sha256", sha256_file(p)}});
  m["inputs"] = inputs;
  m["provenance"] = {{"delam_version", std::string(version())},
                     {"git_revision", std::string(git_revision())},
                     {"lammps_version", lammps},
                     {"host", host_name()}};
  m["invocations"] = json::array();
  json cases = json::array();
  for (const Case& c : st.cases) cases.push_back(case_json(c, plan));
  m["cases"] = cases;
  json comps = json::array();
  for (const Comparison& c : st.comparisons) comps.push_back(comparison_json(c, plan));
  m["comparisons"] = comps;
  return m;
}

/// The manifest entry of a step (a case's step or a comparison's).
json& entry(json& m, const Step& s) {
  if (!s.comparison.empty()) {
    for (json& c : m["comparisons"])
      if (c["id"] == s.comparison) return c["step"];
  } else {
    for (json& c : m["cases"])
      if (c["name"] == s.case_name)
        for (json& j : c["steps"])
          if (j["id"] == s.id) return j;
  }
  throw Error(fmt::format("study manifest: no entry for step {}", s.id));
}

/// Each case's status from its steps. While the study runs, a case with some steps complete and
/// the rest pending is "running"; once this invocation has ended (`study_live` false: the last
/// manifest write, after a signal or with cases not selected), it is "pending": nothing of it
/// runs, and --resume continues it.
void update_case_status(json& m, bool study_live) {
  for (json& c : m["cases"]) {
    bool all = true, failed = false, running = false, started = false;
    for (const json& s : c["steps"]) {
      const std::string st = s["status"];
      all = all && st == "complete";
      failed = failed || st == "failed" || st == "skipped";
      running = running || st == "running";
      started = started || st == "complete";
    }
    running = running || (started && !all && study_live);
    c["status"] = all ? "complete" : failed ? "failed" : running ? "running" : "pending";
  }
}

/// The environment variable that carries a step's identity token into its child process.
constexpr std::string_view kStepIdentityVariable = "DELAM_STUDY_STEP";

/// A token naming one launch of one step: this process, the step, the time and a random part,
/// so that no other process on the host holds it.
std::string step_identity(const Step& s) {
  std::random_device rd;
  return fmt::format("{}:{}:{}:{:08x}{:08x}", ::getpid(), s.id,
                     std::chrono::steady_clock::now().time_since_epoch().count(), rd(), rd());
}

/// Is the process recorded in step entry `e` still the child this study started? Its pid alone
/// is not enough (pids are reused, a manifest can be stale or edited): the process must have the
/// recorded start time (/proc/PID/stat field 22), still run `argv0`, and hold the step's identity
/// token in its environment (readable only for this user).
bool still_ours(const json& e, const std::string& argv0) {
  if (!e.contains("pid") || !e["pid"].is_number_integer()) return false;
  if (!e.contains("pid_start_ticks") || !e["pid_start_ticks"].is_number_unsigned()) return false;
  if (!e.contains("pid_identity") || !e["pid_identity"].is_string()) return false;
  const int pid = e["pid"].get<int>();
  const auto ticks = process_start_ticks(pid);
  if (!ticks || *ticks != e["pid_start_ticks"].get<unsigned long long>()) return false;
  if (!process_has_environment(
          pid, std::string(kStepIdentityVariable) + "=" + e["pid_identity"].get<std::string>()))
    return false;
  std::ifstream in(fmt::format("/proc/{}/cmdline", pid), std::ios::binary);
  if (!in) return false;
  std::string first;
  std::getline(in, first, '\0');
  return !first.empty() &&
         (first == argv0 || fs::path(first).filename() == fs::path(argv0).filename());
}

/// Did this step complete on disk? Outputs built as staged directories exist only when complete;
/// a LAMMPS deck is complete when its log has LAMMPS' final "Total wall time" line; an atomistic
/// run when its run.json says so.
bool finished_on_disk(const Step& s, const fs::path& dir) {
  std::error_code ec;
  if (s.kind == "lammps") {
    if (!fs::exists(dir / s.output, ec)) return false;
    std::ifstream log(dir / s.cwd / "log.lammps");
    std::string line;
    bool total = false;
    while (std::getline(log, line)) total = total || line.rfind("Total wall time", 0) == 0;
    return total;
  }
  const scenario::ModelInfo* model = scenario::model_by_study_name(s.model);
  if (s.kind == "run" && model && model->sheet == scenario::ModelSheet::atomistic) {
    try {
      return read_run_manifest(dir / s.output.parent_path()).status == "complete";
    } catch (const Error&) {
      return false;
    }
  }
  return fs::is_directory(dir / s.output, ec);
}

void mark_deck_complete(const Step& s, const fs::path& dir) {
  RunManifest rm = read_run_manifest(dir / s.cwd);
  rm.status = "complete";
  rm.message = fmt::format("run by delam study: {}", fmt::join(s.argv, " "));
  write_run_manifest(dir / s.cwd, rm);
}

/// Record a comparison's verdict from its scores.json (exit_code -1: from the file alone).
void record_verdict(json& m, const Step& s, const fs::path& dir, int exit_code) {
  for (json& c : m["comparisons"]) {
    if (c["id"] != s.comparison) continue;
    bool pass = exit_code == 0;
    try {
      std::ifstream in(dir / s.output / "scores.json");
      json sc = json::parse(in);
      c["failures"] = sc.value("failures", json::array());
      if (exit_code < 0) pass = sc.value("pass", false);
    } catch (const std::exception&) {
    }
    c["verdict"] = pass ? "PASS" : "FAIL";
  }
}

std::string fmt_duration(double s) {
  if (s < 90) return fmt::format("{:.0f} s", s);
  if (s < 5400) return fmt::format("{:.0f} min", s / 60);
  return fmt::format("{:.1f} h", s / 3600);
}

/// The options with their defaults filled in: this executable as delam, every core, one job per
/// core.
RunOptions with_defaults(const RunOptions& opt) {
  RunOptions o = opt;
  if (o.delam.empty()) o.delam = self_executable();
  if (o.cores <= 0) o.cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (o.jobs <= 0) o.jobs = o.cores;
  return o;
}

/// The LAMMPS version the study will run ("not used" when no step needs LAMMPS). Refuses, before
/// any work, a missing lmp or MPI launcher and OpenMPI as root without its opt-in.
std::string check_lammps(const Study& st, const RunOptions& o) {
  bool lammps_needed = false;
  for (const Case& c : st.cases) {
    for (const std::string& m : c.models)
      lammps_needed = lammps_needed || scenario::model_by_study_name(m)->uses_lammps;
    // `delam properties` runs LAMMPS for the models it measures in LAMMPS.
    for (const std::string& m : c.properties_models)
      lammps_needed = lammps_needed || (c.properties_run_by.empty() &&
                                        scenario::model_by_study_name(m)->uses_lammps);
  }
  if (!lammps_needed) return "not used";
  if (!find_executable(o.lmp))
    throw Error(
        fmt::format("LAMMPS executable '{}' not found (the study runs models in LAMMPS)", o.lmp));
  if (o.np > 1 && !find_executable(o.mpirun))
    throw Error(fmt::format("MPI launcher '{}' not found (needed for --np {})", o.mpirun, o.np));
  // OpenMPI refuses root unless told; refuse before any work rather than fail every run.
  if (o.np > 1 && ::geteuid() == 0 && !std::getenv("OMPI_ALLOW_RUN_AS_ROOT"))
    throw Error(
        fmt::format("--np {} runs LAMMPS under {} as root, which OpenMPI refuses: set "
                    "OMPI_ALLOW_RUN_AS_ROOT=1 and OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 (or "
                    "run as a normal user, or --np 1)",
                    o.np, o.mpirun));
  return lammps_version(o.lmp);
}

/// Which steps this invocation runs: every step, one case's (a Slurm array task), the
/// comparisons (the collect task) or none (--plan-only). Other processes may run the rest at
/// the same time: the manifest is merged under a lock (run_study's merge_and_write).
std::vector<bool> select_steps(const Study& st, const Plan& plan, const RunOptions& o) {
  const std::size_t n = plan.steps.size();
  std::vector<bool> selected(n, !o.plan_only);
  for (const std::string& c : o.only_cases)
    if (!st.find_case(c)) throw Error(fmt::format("--case {}: the study has no such case", c));
  for (std::size_t i = 0; i < n && !o.plan_only; ++i) {
    const Step& s = plan.steps[i];
    if (!o.only_cases.empty())
      selected[i] =
          std::find(o.only_cases.begin(), o.only_cases.end(), s.case_name) != o.only_cases.end();
    if (o.comparisons_only) selected[i] = selected[i] && s.kind == "compare";
  }
  return selected;
}

/// The manifest of an earlier run of the study in `dir`, ready to continue: refuses a changed
/// study file, a changed input or a different expansion; ends the steps a killed study left
/// running on this host; resets the selected steps that did not complete, adopting those that
/// finished after the last manifest write.
json resume_manifest(const Study& st, const Plan& plan, const fs::path& dir,
                     const std::vector<bool>& selected, const std::string& lammps,
                     std::ostream& report) {
  const fs::path manifest_file = dir / "manifest.json";
  const std::size_t n = plan.steps.size();
  json m = read_study_manifest(manifest_file);
  const std::string old_text = m["study"].value("text", "");
  if (old_text != st.text)
    throw InputError(st.file.string(), 0,
                     fmt::format("the study file changed since the first run of {} ({}); "
                                 "refusing to resume (use a new -o)",
                                 dir.string(), first_difference(old_text, st.text)));
  for (const json& in : m["inputs"]) {
    const fs::path p = in.value("path", "");
    const std::string now = fs::exists(p) ? sha256_file(p) : "(missing)";
    if (now != in.value("sha256", ""))
      throw InputError(
          p.string(), 0,
          fmt::format("this input of the study changed since the first run of {} "
                      "(sha256 {} -> {}); refusing to resume",
                      dir.string(), in.value("sha256", "").substr(0, 12), now.substr(0, 12)));
  }
  json fresh = new_manifest(st, plan, lammps);
  if (fresh["cases"].size() != m["cases"].size() ||
      fresh["comparisons"].size() != m["comparisons"].size())
    throw Error(
        fmt::format("{}: the study expands differently from the first run; refusing to resume",
                    manifest_file.string()));
  // End what a killed study left running on this host (each child leads its own process
  // group); steps of other invocations (other Slurm tasks) are theirs.
  for (std::size_t i = 0; i < n; ++i) {
    const Step& s = plan.steps[i];
    json& e = entry(m, s);
    if (!selected[i]) continue;
    if (e.contains("pid")) {
      const int pid = e["pid"].is_number_integer() ? e["pid"].get<int>() : 0;
      if (pid > 1 && e.contains("host") && e["host"] == host_name() &&
          still_ours(e, s.argv.front())) {
        ::kill(-pid, SIGKILL);
        report << fmt::format("study: ended {} (pid {}) left running by the interrupted study\n",
                              s.id, pid);
      }
      for (const char* k : {"pid", "pid_start_ticks", "pid_identity"}) e.erase(k);
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Step& s = plan.steps[i];
    if (!selected[i]) continue;
    json& e = entry(m, s);
    const bool done = e["status"] == "complete" && fs::exists(dir / s.output);
    if (done) continue;
    e = step_json(s);
    // A step that finished after the last manifest write (the study was killed in between)
    // is adopted, not rerun.
    if (finished_on_disk(s, dir)) {
      e["status"] = "complete";
      e["reason"] = "";
      e["adopted"] = true;
      if (s.kind == "lammps") mark_deck_complete(s, dir);
      if (s.kind == "compare") record_verdict(m, s, dir, -1);
    }
  }
  return m;
}

/// A new study directory `dir` (refused unless absent or empty): the study file, each case's
/// scenario (and per-model variants) and the log directories; returns the new manifest (not yet
/// written).
json start_study_directory(const Study& st, const Plan& plan, const fs::path& dir,
                           const std::string& lammps) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !(fs::is_directory(dir, ec) && fs::is_empty(dir, ec)))
    throw Error(fmt::format("{}: output exists and is not empty (choose another -o, or --resume)",
                            dir.string()));
  fs::create_directories(dir, ec);
  if (ec) throw Error(fmt::format("{}: cannot create: {}", dir.string(), ec.message()));
  json m = new_manifest(st, plan, lammps);
  write_file_atomically(dir / "study.toml", st.text);
  for (const Case& c : st.cases) {
    const fs::path cdir = dir / "cases" / c.name;
    fs::create_directories(cdir / "logs");
    write_file_atomically(cdir / "scenario.toml", c.scenario_text);
    for (const auto& [model, text] : c.model_scenarios)
      if (text != c.scenario_text)
        write_file_atomically(cdir / ("scenario-" + model + ".toml"), text);
  }
  fs::create_directories(dir / "comparisons" / "logs");
  return m;
}

/// Completes `summary` (steps_reused already counted) from the merged manifest `m` and this
/// invocation's step states, and prints the closing lines: the study's totals and every failed
/// step with its reason and log.
void finish_summary(const Study& st, const fs::path& dir, const Plan& plan,
                    const std::vector<bool>& selected, const std::vector<std::string>& state,
                    json& m, RunSummary& summary, std::ostream& report) {
  const fs::path manifest_file = dir / "manifest.json";
  const std::size_t n = plan.steps.size();
  for (std::size_t i = 0; i < n; ++i)
    if (selected[i] && (state[i] == "complete" || state[i] == "failed") &&
        entry(m, plan.steps[i]).contains("started"))
      ++summary.steps_run;
  summary.cases = static_cast<int>(m["cases"].size());
  for (const json& c : m["cases"]) {
    summary.cases_complete += c["status"] == "complete";
    summary.cases_failed += c["status"] == "failed";
  }
  for (const json& c : m["comparisons"]) {
    ++summary.comparisons;
    const json v = c["verdict"];
    const std::string verdict = v.is_string() ? v.get<std::string>() : "NOT RUN";
    summary.passed += verdict == "PASS";
    summary.failed += verdict == "FAIL";
    summary.not_run += verdict != "PASS" && verdict != "FAIL";
    if (c["required"].get<bool>() && verdict != "PASS") ++summary.required_failed;
  }
  report << fmt::format(
      "study {}: {} of {} cases complete, {} failed; comparisons: {} PASS, {} FAIL, {} not run; "
      "{} required comparison(s) not passed; manifest {}\n",
      st.name, summary.cases_complete, summary.cases, summary.cases_failed, summary.passed,
      summary.failed, summary.not_run, summary.required_failed,
      fs::absolute(manifest_file).string());
  for (const json& c : m["cases"])
    for (const json& s : c["steps"])
      if (s["status"] == "failed")
        report << fmt::format("  FAILED {}: {} (log {})\n", s["id"].get<std::string>(),
                              s["reason"].get<std::string>(),
                              (dir / s["log"].get<std::string>()).string());
}

/// What running one step's command gave: "complete" or "failed", the one-line reason of a
/// failure, and the command's exit code (-1 when it did not exit normally or did not start).
struct StepOutcome {
  std::string status = "complete", reason;
  int exit_code = -1;
};

/// Runs step `s` of the study in `dir` (its log in dir / s.log), continuing or removing what an
/// interrupted earlier attempt left; `on_start` gets the child's pid. A failure is an ERROR or
/// "delam: error:" line, a non-zero exit (except delam compare's exit 2: a finding) or a LAMMPS
/// deck that wrote no final state.
StepOutcome execute_step(const Step& s, const fs::path& dir, const std::string& identity,
                         const std::function<void(int pid)>& on_start) {
  StepOutcome out;
  std::string error_line;
  std::vector<std::string> tail;
  try {
    fs::create_directories((dir / s.log).parent_path());
    std::ofstream log(dir / s.log);
    log << "# " << fmt::format("{}", fmt::join(s.argv, " ")) << "\n";
    ProcessOptions po;
    // Every command runs in the study directory (or a run directory below it) with relative
    // paths, so that the manifest of a study does not depend on where it was written.
    po.working_dir = s.cwd.empty() ? dir : dir / s.cwd;
    po.new_process_group = true;
    po.on_start = on_start;
    // The child carries this step's identity token in its environment: --resume signals a
    // recorded pid only when that process still holds it (and has the recorded start time).
    po.extra_environment = {std::string(kStepIdentityVariable) + "=" + identity};
    // A step killed with the study (kill -9) leaves its staging directory, which every delam
    // command refuses to overwrite: a coarse or scalar run continues from it (--resume, the
    // same result); any other step's incomplete output, the study's own, is made again.
    std::vector<std::string> argv = s.argv;
    const fs::path staging = dir / (s.output.string() + ".partial");
    if (fs::exists(staging)) {
      const scenario::ModelInfo* model = scenario::model_by_study_name(s.model);
      const bool resumable = s.kind == "run" && model && model->resumes;
      if (resumable && fs::exists(staging / "scenario.toml")) {
        argv.push_back("--resume");
        log << "# continuing the interrupted run in " << rel(staging) << " (--resume)\n";
      } else {
        fs::remove_all(staging);
        log << "# removed the incomplete output " << rel(staging) << " of an interrupted step\n";
      }
    }
    ProcessResult r = run_process(argv, po, [&](std::string_view line) {
      log << line << std::endl;  // flushed: users tail the logs of running steps
      if (error_line.empty() &&
          (line.rfind("ERROR", 0) == 0 || line.rfind("delam: error:", 0) == 0))
        error_line = std::string(line);
      // The first lines that say something (not rulers of dashes): the reason of a failure
      // that printed no ERROR line (e.g. mpirun's own refusals).
      if (tail.size() < 2 && line.find_first_not_of("-= *") != std::string_view::npos)
        tail.emplace_back(line);
    });
    out.exit_code = r.exit_code;
    if (s.kind == "compare" && r.exit_code == 2 && r.term_signal == 0) {
      // delam compare ran and a tolerance failed: a finding, not a failed step.
    } else if (!r.ok() || !error_line.empty()) {
      out.status = "failed";
      out.reason =
          !error_line.empty()
              ? error_line
              : fmt::format("{} {}{}", fs::path(s.argv.front()).filename().string(), r.describe(),
                            tail.empty() ? "" : ": " + fmt::format("{}", fmt::join(tail, " ")));
    } else if (s.kind == "lammps") {
      // The exported deck ran: its run directory now holds the final state.
      if (!fs::exists(dir / s.output)) {
        out.status = "failed";
        out.reason = fmt::format("LAMMPS finished without writing {}", rel(s.output));
      } else {
        mark_deck_complete(s, dir);
      }
    }
    log << fmt::format("# {}: {}{}\n", out.status, r.describe(),
                       out.reason.empty() ? "" : "; " + out.reason);
  } catch (const std::exception& ex) {
    out.status = "failed";
    out.reason = one_line(ex.what());
  }
  return out;
}

/// One invocation of run_study: the plan and which of its steps this process runs, their
/// states, the manifest as this process knows it, and the job pool's bookkeeping. run() is
/// run_study; the other member functions are its steps. Worker threads (one per running step)
/// share the state under `mu_`.
class StudyExecution {
 public:
  /// Checks LAMMPS, plans the study and starts (or, with --resume, reopens) its directory;
  /// throws before any step runs when one of them refuses.
  StudyExecution(const Study& st, const fs::path& dir, const RunOptions& o, std::ostream& report);
  RunSummary run();

 private:
  void merge_and_write(bool finished);
  void save() { merge_and_write(false); }
  void announce_start();
  void install_signal_handlers();
  void restore_signal_handlers();
  /// What one pass of the job pool did: started or skipped a step (`started`), and whether a
  /// step of this run is still waiting for its dependencies or for cores (`pending_left`).
  struct PoolPass {
    bool started = false, pending_left = false;
  };
  /// Whether every dependency of a step completed, and why the step can never run (nullopt:
  /// it still can).
  struct Readiness {
    bool ready = true;
    std::optional<std::string> blocked_why;
  };
  /// This run's finished steps' wall time per kind (kind_of: total and count), and in all.
  struct WallTimes {
    std::map<std::string, std::pair<double, int>> by_kind;
    double all = 0;
  };
  void schedule();
  PoolPass start_ready_steps();
  Readiness readiness(std::size_t i) const;
  void skip_step(std::size_t i, const std::string& why);
  void leave_not_started(std::size_t i);
  void wait_for_a_step(std::unique_lock<std::mutex>& lock);
  void launch(std::size_t i);
  void run_step(std::size_t i);
  void record_outcome(std::size_t i, StepOutcome outcome, double wall);
  void mark_not_run(const Step& s);
  void progress();
  std::string kind_of(std::size_t i) const;
  WallTimes finished_wall_times();
  std::string eta(double elapsed);
  json potentials_sha256(const Step& step) const;
  bool finished_this_run(std::size_t i) const {
    return selected_[i] && (state_[i] == "complete" || state_[i] == "failed");
  }

  const Study& st_;
  const fs::path dir_, manifest_file_;
  const RunOptions o_;
  std::ostream& report_;
  std::string lammps_;
  Plan plan_;
  std::size_t n_ = 0;
  std::vector<bool> selected_;
  json m_;
  json invocation_;
  bool invocation_recorded_ = false;
  std::vector<std::string> state_;  ///< each step's status in this process
  /// When this process started each step (launch); read by the ETA for running steps.
  std::vector<std::chrono::steady_clock::time_point> started_at_;
  RunSummary summary_;
  struct sigaction old_int_ {
  }, old_term_{};
  std::mutex mu_;
  std::condition_variable cv_;
  int used_cores_ = 0, running_ = 0;
  std::chrono::steady_clock::time_point t0_;
  std::size_t finished_now_ = 0, to_run_ = 0;
  std::vector<std::thread> workers_;
};

StudyExecution::StudyExecution(const Study& st, const fs::path& dir, const RunOptions& o,
                               std::ostream& report)
    : st_(st), dir_(dir), manifest_file_(dir / "manifest.json"), o_(o), report_(report) {
  lammps_ = check_lammps(st_, o_);
  plan_ = make_plan(st_, o_);
  n_ = plan_.steps.size();
  selected_ = select_steps(st_, plan_, o_);
  m_ = o_.resume ? resume_manifest(st_, plan_, dir_, selected_, lammps_, report_)
                 : start_study_directory(st_, plan_, dir_, lammps_);
  invocation_ = {{"command_line", o_.command_line},
                 {"started", now_utc()},
                 {"host", host_name()},
                 {"pid", static_cast<int>(::getpid())},
                 {"resume", o_.resume}};
}

/// Writes the manifest: this invocation's steps from memory, every other step as another
/// process may have written it meanwhile (Slurm array tasks share one study directory). The
/// first write records this invocation; `finished` stamps its end.
void StudyExecution::merge_and_write(bool finished) {
  const ManifestLock lock(dir_);  // fcntl: across nodes on NFS, see manifest.hpp
  json disk = fs::exists(manifest_file_) ? read_study_manifest(manifest_file_) : m_;
  if (!fs::exists(manifest_file_)) disk["invocations"] = json::array();
  for (std::size_t i = 0; i < n_; ++i) {
    if (!selected_[i]) continue;
    entry(disk, plan_.steps[i]) = entry(m_, plan_.steps[i]);
    if (plan_.steps[i].kind == "compare")
      for (json& c : disk["comparisons"])
        if (c["id"] == plan_.steps[i].comparison)
          for (const json& mine : m_["comparisons"])
            if (mine["id"] == c["id"]) c = mine;
  }
  if (!invocation_recorded_) {
    disk["invocations"].push_back(invocation_);
    invocation_recorded_ = true;
  }
  if (finished)
    for (json& inv : disk["invocations"])
      if (inv["pid"] == invocation_["pid"] && inv["started"] == invocation_["started"])
        inv["finished"] = now_utc();
  update_case_status(disk, !finished);
  write_study_manifest(manifest_file_, disk);
  m_ = std::move(disk);
}

/// The first manifest write, each step's state from it, and the opening lines: the steps kept
/// from an earlier run, and the cluster-sized note.
void StudyExecution::announce_start() {
  if (!o_.resume) write_study_manifest(manifest_file_, m_);
  merge_and_write(false);
  state_.resize(n_);
  started_at_.resize(n_);
  for (std::size_t i = 0; i < n_; ++i) state_[i] = entry(m_, plan_.steps[i])["status"];
  for (std::size_t i = 0; i < n_; ++i)
    if (state_[i] == "complete") ++summary_.steps_reused;
  if (summary_.steps_reused > 0)
    report_ << fmt::format("study {}: {} step(s) complete from the first run, kept\n", st_.name,
                           summary_.steps_reused);
  if (st_.cluster_sized)
    report_ << fmt::format(
        "study {}: note: this study is cluster-sized; `delam study emit-slurm` writes its batch "
        "jobs\n",
        st_.name);
}

/// SIGINT and SIGTERM end the children (end_children_and_exit); the earlier handlers are kept
/// for restore_signal_handlers.
void StudyExecution::install_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = end_children_and_exit;
  sigemptyset(&sa.sa_mask);
  ::sigaction(SIGINT, &sa, &old_int_);
  ::sigaction(SIGTERM, &sa, &old_term_);
}

void StudyExecution::restore_signal_handlers() {
  ::sigaction(SIGINT, &old_int_, nullptr);
  ::sigaction(SIGTERM, &old_term_, nullptr);
}

RunSummary StudyExecution::run() {
  announce_start();
  install_signal_handlers();
  t0_ = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < n_; ++i)
    if (selected_[i] && state_[i] == "pending") ++to_run_;
  schedule();
  for (auto& w : workers_) w.join();
  restore_signal_handlers();
  merge_and_write(true);
  if (const int sig = g_ended_by; sig != 0) {
    // The manifest now says what the signal ended; then end as the signal says.
    report_ << fmt::format("study {}: ended by signal {}; manifest {} written\n", st_.name, sig,
                           fs::absolute(manifest_file_).string())
            << std::flush;
    ::signal(sig, SIG_DFL);
    ::raise(sig);
  }
  finish_summary(st_, dir_, plan_, selected_, state_, m_, summary_, report_);
  return summary_;
}

/// The job pool: starts every step whose dependencies completed while cores and jobs allow,
/// skips those a failed, skipped or unselected dependency blocks, and waits for running steps,
/// until no step is pending or running (after a signal: until none is running; the steps not
/// yet started stay pending).
void StudyExecution::schedule() {
  std::unique_lock<std::mutex> lock(mu_);
  progress();
  for (;;) {
    const PoolPass pass = start_ready_steps();
    if (pass.started) continue;
    if (running_ == 0 && !pass.pending_left) break;
    wait_for_a_step(lock);
  }
}

/// One pass over this run's pending steps: skips those that can never run, launches the ready
/// ones that fit in the free cores and jobs (a step always runs when nothing else does).
StudyExecution::PoolPass StudyExecution::start_ready_steps() {
  PoolPass pass;
  for (std::size_t i = 0; i < n_; ++i) {
    if (!selected_[i] || state_[i] != "pending") continue;
    const Step& s = plan_.steps[i];
    if (g_ended_by != 0) {
      leave_not_started(i);
      continue;
    }
    const Readiness r = readiness(i);
    if (r.blocked_why) {
      skip_step(i, *r.blocked_why);
      pass.started = true;
      continue;
    }
    pass.pending_left = true;
    if (!r.ready) continue;
    const bool fits = running_ == 0 || (running_ < o_.jobs && used_cores_ + s.cores <= o_.cores);
    if (!fits) continue;
    launch(i);
    pass.started = true;
  }
  return pass;
}

/// Step i's readiness: blocked when a dependency failed, was skipped or is not part of this run
/// (the last such dependency names the reason).
StudyExecution::Readiness StudyExecution::readiness(std::size_t i) const {
  Readiness r;
  for (std::size_t d : plan_.steps[i].deps) {
    if (state_[d] == "complete") continue;
    r.ready = false;
    if (state_[d] == "failed" || state_[d] == "skipped")
      r.blocked_why = fmt::format("not run: {} {}", plan_.steps[d].id, state_[d]);
    else if (!selected_[d])
      r.blocked_why = fmt::format("not run: {} is not part of this run", plan_.steps[d].id);
  }
  return r;
}

/// Records step i as skipped for `why` (a comparison's verdict: NOT RUN).
void StudyExecution::skip_step(std::size_t i, const std::string& why) {
  const Step& s = plan_.steps[i];
  state_[i] = "skipped";
  json& e = entry(m_, s);
  e["status"] = "skipped";
  e["reason"] = why;
  if (s.kind == "compare") mark_not_run(s);
  ++finished_now_;
  save();
}

/// The study was ended by a signal before step i started: it stays pending (a step the signal
/// ended is "failed"; one it prevented is neither failed nor skipped, and --resume runs it),
/// with the reason in its entry.
void StudyExecution::leave_not_started(std::size_t i) {
  json& e = entry(m_, plan_.steps[i]);
  e["reason"] = fmt::format("not started: the study was ended by {} (--resume runs it)",
                            g_ended_by == SIGINT ? "SIGINT" : "SIGTERM");
}

void StudyExecution::mark_not_run(const Step& s) {
  for (json& c : m_["comparisons"])
    if (c["id"] == s.comparison) c["verdict"] = "NOT RUN";
}

/// Waits, `lock` released, until a worker records a step, printing a progress line at least
/// every 30 s while long steps run; a signal is seen within a second.
void StudyExecution::wait_for_a_step(std::unique_lock<std::mutex>& lock) {
  if (g_ended_by != 0) {
    // Ended by a signal with steps still running: wait (the lock released) for their workers
    // to record them. Without this the loop spun holding `mu_` and a worker whose child took
    // over a second to end (a coarse run writing its checkpoint) could never record it: the
    // study never wrote its manifest nor exited.
    cv_.wait_for(lock, std::chrono::milliseconds(200));
    return;
  }
  const auto wait_start = std::chrono::steady_clock::now();
  bool woken = false;
  while (!woken && g_ended_by == 0 &&
         std::chrono::steady_clock::now() - wait_start < std::chrono::seconds(30))
    woken = cv_.wait_for(lock, std::chrono::seconds(1)) == std::cv_status::no_timeout;
  if (!woken && g_ended_by == 0) progress();
}

/// Marks step i running (called with `mu_` held) and starts its worker thread.
void StudyExecution::launch(std::size_t i) {
  const Step& s = plan_.steps[i];
  state_[i] = "running";
  started_at_[i] = std::chrono::steady_clock::now();
  json& e = entry(m_, s);
  e["status"] = "running";
  e["started"] = now_utc();
  e["host"] = host_name();
  used_cores_ += s.cores;
  ++running_;
  save();
  workers_.emplace_back([this, i] { run_step(i); });
}

/// A worker: runs step i's command (without `mu_`), recording the child's pid and identity in
/// the manifest as soon as it starts (for --resume), then the outcome.
void StudyExecution::run_step(std::size_t i) {
  const Step& step = plan_.steps[i];
  const auto start = std::chrono::steady_clock::now();
  const std::string identity = step_identity(step);
  StepOutcome outcome = execute_step(step, dir_, identity, [&](int pid) {
    remember_child(pid);
    const auto started_ticks = process_start_ticks(pid);
    std::lock_guard<std::mutex> lock(mu_);
    json& running_entry = entry(m_, step);
    running_entry["pid"] = pid;
    running_entry["pid_start_ticks"] = started_ticks ? json(*started_ticks) : json(nullptr);
    running_entry["pid_identity"] = identity;
    save();
  });
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  record_outcome(i, std::move(outcome), wall);
}

/// Records how step i ended: status, reason (naming the signal when the study was ended by
/// one), wall time in seconds, the potentials' sha256 and a comparison's verdict; then saves
/// the manifest, prints a progress line and wakes the job pool.
void StudyExecution::record_outcome(std::size_t i, StepOutcome outcome, double wall) {
  const Step& step = plan_.steps[i];
  std::lock_guard<std::mutex> lock(mu_);
  json& done = entry(m_, step);
  if (g_ended_by != 0 && outcome.status == "failed")
    outcome.reason =
        fmt::format("ended with the study by {} (a Slurm time limit or scancel, or a kill): {}",
                    g_ended_by == SIGINT ? "SIGINT" : "SIGTERM", outcome.reason);
  if (done.contains("pid")) {
    forget_child(done["pid"].get<int>());
    for (const char* k : {"pid", "pid_start_ticks", "pid_identity"}) done.erase(k);
  }
  done["status"] = outcome.status;
  done["reason"] = outcome.reason;
  done["wall_s"] = wall;
  done["finished"] = now_utc();
  if (outcome.status == "complete" && !step.hashed.empty())
    done["potentials_sha256"] = potentials_sha256(step);
  if (step.kind == "compare") {
    if (outcome.status == "complete")
      record_verdict(m_, step, dir_, outcome.exit_code);
    else
      mark_not_run(step);
  }
  state_[i] = outcome.status;
  used_cores_ -= step.cores;
  --running_;
  ++finished_now_;
  save();
  progress();
  cv_.notify_all();
}

/// The sha256 of each file a completed step hashes (its potentials), "(missing)" for one that
/// is not there.
json StudyExecution::potentials_sha256(const Step& step) const {
  json h = json::object();
  for (const fs::path& f : step.hashed) {
    const fs::path p = dir_ / step.output.parent_path() / f;
    h[f.string()] = fs::exists(p) ? sha256_file(p) : "(missing)";
  }
  return h;
}

/// A progress line (unless --quiet): cases done, running and failed, steps finished of this
/// run's, the time elapsed and the ETA.
void StudyExecution::progress() {
  if (o_.quiet) return;
  int done = 0, fail = 0, run = 0;
  for (const json& c : m_["cases"]) {
    const std::string s = c["status"];
    done += s == "complete";
    fail += s == "failed";
    run += s == "running";
  }
  const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  report_ << fmt::format(
                 "study {}: cases {} done / {} running / {} failed of {}; steps {}/{}; {} "
                 "elapsed; {}\n",
                 st_.name, done, run, fail, m_["cases"].size(), finished_now_, to_run_,
                 fmt_duration(el), eta(el))
          << std::flush;
}

/// "A/run", "coarse/measure"; comparisons belong to no model: "compare".
std::string StudyExecution::kind_of(std::size_t i) const {
  const Step& s = plan_.steps[i];
  return s.model.empty() ? s.kind : s.model + "/" + s.kind;
}

StudyExecution::WallTimes StudyExecution::finished_wall_times() {
  WallTimes t;
  for (std::size_t i = 0; i < n_; ++i) {
    const json& e = entry(m_, plan_.steps[i]);  // const: e["wall_s"] adds no key
    if (finished_this_run(i) && e.contains("wall_s") && e["wall_s"].is_number()) {
      auto& k = t.by_kind[kind_of(i)];
      k.first += e["wall_s"].get<double>();
      ++k.second;
      t.all += e["wall_s"].get<double>();
    }
  }
  return t;
}

/// The ETA of a progress line, `elapsed` seconds into the run: every step still to run is
/// expected to take the mean wall time of the finished steps of its kind (kind_of), or, before
/// one has finished, its estimate (Step::estimate_s: the registry's cost of the model's run
/// from the case, a measured constant for the other kinds); a running step half that. The
/// steps so far ran this many at a time on average (one before any has finished).
std::string StudyExecution::eta(double elapsed) {
  if (finished_now_ == to_run_) return "finished";
  if (finished_now_ > to_run_) return "ETA unknown";
  const WallTimes done = finished_wall_times();
  // A step whose kind has neither a finished sample nor an estimate (properties) has no ETA:
  // the mean of other kinds (a 2 s measure for a 40 min LAMMPS run) would give a confident,
  // wrong one.
  std::string unsampled, estimated, overrun;
  double work = 0;
  for (std::size_t i = 0; i < n_; ++i) {
    if (!selected_[i] || (state_[i] != "pending" && state_[i] != "running")) continue;
    double mean = 0;
    if (auto k = done.by_kind.find(kind_of(i)); k != done.by_kind.end()) {
      mean = k->second.first / k->second.second;
    } else if (plan_.steps[i].estimate_s > 0) {
      mean = plan_.steps[i].estimate_s;
      if (estimated.empty()) estimated = kind_of(i);
    } else if (unsampled.empty()) {
      unsampled = kind_of(i);
    }
    if (state_[i] != "running") {
      work += mean;
      continue;
    }
    // A running step has its mean less what it has run; one past its mean is counted as
    // ending now and named, since how much longer it takes is not known.
    const double ran =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started_at_[i]).count();
    work += std::max(mean - ran, 0.0);
    if (ran > mean && overrun.empty()) overrun = kind_of(i);
  }
  if (!unsampled.empty()) return fmt::format("ETA unknown until a {} step has finished", unsampled);
  const double busy = done.all > 0 ? std::clamp(done.all / std::max(elapsed, 1e-9), 1.0,
                                                static_cast<double>(std::max(1, o_.jobs)))
                                   : 1.0;
  std::string text = eta_text(work / busy);  // the "ETA hh:mm:ss (in ...)" of every progress line
  if (text.empty()) return "ETA unknown";
  // From step caps and an idle core's rate until the model's first step has been timed.
  if (!estimated.empty())
    text += fmt::format(", estimated until a {} step has finished", estimated);
  if (!overrun.empty()) text += fmt::format(" (a {} step has run past its estimate)", overrun);
  return text;
}

}  // namespace

RunSummary run_study(const Study& st, const fs::path& dir, const RunOptions& opt,
                     std::ostream& report) {
  StudyExecution execution(st, dir, with_defaults(opt), report);
  return execution.run();
}

}  // namespace delam::study
