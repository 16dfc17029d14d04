#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include "delam/common/error.hpp"
#include "delam/common/input_file.hpp"
#include "delam/compare/scores.hpp"
#include "delam/scenario/models.hpp"
#include "delam/scenario/scenario.hpp"
#include "delam/scenario/toml_reader.hpp"
#include "delam/study/study.hpp"

namespace delam::study {
namespace fs = std::filesystem;
using scenario::TomlTable;

const Case* Study::find_case(const std::string& n) const {
  for (const Case& c : cases)
    if (c.name == n) return &c;
  return nullptr;
}

namespace {

std::string model_list() { return scenario::study_model_names(); }

/// A TOML value as TOML text (strings quoted), one line.
std::string toml_text(const toml::node& n) {
  std::ostringstream out;
  if (auto s = n.as_string()) {
    std::string q = "\"";
    for (char c : s->get())
      q += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
    return q + "\"";
  }
  if (auto a = n.as_array()) {
    std::string s = "[";
    for (std::size_t i = 0; i < a->size(); ++i) s += (i ? ", " : "") + toml_text(*a->get(i));
    return s + "]";
  }
  if (auto f = n.as_floating_point()) return fmt::format("{}", f->get());
  n.visit([&](const auto& v) { out << v; });
  return one_line(out.str());
}

/// The label of an axis value in case names: a string as it is, otherwise the key's last part
/// followed by the value, e.g. "layers2", "center_nm10_0".
std::string default_label(const std::string& key, const toml::node& v) {
  std::string text;
  if (auto s = v.as_string()) {
    text = s->get();
  } else {
    std::string last =
        key.substr(key.find_last_of('.') == std::string::npos ? 0 : key.find_last_of('.') + 1);
    if (auto b = last.find('['); b != std::string::npos) last = last.substr(0, b);
    text = last + toml_text(v);
  }
  std::string out;
  for (char c : text) {
    if (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.' || c == '_')
      out.push_back(c);
    else if (c == ',' || c == ' ')
      out.push_back('_');
  }
  std::string squeezed;
  for (char c : out)
    if (!(c == '_' && !squeezed.empty() && squeezed.back() == '_')) squeezed.push_back(c);
  return squeezed;
}

struct Segment {
  std::string name;
  std::optional<std::size_t> index;
};

/// "particles[1].center_nm" -> {particles,1}, {center_nm}; empty when malformed.
std::vector<Segment> split_key(const std::string& key) {
  std::vector<Segment> out;
  std::size_t start = 0;
  while (start <= key.size()) {
    std::size_t dot = key.find('.', start);
    if (dot == std::string::npos) dot = key.size();
    std::string part = key.substr(start, dot - start);
    Segment seg;
    if (auto b = part.find('['); b != std::string::npos) {
      if (part.back() != ']') return {};
      const std::string digits = part.substr(b + 1, part.size() - b - 2);
      // At most 9 digits: an index no scenario reaches, and no std::stoul out_of_range.
      if (digits.empty() || digits.size() > 9 ||
          digits.find_first_not_of("0123456789") != std::string::npos)
        return {};
      seg.index = std::stoul(digits);
      part = part.substr(0, b);
    }
    if (part.empty()) return {};
    for (char c : part)
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return {};
    seg.name = part;
    out.push_back(seg);
    start = dot + 1;
    if (dot == key.size()) break;
  }
  return out;
}

/// Set `key` of the scenario table to `value`; returns an error text, empty on success.
std::string set_key(toml::table& root, const std::string& key, const toml::node& value) {
  const std::vector<Segment> segs = split_key(key);
  if (segs.empty())
    return "not a scenario key path (expected e.g. sheet.layers or particles[1].center_nm)";
  toml::table* cur = &root;
  for (std::size_t k = 0; k < segs.size(); ++k) {
    const Segment& s = segs[k];
    const bool last = k + 1 == segs.size();
    if (s.index) {
      toml::array* arr = cur->get_as<toml::array>(s.name);
      if (!arr) return fmt::format("the base scenario has no [[{}]]", s.name);
      if (*s.index >= arr->size())
        return fmt::format("the base scenario has {} [[{}]] (indices 0 to {})", arr->size(), s.name,
                           arr->size() == 0 ? 0 : arr->size() - 1);
      if (last) {
        value.visit([&](const auto& v) { arr->replace(arr->begin() + *s.index, v); });
        return {};
      }
      cur = arr->get_as<toml::table>(*s.index);
      if (!cur) return fmt::format("{}[{}] is not a table", s.name, *s.index);
      continue;
    }
    if (last) {
      value.visit([&](const auto& v) { cur->insert_or_assign(s.name, v); });
      return {};
    }
    toml::node* next = cur->get(s.name);
    if (!next) {
      cur->insert(s.name, toml::table{});
      next = cur->get(s.name);
    }
    cur = next->as_table();
    if (!cur) return fmt::format("{} is not a table in the base scenario", s.name);
  }
  return {};
}

std::string serialize(const toml::table& t, const std::string& header) {
  std::ostringstream out;
  out << header << toml::toml_formatter(t) << "\n";
  return out.str();
}

struct Axis {
  std::string key;
  int line = 0;
  std::vector<const toml::node*> values;
  std::vector<std::string> labels;
  std::string path;  ///< for messages: "axes.sheet.boundary"
  std::string file;
  std::string value_text;
};

/// Collect axes from [axes]: dotted keys may be nested tables (sheet.boundary = [...]) or quoted
/// ("particles[1].center_nm" = [...]); a value is an array of values or {values, labels}.
void collect_axes(const toml::table& t, const std::string& prefix, const std::string& file,
                  const std::string& where, std::vector<Axis>& out) {
  for (auto&& [k, node] : t) {
    const std::string key =
        prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    const std::string path = where + "." + key;
    const int line = static_cast<int>(k.source().begin.line);
    Axis a;
    a.key = key;
    a.line = line;
    a.path = path;
    a.file = file;
    a.value_text = toml_text(node);
    const toml::array* values = nullptr;
    const toml::array* labels = nullptr;
    if (auto sub = node.as_table()) {
      if (!sub->contains("values")) {
        collect_axes(*sub, key, file, where, out);
        continue;
      }
      for (auto&& [sk, sv] : *sub)
        if (sk.str() != "values" && sk.str() != "labels")
          throw InputError(file, static_cast<int>(sk.source().begin.line),
                           path + "." + std::string(sk.str()), toml_text(sv),
                           "unknown key (an axis table has values and labels)");
      values = sub->get_as<toml::array>("values");
      labels = sub->get_as<toml::array>("labels");
      if (!values)
        throw InputError(file, line, path + ".values", a.value_text, "expected an array of values");
      if (sub->contains("labels") && !labels)
        throw InputError(file, line, path + ".labels", a.value_text,
                         "expected an array of strings");
    } else {
      values = node.as_array();
      if (!values)
        throw InputError(file, line, path, a.value_text,
                         "an axis is an array of values (or a table {values, labels})");
    }
    if (values->empty())
      throw InputError(file, line, path, a.value_text, "an axis needs at least one value");
    for (const toml::node& v : *values) a.values.push_back(&v);
    if (labels) {
      if (labels->size() != values->size())
        throw InputError(file, line, path + ".labels", toml_text(*labels),
                         fmt::format("{} labels for {} values", labels->size(), values->size()));
      for (const toml::node& l : *labels) {
        auto s = l.as_string();
        if (!s || s->get().empty())
          throw InputError(file, line, path + ".labels", toml_text(*labels),
                           "labels are non-empty strings");
        a.labels.push_back(default_label("", l));
        if (a.labels.back() != s->get())
          throw InputError(
              file, line, path + ".labels", toml_text(*labels),
              "labels use only letters, digits, '-', '_' and '.' (they name directories)");
      }
    } else {
      for (const toml::node& v : *values) a.labels.push_back(default_label(key, v));
    }
    if (key == "schema" || key == "name")
      throw InputError(file, line, path, a.value_text,
                       "not an axis: the schema is fixed and case names come from the axes");
    std::set<std::string> seen;
    for (const std::string& l : a.labels)
      if (!seen.insert(l).second)
        throw InputError(file, line, path, a.value_text,
                         fmt::format("two values have the label \"{}\" (give labels)", l));
    out.push_back(std::move(a));
  }
}

/// Validate a case's scenario text with the scenario reader; on failure, name the study file,
/// the line of the axis responsible (or of the group) and the reader's reason.
void validate_case(const std::string& text, const std::string& case_name,
                   const std::vector<Axis>& axes, const std::string& file, int group_line,
                   const std::string& what) {
  try {
    (void)scenario::parse_scenario(text, fmt::format("case {}", case_name));
  } catch (const InputError& e) {
    const std::string msg = e.what();
    for (const Axis& a : axes) {
      if (msg.find(": " + a.key + " = ") != std::string::npos ||
          msg.find(" " + a.key + ":") != std::string::npos) {
        const bool unknown = msg.find("unknown key") != std::string::npos;
        throw InputError(file, a.line, a.path, a.value_text,
                         unknown ? fmt::format("not a key of the scenario schema ({})", msg)
                                 : fmt::format("{} {}: {}", what, case_name, msg));
      }
    }
    throw InputError(file, group_line, fmt::format("{} {}: {}", what, case_name, msg));
  }
}

std::string atomistic_model_of(const toml::table& t) {
  if (auto a = t.get_as<toml::table>("atomistic"))
    if (auto m = a->get_as<std::string>("model")) return m->get();
  return "A";
}

/// Flatten [comparison.tolerances] into "table.key=value" (nested or quoted dotted keys).
void collect_tolerances(const toml::table& t, const std::string& prefix, const std::string& file,
                        const std::string& where, std::vector<std::string>& out) {
  for (auto&& [k, node] : t) {
    const std::string key =
        prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (auto sub = node.as_table()) {
      collect_tolerances(*sub, key, file, where, out);
      continue;
    }
    const int line = static_cast<int>(k.source().begin.line);
    std::string value;
    if (auto f = node.as_floating_point())
      value = fmt::format("{}", f->get());
    else if (auto i = node.as_integer())
      value = fmt::format("{}", i->get());
    else if (auto s = node.as_string(); s && s->get() == "inf")
      value = "inf";
    else
      throw InputError(file, line, where + "." + key, toml_text(node),
                       "expected a number or \"inf\"");
    const std::string assignment = key + "=" + value;
    compare::Tolerances probe = compare::default_tolerances();
    try {
      compare::apply_tolerance_override(probe, assignment);
    } catch (const Error& e) {
      throw InputError(file, line, where + "." + key, toml_text(node),
                       fmt::format("not a delam compare tolerance ({})", e.what()));
    }
    out.push_back(assignment);
  }
}

fs::path resolve(const fs::path& dir, const std::string& p) {
  fs::path q(p);
  return q.is_absolute() ? q : fs::absolute(dir / q).lexically_normal();
}

/// The models `delam properties` can measure.
bool is_properties_model(const std::string& m) {
  const scenario::ModelInfo* info = scenario::model_by_study_name(m);
  return info && info->in_properties;
}

/// The scenario inputs the properties of `models` depend on, as TOML text: layers, [coarse] and
/// the first particle's diameter (derived lengths) for every model; [atomistic] without `model`
/// (the protocol is included: conservative) when A or B is measured. Sheet size, boundary,
/// particle positions and nuclei do not enter: `delam properties` builds its own cells.
std::string material_key(const toml::table& t, const std::vector<std::string>& models) {
  toml::table k;
  toml::array ms;
  for (const std::string& m : models) ms.push_back(m);
  k.insert("models", ms);
  std::int64_t layers = 1;
  if (auto sh = t.get_as<toml::table>("sheet"))
    if (auto l = sh->get_as<std::int64_t>("layers")) layers = l->get();
  k.insert("layers", layers);
  if (auto c = t.get_as<toml::table>("coarse")) k.insert("coarse", *c);
  double diameter = 0;
  if (auto ps = t.get_as<toml::array>("particles"))
    if (ps->size() > 0)
      if (auto p0 = ps->get_as<toml::table>(0))
        if (auto d = p0->get("diameter_nm")) diameter = d->value<double>().value_or(0.0);
  if (diameter == 0)
    if (auto f = t.get_as<toml::table>("particle_field"))
      if (auto d = f->get("diameter_nm")) diameter = d->value<double>().value_or(0.0);
  k.insert("particle_diameter_nm", diameter);
  const bool atomistic = std::any_of(models.begin(), models.end(), [](const std::string& m) {
    const scenario::ModelInfo* info = scenario::model_by_study_name(m);
    return info && info->sheet == scenario::ModelSheet::atomistic;
  });
  if (atomistic)
    if (auto a = t.get_as<toml::table>("atomistic")) {
      toml::table at = *a;
      at.erase("model");
      k.insert("atomistic", at);
    }
  std::ostringstream out;
  out << toml::toml_formatter(k);
  return out.str();
}

/// Where a group (or the study's top level) is read from: its TOML table, the raw table under
/// it, its name (empty at the top level), the study file's folder and name, and `where`, the
/// prefix of its keys in messages ("group[1]"; empty at the top level).
struct GroupSource {
  TomlTable& g;
  const toml::table& raw;
  const std::string& group_name;
  const fs::path& dir;
  const std::string& file;
  const std::string& where;
  /// "KEY" at the top level, "WHERE.KEY" in a group.
  std::string key(const std::string& k) const { return where.empty() ? k : where + "." + k; }
};

/// A group's base scenario: the table every case starts from, the file it was read from (empty:
/// inline), and the line of `scenario` in the study file.
struct BaseScenario {
  toml::table table;
  fs::path file;
  int line = 0;
};

/// The group's `scenario`: a path (read and validated by the scenario reader, and recorded in
/// st.inputs) or an inline table. Throws delam::InputError when it is missing or invalid.
BaseScenario read_base_scenario(const GroupSource& src, Study& st) {
  BaseScenario base;
  const toml::node* sc = src.raw.get("scenario");
  if (!sc)
    throw InputError(src.file, src.g.line(),
                     src.key("scenario") + ": required key is missing (a path or an inline table)");
  if (sc->is_string()) {
    base.file = resolve(src.dir, src.g.string("scenario"));
    // The scenario reader's own checks and cap (a directory, a device, > 16 MiB: refused).
    std::string text;
    try {
      text = read_input_file(base.file, "scenario file", kMaxScenarioBytes);
    } catch (const InputError& e) {
      src.g.fail("scenario", fmt::format("the base scenario cannot be read: {}", e.what()));
    }
    try {
      (void)scenario::parse_scenario(text, base.file.string());
      base.table = toml::parse(text, base.file.string());
    } catch (const InputError& e) {
      src.g.fail("scenario", fmt::format("the base scenario is invalid: {}", e.what()));
    } catch (const toml::parse_error& e) {
      src.g.fail("scenario", fmt::format("the base scenario is invalid: {}", e.description()));
    }
    st.inputs.push_back(base.file);
  } else if (sc->is_table()) {
    (void)src.g.table("scenario");
    base.table = *sc->as_table();
  } else {
    src.g.fail("scenario", "expected a path (string) or an inline table");
  }
  base.line = src.g.line("scenario");
  return base;
}

/// The group's `models`: a non-empty array of distinct known model names. Throws
/// delam::InputError otherwise.
std::vector<std::string> read_models(const GroupSource& src) {
  const toml::node* m = src.raw.get("models");
  if (!m) throw InputError(src.file, src.g.line(), src.key("models") + ": required key is missing");
  (void)src.g.has("models");
  auto arr = m->as_array();
  if (!arr || arr->empty())
    src.g.fail("models",
               fmt::format("expected a non-empty array of model names ({})", model_list()));
  std::vector<std::string> models;
  for (const toml::node& e : *arr) {
    auto s = e.as_string();
    if (!s) src.g.fail("models", "expected an array of model names (strings)");
    if (!scenario::model_by_study_name(s->get()))
      src.g.fail("models", fmt::format("unknown model \"{}\" (known: {})", s->get(), model_list()));
    for (const std::string& x : models)
      if (x == s->get()) src.g.fail("models", fmt::format("model \"{}\" listed twice", x));
    models.push_back(s->get());
  }
  return models;
}

/// The group's axes in the order they appear in the file (toml++ keeps keys sorted; cases are
/// named in file order), after refusing a group's unknown keys (the root's own keys are checked
/// by parse_study) and, with combine = "zip", axes of different lengths.
std::vector<Axis> read_axes(const GroupSource& src, bool zip) {
  std::vector<Axis> axes;
  if (auto a = src.g.table("axes")) {
    collect_axes(*src.raw.get_as<toml::table>("axes"), "", src.file, src.key("axes"), axes);
    std::stable_sort(axes.begin(), axes.end(),
                     [](const Axis& x, const Axis& y) { return x.line < y.line; });
  }
  if (!src.where.empty())
    for (auto&& [k, v] : src.raw) {
      const std::string key(k.str());
      if (key != "name" && key != "scenario" && key != "models" && key != "combine" &&
          key != "axes")
        throw InputError(src.file, static_cast<int>(k.source().begin.line), src.key(key),
                         toml_text(v), "unknown key");
    }
  if (zip && !axes.empty())
    for (const Axis& a : axes)
      if (a.values.size() != axes.front().values.size())
        throw InputError(
            src.file, a.line, a.path, a.value_text,
            fmt::format("combine = \"zip\" needs axes of one length ({} has {}, {} has {})",
                        axes.front().key, axes.front().values.size(), a.key, a.values.size()));
  return axes;
}

/// Refuses a group whose cases would take the study past kMaxStudyCases, counted in checked
/// arithmetic before anything is expanded: every case is a complete scenario text validated by
/// the scenario reader, so 10^9 of them would exhaust memory (and 10^6 take minutes) before any
/// refusal.
void check_case_count(const GroupSource& src, const std::vector<Axis>& axes, bool zip,
                      const Study& st) {
  std::uint64_t count = 1;
  if (zip && !axes.empty()) {
    count = axes.front().values.size();
  } else {
    for (const Axis& a : axes) {
      const std::uint64_t n = a.values.size();
      if (n != 0 && count > kMaxStudyCases / n) {
        count = kMaxStudyCases + 1;
        break;
      }
      count *= n;
    }
  }
  if (st.cases.size() + count > kMaxStudyCases)
    throw InputError(src.file, src.g.line(), src.key("axes"),
                     fmt::format("{} case(s)", count > kMaxStudyCases
                                                   ? fmt::format("more than {}", kMaxStudyCases)
                                                   : std::to_string(st.cases.size() + count)),
                     fmt::format("a study expands into at most {} cases (README \"Input "
                                 "limits\"); split it into several studies",
                                 kMaxStudyCases));
}

/// Every combination of the axes' values, as one index into each axis: all of them (cross) or
/// the i-th value of every axis (zip); one empty combination when there are no axes.
std::vector<std::vector<std::size_t>> combinations(const std::vector<Axis>& axes, bool zip) {
  std::vector<std::vector<std::size_t>> combos;
  if (axes.empty()) {
    combos.push_back({});
  } else if (zip) {
    for (std::size_t i = 0; i < axes.front().values.size(); ++i)
      combos.push_back(std::vector<std::size_t>(axes.size(), i));
  } else {
    combos.push_back({});
    for (const Axis& a : axes) {
      std::vector<std::vector<std::size_t>> next;
      for (const auto& c : combos)
        for (std::size_t i = 0; i < a.values.size(); ++i) {
          auto d = c;
          d.push_back(i);
          next.push_back(d);
        }
      combos = std::move(next);
    }
  }
  return combos;
}

/// Refuses a case name that is empty or starts with '.': it names a directory below DIR/cases
/// ("." or ".." would be the study itself or above it, a leading '.' a hidden file). The
/// message names what gave the dot: the group name, the study name or an axis value's label.
void check_case_name(const GroupSource& src, const std::string& name, const std::vector<Axis>& axes,
                     const std::vector<std::size_t>& combo, const Study& st) {
  if (!name.empty() && name.front() != '.') return;
  std::size_t k = 0;
  while (k < axes.size() && axes[k].labels[combo[k]].rfind(".", 0) != 0) ++k;
  if (!src.group_name.empty() && src.group_name.front() == '.')
    throw InputError(src.file, src.g.line(), src.where + ".name", src.group_name,
                     "a group name starts every case name, which names a directory: it may "
                     "not start with '.'");
  if (k == axes.size())
    throw InputError(src.file, 0, "name", st.name,
                     "the study name names its only case's directory: it may not start with "
                     "'.'");
  const Axis& a = axes[k];
  throw InputError(src.file, a.line, a.path, a.value_text,
                   fmt::format("the case name \"{}\" would start with '.' (it names a directory "
                               "below cases/; \"..\" is the study's parent): give this value "
                               "a label",
                               name));
}

/// With "properties" among the case's models: which models delam properties measures for it
/// ([properties] models, else its own models that it can measure), its material key, and the
/// earlier case with that material whose properties run it shares. Throws delam::InputError
/// when it measures none.
void plan_properties(const GroupSource& src, const toml::table& t, Case& c, const Study& st) {
  if (std::find(c.models.begin(), c.models.end(), "properties") == c.models.end()) return;
  if (!st.properties.models.empty()) {
    c.properties_models = st.properties.models;
  } else {
    for (const std::string& m : c.models)
      if (is_properties_model(m)) c.properties_models.push_back(m);
  }
  if (c.properties_models.empty())
    src.g.fail("models",
               "the case runs no model that delam properties measures (coarse, coarse-lammps, A, "
               "B): list one, or give [properties] models = [...]");
  c.material_key = material_key(t, c.properties_models);
  for (const Case& o : st.cases)
    if (o.material_key == c.material_key && o.properties_run_by.empty()) {
      c.properties_run_by = o.name;
      break;
    }
}

/// Each model's scenario text of the case: the case's own, or, for an atomistic model whose
/// letter (A, B) the case's atomistic.model differs from, a variant with that letter (checked by
/// the scenario reader; delam::InputError when the model cannot run the case).
void plan_model_scenarios(const GroupSource& src, const toml::table& t, const std::string& header,
                          Case& c) {
  for (const std::string& m : c.models) {
    const scenario::ModelInfo* info = scenario::model_by_study_name(m);
    if (info->atomistic_letter.empty() || atomistic_model_of(t) == info->atomistic_letter) {
      c.model_scenarios[m] = c.scenario_text;
      continue;
    }
    toml::table v = t;
    toml::table* a = v.get_as<toml::table>("atomistic");
    if (!a) {
      v.insert("atomistic", toml::table{});
      a = v.get_as<toml::table>("atomistic");
    }
    a->insert_or_assign("model", std::string(info->atomistic_letter));
    const std::string text = serialize(
        v,
        header + fmt::format("# model {}: atomistic.model = \"{}\"\n", m, info->atomistic_letter));
    try {
      (void)scenario::parse_scenario(text, fmt::format("case {} model {}", c.name, m));
    } catch (const InputError& e) {
      src.g.fail("models", fmt::format("model {} cannot run case {}: {}", m, c.name, e.what()));
    }
    c.model_scenarios[m] = text;
  }
}

/// The case of one combination of the axes' values: its name (the group name and the values'
/// labels, joined by '-'; the study name when there are neither), its scenario (the base with
/// every axis key set, checked by the scenario reader), its properties and model scenarios.
/// Throws delam::InputError naming the axis, key or name at fault.
Case expand_case(const GroupSource& src, const BaseScenario& base,
                 const std::vector<std::string>& models, const std::vector<Axis>& axes,
                 const std::vector<std::size_t>& combo, const Study& st) {
  Case c;
  c.group = src.group_name;
  c.models = models;
  c.base_scenario = base.file;
  std::vector<std::string> labels;
  if (!src.group_name.empty()) labels.push_back(src.group_name);
  for (std::size_t k = 0; k < axes.size(); ++k) {
    labels.push_back(axes[k].labels[combo[k]]);
    c.axes.push_back({axes[k].key, axes[k].labels[combo[k]], toml_text(*axes[k].values[combo[k]])});
  }
  if (labels.empty()) labels.push_back(st.name);
  c.name = fmt::format("{}", fmt::join(labels, "-"));
  check_case_name(src, c.name, axes, combo, st);
  toml::table t = base.table;
  for (std::size_t k = 0; k < axes.size(); ++k) {
    const std::string err = set_key(t, axes[k].key, *axes[k].values[combo[k]]);
    if (!err.empty())
      throw InputError(src.file, axes[k].line, axes[k].path, axes[k].value_text,
                       fmt::format("not a key of the base scenario: {}", err));
  }
  t.insert_or_assign("name", c.name);
  if (st.find_case(c.name))
    throw InputError(
        src.file, src.g.line(),
        fmt::format("two cases are named \"{}\" (name the groups or label the axes)", c.name));
  std::string header = fmt::format(
      "# Case \"{}\" of study \"{}\" ({}), written by delam study; base scenario: {}\n", c.name,
      st.name, src.file, base.file.empty() ? std::string("inline") : base.file.string());
  for (const AxisSetting& s : c.axes) header += fmt::format("#   {} = {}\n", s.key, s.value);
  c.scenario_text = serialize(t, header);
  validate_case(c.scenario_text, c.name, axes, src.file, base.line, "case");
  plan_properties(src, t, c, st);
  plan_model_scenarios(src, t, header, c);
  return c;
}

/// Reads one group (or the study's top level: `group_name` and `where` empty) and appends its
/// cases to st.cases: the base scenario, models and axes, expanded into every combination of
/// the axes' values (cross, or zip).
void read_group(TomlTable& g, const toml::table& raw, const std::string& group_name,
                const fs::path& dir, const std::string& file, const std::string& where, Study& st) {
  const GroupSource src{g, raw, group_name, dir, file, where};
  const BaseScenario base = read_base_scenario(src, st);
  const std::vector<std::string> models = read_models(src);
  const bool zip = g.choice("combine", {"cross", "zip"}, 0) == 1;
  const std::vector<Axis> axes = read_axes(src, zip);
  check_case_count(src, axes, zip, st);
  for (const auto& combo : combinations(axes, zip))
    st.cases.push_back(expand_case(src, base, models, axes, combo, st));
}

void read_comparison(TomlTable& t, const toml::table& raw, const fs::path& dir,
                     const std::string& file, Study& st) {
  for (auto&& [k, v] : raw) {
    static const std::set<std::string> allowed = {
        "name",  "models",   "model",  "across",     "values",
        "cases", "required", "reason", "tolerances", "tolerances_file"};
    if (!allowed.count(std::string(k.str())))
      throw InputError(file, static_cast<int>(k.source().begin.line), t.path(k.str()), toml_text(v),
                       "unknown key");
  }
  const std::string rule = t.string("name");
  if (rule.empty() || default_label("", toml::value<std::string>(rule)) != rule)
    t.fail("name", "use only letters, digits, '-', '_' and '.' (it names directories)");
  const bool required = t.boolean("required", true);
  const std::string reason = t.string("reason", "");
  if (!required && reason.empty())
    t.fail("required", "a comparison that is not required says why (reason = \"...\")");
  std::vector<std::string> tol;
  if (auto tt = raw.get_as<toml::table>("tolerances"))
    collect_tolerances(*tt, "", file, t.path("tolerances"), tol);
  fs::path tol_file;
  if (t.has("tolerances_file")) {
    tol_file = resolve(dir, t.string("tolerances_file"));
    try {
      (void)compare::read_tolerances(tol_file);
    } catch (const Error& e) {
      t.fail("tolerances_file", e.what());
    }
    st.inputs.push_back(tol_file);
  }
  std::set<std::string> only;
  if (auto arr = raw.get_as<toml::array>("cases")) {
    for (const toml::node& e : *arr) {
      auto s = e.as_string();
      if (!s) t.fail("cases", "expected an array of case names");
      if (!st.find_case(s->get()))
        t.fail("cases", fmt::format("no case is named \"{}\"", s->get()));
      only.insert(s->get());
    }
  } else if (raw.contains("cases")) {
    t.fail("cases", "expected an array of case names");
  }
  auto model_named = [&](const std::string& key, const toml::node& n) {
    auto s = n.as_string();
    if (!s) t.fail(key, "expected a model name");
    if (!scenario::model_by_study_name(s->get()))
      t.fail(key, fmt::format("unknown model \"{}\" (known: {})", s->get(), model_list()));
    if (!!scenario::model_by_study_name(s->get())->run_id.empty())
      t.fail(key, fmt::format("model \"{}\" writes a property table, not a run: there is nothing "
                              "to compare",
                              s->get()));
    return s->get();
  };
  auto runs = [](const Case& c, const std::string& m) {
    for (const std::string& x : c.models)
      if (x == m) return true;
    return false;
  };
  const std::size_t before = st.comparisons.size();
  Comparison proto;
  proto.rule = rule;
  proto.required = required;
  proto.reason = reason;
  proto.tolerances = tol;
  proto.tolerances_file = tol_file;
  proto.line = t.line();
  if (raw.contains("models")) {
    if (raw.contains("model") || raw.contains("across") || raw.contains("values"))
      t.fail("models",
             "give either models = [reference, other] (within a case) or model, across and values "
             "(between cases)");
    auto arr = raw.get_as<toml::array>("models");
    if (!arr || arr->size() != 2) t.fail("models", "expected [reference model, other model]");
    const std::string a = model_named("models", *arr->get(0)),
                      b = model_named("models", *arr->get(1));
    if (a == b) t.fail("models", "compare two different models (or use across for cases)");
    for (const Case& c : st.cases) {
      if (!only.empty() && !only.count(c.name)) continue;
      if (!runs(c, a) || !runs(c, b)) continue;
      Comparison x = proto;
      x.id = rule + "." + c.name;
      x.reference = {c.name, a};
      x.other = {c.name, b};
      st.comparisons.push_back(x);
    }
    if (st.comparisons.size() == before)
      t.fail("models", fmt::format("no case runs both {} and {}", a, b));
  } else if (raw.contains("across")) {
    const std::string model = raw.contains("model") ? model_named("model", *raw.get("model")) : "";
    if (model.empty())
      throw InputError(file, t.line(),
                       t.path("model") + ": required key is missing (the model both cases run)");
    const std::string axis = t.string("across");
    // `delam compare` measures both cases on the reference case's scenario: cases whose
    // nanoparticles differ (positions, sizes) always fail its checks (a sheet inside the other
    // case's particles), so such a comparison could only ever be NOT RUN.
    if (axis.rfind("particles", 0) == 0)
      t.fail("across",
             "cases that differ in their nanoparticles cannot be compared: `delam compare` "
             "measures both on the reference case's scenario, whose particles the other sheet "
             "lies over (compare each case's models within the case instead)");
    auto vals = raw.get_as<toml::array>("values");
    if (!vals || vals->size() != 2)
      throw InputError(file, t.line("values"), t.path("values"),
                       vals ? toml_text(*vals) : "(missing)",
                       "expected [reference value, other value] of the axis");
    const std::string ref_value = toml_text(*vals->get(0)), other_value = toml_text(*vals->get(1));
    bool axis_seen = false;
    for (const Case& r : st.cases) {
      if (!only.empty() && !only.count(r.name)) continue;
      auto value_of = [&](const Case& c) -> std::optional<std::string> {
        for (const AxisSetting& s : c.axes)
          if (s.key == axis) return s.value;
        return std::nullopt;
      };
      auto rv = value_of(r);
      if (rv) axis_seen = true;
      if (!rv || *rv != ref_value || !runs(r, model)) continue;
      for (const Case& o : st.cases) {
        if (o.group != r.group || &o == &r || !runs(o, model)) continue;
        auto ov = value_of(o);
        if (!ov || *ov != other_value) continue;
        bool same_elsewhere = o.axes.size() == r.axes.size();
        std::vector<std::string> rest;
        for (std::size_t k = 0; same_elsewhere && k < r.axes.size(); ++k) {
          if (r.axes[k].key == axis) continue;
          same_elsewhere = r.axes[k].key == o.axes[k].key && r.axes[k].value == o.axes[k].value;
          rest.push_back(r.axes[k].label);
        }
        if (!same_elsewhere) continue;
        Comparison x = proto;
        x.id = rest.empty() ? (r.group.empty() ? rule : rule + "." + r.group)
                            : rule + "." + (r.group.empty() ? "" : r.group + "-") +
                                  fmt::format("{}", fmt::join(rest, "-"));
        x.reference = {r.name, model};
        x.other = {o.name, model};
        x.across_cases = true;
        x.axis = axis;
        st.comparisons.push_back(x);
      }
    }
    if (!axis_seen) t.fail("across", "no case has this axis");
    if (st.comparisons.size() == before)
      t.fail("values", fmt::format("no pair of cases running {} differs only in {} from {} to {}",
                                   model, axis, ref_value, other_value));
  } else {
    t.fail_table(
        "give models = [reference, other] (within a case) or model, across and values (between "
        "cases)");
  }
  (void)t.has("cases");
}

/// Refuses a top-level key the study file format does not have.
void check_study_keys(const toml::table& root, const std::string& origin) {
  static const std::set<std::string> allowed = {
      "schema", "name",       "description", "size",   "cluster_sized", "run",  "measure",
      "group",  "comparison", "scenario",    "models", "combine",       "axes", "properties"};
  for (auto&& [k, v] : root)
    if (!allowed.count(std::string(k.str())))
      throw InputError(origin, static_cast<int>(k.source().begin.line), std::string(k.str()),
                       toml_text(v), "unknown key");
}

/// The study's own keys: schema (kStudySchema only), name (it names files), description, size
/// and cluster_sized.
void read_study_header(TomlTable& r, Study& st) {
  st.schema = static_cast<int>(r.integer("schema"));
  if (st.schema != kStudySchema)
    r.fail("schema",
           fmt::format("unsupported study schema (this delam reads schema {})", kStudySchema));
  st.name = r.string("name");
  if (st.name.empty() || default_label("", toml::value<std::string>(st.name)) != st.name)
    r.fail("name", "use only letters, digits, '-', '_' and '.' (it names files)");
  st.description = r.string("description", "");
  st.size = std::vector<std::string>{"smoke", "medium",
                                     "paper"}[r.choice("size", {"smoke", "medium", "paper"}, 0)];
  st.cluster_sized = r.boolean("cluster_sized", false);
}

/// [run] (the CG integrator of every run) and [measure] (the grid spacing in A and z_conformed
/// in A of every measure and compare step).
void read_run_and_measure(TomlTable& r, Study& st) {
  if (auto run = r.table("run")) {
    st.run.coarse_integrator = std::vector<std::string>{
        "damped", "fast", "fire"}[run->choice("coarse_integrator", {"damped", "fast", "fire"}, 0)];
    run->finish();
  }
  if (auto m = r.table("measure")) {
    if (m->has("grid_spacing_A")) {
      st.measure.grid_spacing_A = m->number("grid_spacing_A");
      // Below 0.05 A a grid resolves nothing more (the C-C bond is 1.42 A) and a 100 nm sheet
      // would have 4e10 nodes, which every measure step of the study then refuses or runs out
      // of memory on; above 1e4 A (1 um) no sheet has two nodes. `delam measure` refuses both.
      if (!std::isfinite(*st.measure.grid_spacing_A) || *st.measure.grid_spacing_A < 0.05 ||
          *st.measure.grid_spacing_A > 1e4)
        m->fail("grid_spacing_A", "must be a finite spacing from 0.05 to 1e4 A");
    }
    if (m->has("z_conformed_A")) {
      st.measure.z_conformed_A = m->number("z_conformed_A");
      if (!std::isfinite(*st.measure.z_conformed_A))
        m->fail("z_conformed_A", "must be a finite height (A)");
    }
    m->finish();
  }
}

/// [properties] models = [...]: the models delam properties measures for every case that runs
/// "properties" (instead of each case's own).
void read_properties_table(TomlTable& r, const toml::table& root, const std::string& origin,
                           Study& st) {
  auto p = r.table("properties");
  if (!p) return;
  const toml::table& raw = *root.get_as<toml::table>("properties");
  // Unknown keys first: `model = [...]` is a typo, not a missing models.
  for (auto&& [k, v] : raw)
    if (k.str() != "models")
      throw InputError(origin, static_cast<int>(k.source().begin.line), p->path(k.str()),
                       toml_text(v), "unknown key (the table has models)");
  const toml::array* arr = raw.get_as<toml::array>("models");
  if (!arr || arr->empty())
    p->fail("models", "expected a non-empty array of models (coarse, coarse-lammps, A, B)");
  for (const toml::node& e : *arr) {
    auto s = e.as_string();
    if (!s || !is_properties_model(s->get()))
      p->fail("models",
              fmt::format("delam properties measures coarse, coarse-lammps, A and B, not {}",
                          toml_text(e)));
    st.properties.models.push_back(s->get());
  }
}

/// The study's cases: from its [[group]] tables, or from one top-level scenario/models/axes
/// (not both; one of them is required).
void read_cases(TomlTable& r, const toml::table& root, const fs::path& dir,
                const std::string& origin, Study& st) {
  const bool groups = root.contains("group");
  const bool top = root.contains("scenario") || root.contains("models") || root.contains("axes");
  if (groups && top)
    throw InputError(
        origin, r.line("group"),
        "give either [[group]] tables or one top-level scenario/models/axes, not both");
  if (groups) {
    auto arr = root.get_as<toml::array>("group");
    if (!arr) r.fail("group", "expected an array of tables ([[group]])");
    std::vector<TomlTable> gs = r.tables("group");
    for (std::size_t i = 0; i < gs.size(); ++i) {
      const toml::table& raw = *arr->get_as<toml::table>(i);
      const std::string name = gs[i].string("name");
      if (name.empty() || default_label("", toml::value<std::string>(name)) != name)
        gs[i].fail("name", "use only letters, digits, '-', '_' and '.' (it names directories)");
      read_group(gs[i], raw, name, dir, origin, fmt::format("group[{}]", i), st);
    }
  } else if (top) {
    (void)r.has("scenario");
    read_group(r, root, "", dir, origin, "", st);
  } else {
    throw InputError(origin, 0, "scenario: required key is missing (or [[group]] tables)");
  }
}

/// The [[comparison]] tables, after the cases they name; two with one name are refused.
void read_comparisons(TomlTable& r, const toml::table& root, const fs::path& dir,
                      const std::string& origin, Study& st) {
  if (auto arr = root.get_as<toml::array>("comparison")) {
    std::vector<TomlTable> cs = r.tables("comparison");
    std::set<std::string> rules;
    for (std::size_t i = 0; i < cs.size(); ++i) {
      read_comparison(cs[i], *arr->get_as<toml::table>(i), dir, origin, st);
      if (!rules.insert(st.comparisons.back().rule).second)
        cs[i].fail("name", "two comparisons have this name");
    }
  } else if (root.contains("comparison")) {
    r.fail("comparison", "expected an array of tables ([[comparison]])");
  }
}

}  // namespace

Study parse_study(const std::string& text, const std::string& origin, const fs::path& dir) {
  toml::table root;
  try {
    root = toml::parse(text, origin);
  } catch (const toml::parse_error& e) {
    throw InputError(origin, static_cast<int>(e.source().begin.line),
                     fmt::format("TOML syntax error: {}", e.description()));
  }
  TomlTable r(root, origin, "");
  Study st;
  st.file = origin;
  st.text = text;
  check_study_keys(root, origin);
  read_study_header(r, st);
  read_run_and_measure(r, st);
  read_properties_table(r, root, origin, st);
  read_cases(r, root, dir, origin, st);
  read_comparisons(r, root, dir, origin, st);
  return st;
}

Study read_study(const fs::path& file) {
  // A study file is a scenario-sized TOML text: the same cap and checks (directory, FIFO, device).
  const std::string text = read_input_file(file, "study file", kMaxScenarioBytes);
  return parse_study(text, file.string(), fs::absolute(file).parent_path());
}

fs::path default_validation_study() {
  if (const char* d = std::getenv("DELAM_STUDIES_DIR"))
    return fs::path(d) / "smoke-validation.toml";
  return fs::path(DELAM_STUDIES_DIR) / "smoke-validation.toml";
}

}  // namespace delam::study
