#include "delam/study/runner.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <openssl/evp.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <ctime>
#include <fstream>
#include <functional>
#include <mutex>
#include <nlohmann/json.hpp>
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

Plan make_plan(const Study& st, const RunOptions& o) {
  Plan plan;
  const std::string delam = o.delam.string();
  auto add = [&](Step s) {
    plan.steps.push_back(std::move(s));
    return plan.steps.size() - 1;
  };
  for (const Case& c : st.cases) {
    const fs::path cdir = fs::path("cases") / c.name;
    for (const std::string& m : c.models) {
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
      if (steps.empty()) continue;
      std::size_t last = 0;
      for (std::size_t k = 0; k < steps.size(); ++k) {
        if (k > 0) steps[k].deps = {last};
        steps[k].estimate_s = aux_step_estimate_s(steps[k].kind);
        last = add(std::move(steps[k]));
      }
      // The model's run: its cost from the case (registry), until one has been measured.
      plan.steps[last].estimate_s =
          run_estimate_s(info, c.model_scenarios.at(m), plan.steps[last].cores);
      if (info.run_id.empty()) continue;  // a property table: neither measured nor compared
      plan.last_run_step[c.name + "/" + m] = last;
      Step ms = step("measure");
      ms.argv = {delam, "measure", rel(run_dir), "-o", rel(cdir / ("measure-" + m)), "-q"};
      if (st.measure.grid_spacing_A)
        for (const std::string& a :
             {std::string("--grid-spacing"), fmt::format("{}", *st.measure.grid_spacing_A)})
          ms.argv.push_back(a);
      if (st.measure.z_conformed_A)
        for (const std::string& a :
             {std::string("--z-conformed"), fmt::format("{}", *st.measure.z_conformed_A)})
          ms.argv.push_back(a);
      ms.output = cdir / ("measure-" + m);
      ms.deps = {last};
      ms.estimate_s = aux_step_estimate_s(ms.kind);
      add(ms);
    }
  }
  for (const Comparison& cmp : st.comparisons) {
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
    if (st.measure.grid_spacing_A)
      for (const std::string& a :
           {std::string("--grid-spacing"), fmt::format("{}", *st.measure.grid_spacing_A)})
        s.argv.push_back(a);
    if (st.measure.z_conformed_A)
      for (const std::string& a :
           {std::string("--z-conformed"), fmt::format("{}", *st.measure.z_conformed_A)})
        s.argv.push_back(a);
    s.deps = {plan.last_run_step.at(cmp.reference.id()), plan.last_run_step.at(cmp.other.id())};
    plan.steps.push_back(std::move(s));
  }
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
  for (const Case& c : st.cases) {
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
    cases.push_back({{"properties", properties},
                     {"name", c.name},
                     {"group", c.group},
                     {"axes", axes},
                     {"models", c.models},
                     {"scenario", rel(fs::path("cases") / c.name / "scenario.toml")},
                     {"scenario_sha256", sha256_text(c.scenario_text)},
                     {"status", "pending"},
                     {"steps", steps}});
  }
  m["cases"] = cases;
  json comps = json::array();
  for (const Comparison& c : st.comparisons) {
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
    comps.push_back(j);
  }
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

void update_case_status(json& m) {
  for (json& c : m["cases"]) {
    bool all = true, failed = false, running = false, started = false;
    for (const json& s : c["steps"]) {
      const std::string st = s["status"];
      all = all && st == "complete";
      failed = failed || st == "failed" || st == "skipped";
      running = running || st == "running";
      started = started || st == "complete";
    }
    running = running || (started && !all);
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

}  // namespace

RunSummary run_study(const Study& st, const fs::path& dir, const RunOptions& opt,
                     std::ostream& report) {
  const RunOptions o = with_defaults(opt);
  const std::string lammps = check_lammps(st, o);
  const fs::path manifest_file = dir / "manifest.json";
  Plan plan = make_plan(st, o);
  const std::size_t n = plan.steps.size();
  const std::vector<bool> selected = select_steps(st, plan, o);
  json m = o.resume ? resume_manifest(st, plan, dir, selected, lammps, report)
                    : start_study_directory(st, plan, dir, lammps);
  const json invocation = {{"command_line", o.command_line},
                           {"started", now_utc()},
                           {"host", host_name()},
                           {"pid", static_cast<int>(::getpid())},
                           {"resume", o.resume}};
  bool invocation_recorded = false;
  // Write the manifest: this invocation's steps from memory, every other step as another process
  // may have written it meanwhile (Slurm array tasks share one study directory).
  auto merge_and_write = [&](bool finished) {
    const ManifestLock lock(dir);  // fcntl: across nodes on NFS, see manifest.hpp
    json disk = fs::exists(manifest_file) ? read_study_manifest(manifest_file) : m;
    if (!fs::exists(manifest_file)) disk["invocations"] = json::array();
    for (std::size_t i = 0; i < n; ++i) {
      if (!selected[i]) continue;
      entry(disk, plan.steps[i]) = entry(m, plan.steps[i]);
      if (plan.steps[i].kind == "compare")
        for (json& c : disk["comparisons"])
          if (c["id"] == plan.steps[i].comparison)
            for (const json& mine : m["comparisons"])
              if (mine["id"] == c["id"]) c = mine;
    }
    if (!invocation_recorded) {
      disk["invocations"].push_back(invocation);
      invocation_recorded = true;
    }
    if (finished)
      for (json& inv : disk["invocations"])
        if (inv["pid"] == invocation["pid"] && inv["started"] == invocation["started"])
          inv["finished"] = now_utc();
    update_case_status(disk);
    write_study_manifest(manifest_file, disk);
    m = std::move(disk);
  };
  if (!o.resume) write_study_manifest(manifest_file, m);
  merge_and_write(false);

  std::vector<std::string> state(n);
  for (std::size_t i = 0; i < n; ++i) state[i] = entry(m, plan.steps[i])["status"];

  RunSummary summary;
  for (std::size_t i = 0; i < n; ++i)
    if (state[i] == "complete") ++summary.steps_reused;
  if (summary.steps_reused > 0)
    report << fmt::format("study {}: {} step(s) complete from the first run, kept\n", st.name,
                          summary.steps_reused);
  if (st.cluster_sized)
    report << fmt::format(
        "study {}: note: this study is cluster-sized; `delam study emit-slurm` writes its batch "
        "jobs\n",
        st.name);

  struct sigaction sa {};
  sa.sa_handler = end_children_and_exit;
  sigemptyset(&sa.sa_mask);
  struct sigaction old_int {
  }, old_term{};
  ::sigaction(SIGINT, &sa, &old_int);
  ::sigaction(SIGTERM, &sa, &old_term);

  std::mutex mu;
  std::condition_variable cv;
  int used_cores = 0, running = 0;
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t finished_now = 0, to_run = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (selected[i] && state[i] == "pending") ++to_run;

  auto save = [&] { merge_and_write(false); };
  auto progress = [&] {
    if (o.quiet) return;
    int done = 0, fail = 0, run = 0;
    for (const json& c : m["cases"]) {
      const std::string s = c["status"];
      done += s == "complete";
      fail += s == "failed";
      run += s == "running";
    }
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // ETA: every step still to run is expected to take the mean wall time of the finished steps
    // of its model and kind ("A/run", "coarse/measure", ...), or, before one has finished, its
    // estimate (Step::estimate_s: the registry's cost of the model's run from the case, a
    // measured constant for the other kinds); the steps so far ran this many at a time on
    // average (one before any has finished).
    std::string eta = "ETA unknown";
    // "A/run", "coarse/measure"; comparisons belong to no model: "compare".
    const auto kind_of = [&](std::size_t i) {
      const Step& s = plan.steps[i];
      return s.model.empty() ? s.kind : s.model + "/" + s.kind;
    };
    std::map<std::string, std::pair<double, int>> by_kind;
    double all = 0, busy = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const json& e = entry(m, plan.steps[i]);
      if (selected[i] && (state[i] == "complete" || state[i] == "failed") &&
          e["wall_s"].is_number()) {
        auto& k = by_kind[kind_of(i)];
        k.first += e["wall_s"].get<double>();
        ++k.second;
        all += e["wall_s"].get<double>();
      }
    }
    // A step whose kind has neither a finished sample nor an estimate (properties) has no ETA:
    // the mean of other kinds (a 2 s measure for a 40 min LAMMPS run) would give a confident,
    // wrong one.
    std::string unsampled, estimated;
    double work = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!selected[i] || (state[i] != "pending" && state[i] != "running")) continue;
      double mean = 0;
      if (auto k = by_kind.find(kind_of(i)); k != by_kind.end()) {
        mean = k->second.first / k->second.second;
      } else if (plan.steps[i].estimate_s > 0) {
        mean = plan.steps[i].estimate_s;
        if (estimated.empty()) estimated = kind_of(i);
      } else if (unsampled.empty()) {
        unsampled = kind_of(i);
      }
      work += state[i] == "running" ? mean / 2 : mean;
    }
    if (!unsampled.empty() && finished_now < to_run) {
      eta = fmt::format("ETA unknown until a {} step has finished", unsampled);
    } else if (finished_now < to_run) {
      busy = all > 0 ? std::clamp(all / std::max(el, 1e-9), 1.0,
                                  static_cast<double>(std::max(1, o.jobs)))
                     : 1.0;
      const double left = work / busy;
      eta = eta_text(left);  // the same "ETA hh:mm:ss (in ...)" as every other progress line
      if (eta.empty())
        eta = "ETA unknown";
      else if (!estimated.empty())
        // From step caps and an idle core's rate until the model's first step has been timed.
        eta += fmt::format(", estimated until a {} step has finished", estimated);
    } else if (finished_now == to_run) {
      eta = "finished";
    }
    report << fmt::format(
                  "study {}: cases {} done / {} running / {} failed of {}; steps {}/{}; {} "
                  "elapsed; {}\n",
                  st.name, done, run, fail, m["cases"].size(), finished_now, to_run,
                  fmt_duration(el), eta)
           << std::flush;
  };

  std::vector<std::thread> workers;
  auto launch = [&](std::size_t i) {
    Step& s = plan.steps[i];
    state[i] = "running";
    json& e = entry(m, s);
    e["status"] = "running";
    e["started"] = now_utc();
    e["host"] = host_name();
    used_cores += s.cores;
    ++running;
    save();
    workers.emplace_back([&, i] {
      Step& step = plan.steps[i];
      const auto start = std::chrono::steady_clock::now();
      const std::string identity = step_identity(step);
      const StepOutcome outcome = execute_step(step, dir, identity, [&](int pid) {
        remember_child(pid);
        const auto started_ticks = process_start_ticks(pid);
        std::lock_guard<std::mutex> lock(mu);
        json& running_entry = entry(m, step);
        running_entry["pid"] = pid;
        running_entry["pid_start_ticks"] = started_ticks ? json(*started_ticks) : json(nullptr);
        running_entry["pid_identity"] = identity;
        save();
      });
      const std::string& status = outcome.status;
      std::string reason = outcome.reason;
      const int exit_code = outcome.exit_code;
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::lock_guard<std::mutex> lock(mu);
      json& done = entry(m, step);
      if (g_ended_by != 0 && status == "failed")
        reason = fmt::format(
            "ended with the study by {} (a Slurm time limit or scancel, or a "
            "kill): {}",
            g_ended_by == SIGINT ? "SIGINT" : "SIGTERM", reason);
      if (done.contains("pid")) {
        forget_child(done["pid"].get<int>());
        for (const char* k : {"pid", "pid_start_ticks", "pid_identity"}) done.erase(k);
      }
      done["status"] = status;
      done["reason"] = reason;
      done["wall_s"] = wall;
      done["finished"] = now_utc();
      if (status == "complete" && !step.hashed.empty()) {
        json h = json::object();
        for (const fs::path& f : step.hashed) {
          const fs::path p = dir / step.output.parent_path() / f;
          h[f.string()] = fs::exists(p) ? sha256_file(p) : "(missing)";
        }
        done["potentials_sha256"] = h;
      }
      if (step.kind == "compare") {
        if (status == "complete") {
          record_verdict(m, step, dir, exit_code);
        } else {
          for (json& c : m["comparisons"])
            if (c["id"] == step.comparison) c["verdict"] = "NOT RUN";
        }
      }
      state[i] = status;
      used_cores -= step.cores;
      --running;
      ++finished_now;
      save();
      progress();
      cv.notify_all();
    });
  };

  {
    std::unique_lock<std::mutex> lock(mu);
    progress();
    for (;;) {
      bool pending_left = false, started = false;
      for (std::size_t i = 0; i < n; ++i) {
        if (!selected[i] || state[i] != "pending") continue;
        const Step& s = plan.steps[i];
        bool ready = true, blocked = g_ended_by != 0;
        std::string why = blocked ? fmt::format("not run: the study was ended by {}",
                                                g_ended_by == SIGINT ? "SIGINT" : "SIGTERM")
                                  : "";
        for (std::size_t d : s.deps) {
          if (state[d] == "complete") continue;
          ready = false;
          if (state[d] == "failed" || state[d] == "skipped") {
            blocked = true;
            why = fmt::format("not run: {} {}", plan.steps[d].id, state[d]);
          } else if (!selected[d]) {
            blocked = true;
            why = fmt::format("not run: {} is not part of this run", plan.steps[d].id);
          }
        }
        if (blocked) {
          state[i] = "skipped";
          json& e = entry(m, s);
          e["status"] = "skipped";
          e["reason"] = why;
          if (s.kind == "compare")
            for (json& c : m["comparisons"])
              if (c["id"] == s.comparison) c["verdict"] = "NOT RUN";
          ++finished_now;
          save();
          started = true;
          continue;
        }
        pending_left = true;
        if (!ready) continue;
        const bool fits = running == 0 || (running < o.jobs && used_cores + s.cores <= o.cores);
        if (!fits) continue;
        launch(i);
        started = true;
      }
      if (started) continue;
      if (running == 0 && !pending_left) break;
      if (g_ended_by != 0) {
        // Ended by a signal with steps still running: wait (the lock released) for their
        // workers to record them. Without this the loop spun holding `mu` and a worker whose
        // child took over a second to end (a coarse run writing its checkpoint) could never
        // record it: the study never wrote its manifest nor exited.
        cv.wait_for(lock, std::chrono::milliseconds(200));
        continue;
      }
      // A progress line at least every 30 s, also while long steps run; a signal is seen
      // within a second.
      const auto wait_start = std::chrono::steady_clock::now();
      bool woken = false;
      while (!woken && g_ended_by == 0 &&
             std::chrono::steady_clock::now() - wait_start < std::chrono::seconds(30))
        woken = cv.wait_for(lock, std::chrono::seconds(1)) == std::cv_status::no_timeout;
      if (!woken && g_ended_by == 0) progress();
    }
  }
  for (auto& w : workers) w.join();
  ::sigaction(SIGINT, &old_int, nullptr);
  ::sigaction(SIGTERM, &old_term, nullptr);
  merge_and_write(true);
  if (const int sig = g_ended_by; sig != 0) {
    // The manifest now says what the signal ended; then end as the signal says.
    report << fmt::format("study {}: ended by signal {}; manifest {} written\n", st.name, sig,
                          fs::absolute(manifest_file).string())
           << std::flush;
    ::signal(sig, SIG_DFL);
    ::raise(sig);
  }

  finish_summary(st, dir, plan, selected, state, m, summary, report);
  return summary;
}

}  // namespace delam::study
