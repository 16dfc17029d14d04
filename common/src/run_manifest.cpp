#include "delam/common/run_manifest.hpp"

#include <fmt/format.h>

#include <csignal>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "delam/common/atomic_output.hpp"
#include "delam/common/error.hpp"

namespace delam {

void write_run_manifest(const std::filesystem::path& dir, const RunManifest& m) {
  nlohmann::json j = {{"format", "delam-run"}, {"version", RunManifest::kVersion},
                      {"model", m.model},      {"scenario", m.scenario},
                      {"outputs", m.outputs},  {"status", m.status},
                      {"message", m.message}};
  write_file_atomically(dir / "run.json", j.dump(2) + "\n");
}

void mark_run_failed(const std::filesystem::path& dir, RunManifest manifest,
                     const std::string& reason) noexcept {
  try {
    manifest.status = "failed";
    manifest.message = reason.empty() ? "failed (no reason given)" : reason;
    write_run_manifest(dir, manifest);
  } catch (...) {
  }
}

namespace {
char interrupted_from[4096], interrupted_to[4096];

void rename_interrupted_manifest(int sig) {
  ::rename(interrupted_from, interrupted_to);
  std::signal(sig, SIG_DFL);
  ::raise(sig);
}
}  // namespace

InterruptedRunGuard::InterruptedRunGuard(const std::filesystem::path& dir,
                                         RunManifest interrupted) {
  side_ = dir / ".delam-interrupted";
  std::error_code ec;
  std::filesystem::create_directories(side_, ec);
  interrupted.status = "failed";
  write_run_manifest(side_, interrupted);
  std::snprintf(interrupted_from, sizeof interrupted_from, "%s", (side_ / "run.json").c_str());
  std::snprintf(interrupted_to, sizeof interrupted_to, "%s", (dir / "run.json").c_str());
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) std::signal(sig, &rename_interrupted_manifest);
}

InterruptedRunGuard::~InterruptedRunGuard() {
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) std::signal(sig, SIG_DFL);
  std::error_code ec;
  std::filesystem::remove_all(side_, ec);
}

RunManifest read_run_manifest(const std::filesystem::path& dir) {
  const auto file = dir / "run.json";
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), 0, "not a delam run directory (no run.json)");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file.string(), 0, fmt::format("malformed JSON: {}", e.what()));
  }
  if (j.value("format", "") != "delam-run")
    throw InputError(file.string(), 0, "format", j.value("format", "(missing)"),
                     "expected \"delam-run\"");
  if (j.value("version", 0) != RunManifest::kVersion)
    throw InputError(
        file.string(), 0, "version", std::to_string(j.value("version", 0)),
        fmt::format("unsupported run.json version (this delam reads {})", RunManifest::kVersion));
  RunManifest m;
  m.model = j.value("model", "");
  m.scenario = j.value("scenario", "scenario.toml");
  m.outputs = j.value("outputs", std::map<std::string, std::string>{});
  m.status = j.value("status", "");
  m.message = j.value("message", "");
  return m;
}

}  // namespace delam
