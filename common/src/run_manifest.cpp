#include "delam/common/run_manifest.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "delam/common/atomic_output.hpp"
#include "delam/common/confined_path.hpp"
#include "delam/common/error.hpp"
#include "delam/common/input_file.hpp"

namespace delam {
namespace {

/// 1-based line of byte offset `byte` (nlohmann counts bytes from 1, past the error).
int line_of_byte(std::string_view text, std::size_t byte) {
  const std::size_t end = std::min(byte > 0 ? byte - 1 : 0, text.size());
  return 1 + static_cast<int>(
                 std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(end), '\n'));
}

}  // namespace

void write_run_manifest(const std::filesystem::path& dir, const RunManifest& m) {
  nlohmann::json j = {{"format", "delam-run"}, {"version", RunManifest::kVersion},
                      {"model", m.model},      {"scenario", m.scenario},
                      {"outputs", m.outputs},  {"status", m.status},
                      {"message", m.message}};
  if (!m.provenance.empty()) j["provenance"] = m.provenance;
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
  if (!std::filesystem::exists(file))
    throw InputError(file.string(), 0, "not a delam run directory (no run.json)");
  const std::string text = read_input_file(file, "run.json", kMaxJsonBytes);
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // e.what() is the library's "[json.exception.parse_error.101] parse error at line ..." text;
    // the byte offset is all a user needs besides the file.
    throw InputError(file.string(), line_of_byte(text, e.byte),
                     fmt::format("malformed JSON (at byte {}): not a delam run.json", e.byte));
  }
  if (!j.is_object())
    throw InputError(file.string(), 0,
                     fmt::format("expected a JSON object, found a JSON {}", j.type_name()));
  auto text_field = [&](const char* key, std::string fallback) {
    if (!j.contains(key)) return fallback;
    if (!j[key].is_string())
      throw InputError(file.string(), 0, key, one_line(j[key].dump()).substr(0, 80),
                       "expected a string");
    return j[key].get<std::string>();
  };
  const std::string format = text_field("format", "(missing)");
  if (format != "delam-run")
    throw InputError(file.string(), 0, "format", format, "expected \"delam-run\"");
  if (!j.contains("version") || !j["version"].is_number_integer() ||
      j["version"].get<std::int64_t>() != RunManifest::kVersion)
    throw InputError(
        file.string(), 0, "version",
        j.contains("version") ? one_line(j["version"].dump()) : "(missing)",
        fmt::format("unsupported run.json version (this delam reads {})", RunManifest::kVersion));
  RunManifest m;
  m.model = text_field("model", "");
  m.scenario = text_field("scenario", "scenario.toml");
  // Every path run.json names stays inside the run directory, for every reader (measure,
  // compare, coarse snapshot, atomistic run): a tampered or copied run.json reads nothing else.
  confined_path(dir, "run directory", file, "scenario", m.scenario);
  m.status = text_field("status", "");
  m.message = text_field("message", "");
  if (j.contains("outputs")) {
    const auto& outputs = j["outputs"];
    if (!outputs.is_object())
      throw InputError(file.string(), 0, "outputs", one_line(outputs.dump()).substr(0, 80),
                       "expected an object of names to file names");
    for (const auto& [name, value] : outputs.items()) {
      if (!value.is_string())
        throw InputError(file.string(), 0, "outputs." + name, one_line(value.dump()).substr(0, 80),
                         "expected a string (a file name)");
      m.outputs[name] = value.get<std::string>();
      confined_path(dir, "run directory", file, "outputs." + name, m.outputs[name]);
    }
  }
  // A status no delam writes ("bogus", "") is not a state any reader may act on.
  static constexpr const char* kStatuses[] = {"complete", "generated", "running", "failed",
                                              "snapshot"};
  if (std::find(std::begin(kStatuses), std::end(kStatuses), m.status) == std::end(kStatuses))
    throw InputError(file.string(), 0, "status",
                     m.status.empty() ? "(missing)" : one_line(m.status),
                     "unknown run status (delam writes complete, generated, running, failed, "
                     "snapshot)");
  if (j.contains("provenance")) {
    const auto& prov = j["provenance"];
    if (!prov.is_object())
      throw InputError(file.string(), 0, "provenance", one_line(prov.dump()).substr(0, 80),
                       "expected an object of names to strings");
    for (const auto& [name, value] : prov.items()) {
      if (!value.is_string())
        throw InputError(file.string(), 0, "provenance." + name,
                         one_line(value.dump()).substr(0, 80), "expected a string");
      m.provenance[name] = value.get<std::string>();
    }
  }
  return m;
}

}  // namespace delam
