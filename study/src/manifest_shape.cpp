// The shape of a study manifest, checked once when it is read: every reader (report, status,
// --resume, JUnit) may then index it without meeting a raw nlohmann exception, and every path it
// names (case names and comparison ids are directories below DIR/cases and DIR/comparisons; a
// properties output; a step's log and output) stays inside the study directory.
#include <fmt/format.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "delam/common/confined_path.hpp"
#include "delam/common/error.hpp"
#include "delam/study/manifest.hpp"

namespace delam::study {
using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

std::string shown(const json& v) { return one_line(v.dump()).substr(0, 80); }

struct ShapeChecker {
  const fs::path& file;
  fs::path root;

  [[noreturn]] void fail(const std::string& key, const json& value, const std::string& why) const {
    throw InputError(file.string(), 0, key, shown(value), why);
  }
  const json& object(const json& parent, const std::string& key, const std::string& where) const {
    if (!parent.contains(key))
      throw InputError(file.string(), 0, where + key, "(missing)",
                       "required key of a study manifest");
    if (!parent[key].is_object()) fail(where + key, parent[key], "expected a JSON object");
    return parent[key];
  }
  const json& array(const json& parent, const std::string& key, const std::string& where) const {
    if (!parent.contains(key))
      throw InputError(file.string(), 0, where + key, "(missing)",
                       "required key of a study manifest");
    if (!parent[key].is_array()) fail(where + key, parent[key], "expected a JSON array");
    return parent[key];
  }
  std::string string(const json& parent, const std::string& key, const std::string& where,
                     bool required = true) const {
    if (!parent.contains(key) || parent[key].is_null()) {
      if (!required) return "";
      throw InputError(file.string(), 0, where + key, "(missing)",
                       "required key of a study manifest");
    }
    if (!parent[key].is_string()) fail(where + key, parent[key], "expected a string");
    return parent[key].get<std::string>();
  }
  /// A name that becomes one directory level below DIR/<below>.
  void confined_name(const std::string& key, const std::string& name,
                     const std::string& below) const {
    if (name.empty() || name == "." || name == ".." || name.find('/') != std::string::npos)
      throw InputError(file.string(), 0, key, name,
                       fmt::format("names no directory below {}/ (one path component, not \".\" "
                                   "or \"..\")",
                                   below));
    (void)confined_path(root, "study directory", file, key, below + "/" + name);
  }
  void step(const json& s, const std::string& where) const {
    if (!s.is_object()) fail(where, s, "expected a JSON object (a step)");
    string(s, "id", where + ".");
    string(s, "status", where + ".");
    for (const char* k : {"log", "output", "cwd"}) {
      const std::string p = string(s, k, where + ".", false);
      if (!p.empty()) (void)confined_path(root, "study directory", file, where + "." + k, p);
    }
    if (s.contains("potentials_sha256")) {
      const json& pot = s["potentials_sha256"];
      if (!pot.is_object())
        fail(where + ".potentials_sha256", pot, "expected an object of strings");
      for (const auto& [name, hash] : pot.items())
        if (!hash.is_string())
          fail(where + ".potentials_sha256." + name, hash, "expected a string");
    }
    if (s.contains("command")) {
      if (!s["command"].is_array())
        fail(where + ".command", s["command"], "expected an array of strings");
      for (const json& a : s["command"])
        if (!a.is_string()) fail(where + ".command", a, "expected an array of strings");
    }
  }
};

}  // namespace

void check_study_manifest_shape(const fs::path& file, const json& m) {
  const ShapeChecker c{file, file.parent_path().empty() ? fs::path(".") : file.parent_path()};
  const json& study = c.object(m, "study", "");
  c.string(study, "name", "study.", false);
  const json& cases = c.array(m, "cases", "");
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string where = fmt::format("cases[{}]", i);
    const json& k = cases[i];
    if (!k.is_object()) c.fail(where, k, "expected a JSON object (a case)");
    c.confined_name(where + ".name", c.string(k, "name", where + "."), "cases");
    c.string(k, "status", where + ".");
    if (const std::string scenario = c.string(k, "scenario", where + ".", false); !scenario.empty())
      (void)confined_path(c.root, "study directory", file, where + ".scenario", scenario);
    const json& steps = c.array(k, "steps", where + ".");
    for (std::size_t j = 0; j < steps.size(); ++j)
      c.step(steps[j], fmt::format("{}.steps[{}]", where, j));
    if (k.contains("models")) {
      const json& models = c.array(k, "models", where + ".");
      for (const json& mo : models)
        if (!mo.is_string()) c.fail(where + ".models", mo, "expected an array of model names");
    }
    if (k.contains("axes")) {
      for (const json& a : c.array(k, "axes", where + "."))
        if (!a.is_object()) c.fail(where + ".axes", a, "expected an array of objects");
    }
    if (k.contains("properties") && !k["properties"].is_null()) {
      const json& p = c.object(k, "properties", where + ".");
      (void)confined_path(c.root, "study directory", file, where + ".properties.output",
                          c.string(p, "output", where + ".properties."));
    }
  }
  const json& comparisons = c.array(m, "comparisons", "");
  for (std::size_t i = 0; i < comparisons.size(); ++i) {
    const std::string where = fmt::format("comparisons[{}]", i);
    const json& k = comparisons[i];
    if (!k.is_object()) c.fail(where, k, "expected a JSON object (a comparison)");
    c.confined_name(where + ".id", c.string(k, "id", where + "."), "comparisons");
    for (const char* side : {"reference", "other"}) {
      const json& r = c.object(k, side, where + ".");
      c.string(r, "case", where + "." + side + ".");
      c.string(r, "model", where + "." + side + ".");
    }
    c.string(k, "verdict", where + ".", false);
    for (const char* flag : {"required", "across_cases"})
      if (k.contains(flag) && !k[flag].is_boolean())
        c.fail(where + "." + flag, k[flag], "expected true or false");
    if (k.contains("failures"))
      for (const json& f : c.array(k, "failures", where + "."))
        if (!f.is_string()) c.fail(where + ".failures", f, "expected an array of strings");
    if (k.contains("step")) c.step(k["step"], where + ".step");
  }
  if (m.contains("inputs"))
    for (const json& in : c.array(m, "inputs", ""))
      if (!in.is_object() || !in.contains("path") || !in["path"].is_string())
        c.fail("inputs", in, "expected an array of {\"path\", \"sha256\"} objects");
  if (m.contains("invocations"))
    for (const json& inv : c.array(m, "invocations", ""))
      if (!inv.is_object() ||
          (inv.contains("command_line") &&
           (!inv["command_line"].is_array() ||
            !std::all_of(inv["command_line"].begin(), inv["command_line"].end(),
                         [](const json& a) { return a.is_string(); }))) ||
          (inv.contains("resume") && !inv["resume"].is_boolean()))
        c.fail("invocations", inv,
               "expected an array of objects (command_line: strings, resume: true or false)");
  if (m.contains("provenance")) c.object(m, "provenance", "");
}

}  // namespace delam::study
