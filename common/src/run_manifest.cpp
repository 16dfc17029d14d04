#include "delam/common/run_manifest.hpp"

#include <fmt/format.h>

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
