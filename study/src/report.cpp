#include "delam/study/report.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <set>

#include "delam/common/atomic_output.hpp"
#include "delam/common/error.hpp"
#include "delam/common/input_file.hpp"
#include "delam/common/output_path.hpp"
#include "delam/common/process.hpp"
#include "delam/common/version.hpp"
#include "delam/compare/metric_table.hpp"
#include "delam/properties/reference_values.hpp"
#include "delam/scenario/models.hpp"
#include "delam/study/manifest.hpp"
#include "delam/study/runner.hpp"
#include "html.hpp"

namespace delam::study {
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

/// `j[key]` as text: a string as it is, another value as JSON, "" when absent or null.
std::string str(const json& j, const char* key) {
  if (!j.contains(key) || j[key].is_null()) return "";
  if (j[key].is_string()) return j[key].get<std::string>();
  return j[key].dump();
}

/// A JSON object file of a step's output (metrics.json, scores.json, properties.json), or nullopt
/// when it is missing, unreadable (a directory, a device, over 16 MiB), malformed or not an
/// object: the report then says it is missing instead of failing on its content.
std::optional<json> read_json(const fs::path& p) {
  std::error_code ec;
  if (!fs::exists(p, ec)) return std::nullopt;
  try {
    json j = json::parse(read_input_file(p, "JSON file", kMaxJsonBytes));
    if (!j.is_object()) return std::nullopt;
    return j;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

/// A metric or score value as text: a number to 4 significant digits, "-" for null, a string
/// as it is, anything else as JSON.
std::string number(const json& v, int digits = 4) {
  if (v.is_number()) return fmt::format("{:.{}g}", v.get<double>(), digits);
  if (v.is_null()) return "-";
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

fs::path study_plots_script() {
  if (const char* p = std::getenv("DELAM_STUDY_PLOTS_SCRIPT")) return p;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path beside = exe.parent_path().parent_path() / "share" / "delam" / "study_plots.py";
    if (fs::exists(beside)) return beside;
  }
  return fs::path(DELAM_STUDY_PYTHON_DIR) / "study_plots.py";
}

const char* css = R"(body{font-family:sans-serif;margin:1.5em;max-width:1400px;color:#222}
h1{margin-bottom:0.2em}h2{border-bottom:1px solid #999;margin-top:2em}
table{border-collapse:collapse;margin:0.5em 0}td,th{border:1px solid #bbb;padding:3px 7px;text-align:left;font-size:90%}
th{background:#eee}.pass{color:#070;font-weight:bold}.fail{color:#c00;font-weight:bold}
.failed{background:#fdd;color:#a00}.notreq{color:#777}.note{color:#555;font-size:90%}
img{max-width:100%;border:1px solid #ccc;margin:4px 0}.pair{display:flex;flex-wrap:wrap;gap:8px}
.pair figure{margin:0;flex:1 1 45%}code{background:#f4f4f4;padding:0 3px}
.banner{padding:0.6em 1em;font-size:120%;margin:1em 0}.banner.ok{background:#dfd}.banner.bad{background:#fdd;color:#a00})";

/// One value of properties.json's models.<model> at `path`, formatted (n/a for null: the
/// property is not defined for this model, e.g. no finite work of adhesion; "-" when absent).
std::string property_value(const json& model, const std::vector<std::string>& path, double scale) {
  const json* j = &model;
  for (const std::string& k : path) {
    if (!j->is_object() || !j->contains(k)) return "-";
    j = &(*j)[k];
  }
  if (j->is_null()) return "n/a";
  if (!j->is_number()) return "-";
  return fmt::format("{:.5g}", j->get<double>() * scale);
}

/// The marker delam writes into every report directory: only a directory holding it (or a report
/// of an earlier delam: index.html "written by delam" and img/) is ever replaced.
constexpr const char* kReportMarker = ".delam-report";

/// Is `out` a report directory delam wrote, holding nothing else? (Its index.html, its img/
/// folder of plain files and the marker; anything a user added makes it not delam's alone.)
bool is_delam_report(const fs::path& out) {
  std::error_code ec;
  if (fs::is_symlink(fs::symlink_status(out, ec)) || !fs::is_directory(out, ec)) return false;
  bool marker = fs::is_regular_file(out / kReportMarker, ec);
  if (!marker) {
    // A report of a delam from before the marker: its index.html says who wrote it.
    std::string text;
    try {
      text = read_input_file(out / "index.html", "report page", kMaxJsonBytes * 4);
    } catch (const Error&) {
      return false;
    }
    marker = text.rfind("<!DOCTYPE html>", 0) == 0 &&
             text.find("<tr><th>report</th><td>written by delam ") != std::string::npos;
  }
  if (!marker) return false;
  for (const auto& e : fs::directory_iterator(out, ec)) {
    const std::string name = e.path().filename().string();
    if (name == kReportMarker || name == "index.html") {
      if (!e.is_regular_file() || e.is_symlink()) return false;
    } else if (name == "img" && e.is_directory() && !e.is_symlink()) {
      for (const auto& f : fs::directory_iterator(e.path(), ec))
        if (!f.is_regular_file() || f.is_symlink()) return false;
    } else {
      return false;
    }
  }
  return !ec;
}

}  // namespace

fs::path check_junit_path(std::string_view raw, const fs::path& study_dir,
                          const std::vector<NamedInput>& inputs) {
  std::vector<NamedInput> all = inputs;
  all.push_back({"study directory", study_dir});
  const fs::path p = normalize_output_path(raw, OutputKind::file, all, "--junit");
  // The study directory may not exist yet (validate creates it): the same refusal, resolved.
  std::error_code ec;
  const fs::path rel =
      fs::weakly_canonical(fs::absolute(p, ec), ec)
          .lexically_relative(fs::weakly_canonical(fs::absolute(study_dir, ec), ec));
  if (!rel.empty() && *rel.begin() != "..")
    throw Error(
        fmt::format("--junit = \"{}\": lies inside the study directory {} (refusing to "
                    "write into a directory this command writes and reads)",
                    raw, study_dir.string()));
  return p;
}

void check_report_replaceable(const fs::path& dir) {
  const fs::path out = dir / "report";
  std::error_code ec;
  if (fs::exists(fs::symlink_status(out, ec)) && !is_delam_report(out))
    throw Error(fmt::format(
        "{}: exists and is not (only) a report delam wrote (no {} marker, or other files in it); "
        "refusing to replace it: move it away first",
        out.string(), kReportMarker));
  for (const char* leftover : {"report.new", "report.new.partial"})
    if (fs::exists(fs::symlink_status(dir / leftover, ec)))
      throw Error(
          fmt::format("{}: exists (left by an interrupted `delam report`, or not delam's); "
                      "remove it or move it away first",
                      (dir / leftover).string()));
}

std::string junit_xml(const fs::path& dir) {
  const json m = read_study_manifest(dir / "manifest.json");
  const std::string suite = m["study"].value("name", "study");
  int failures = 0, errors = 0, skipped = 0;
  std::string cases;
  for (const json& c : m["comparisons"]) {
    const std::string verdict = str(c, "verdict").empty() ? "NOT RUN" : str(c, "verdict");
    const bool required = c.value("required", true);
    const json step = c.value("step", json::object());
    const double wall =
        step.contains("wall_s") && step["wall_s"].is_number() ? step["wall_s"].get<double>() : 0.0;
    std::string body;
    std::string failures_text;
    for (const json& f : c.value("failures", json::array()))
      failures_text += f.get<std::string>() + "\n";
    if (verdict == "PASS") {
    } else if (!required) {
      ++skipped;
      body = fmt::format("<skipped message=\"{}\"/>",
                         html::escape(fmt::format("not required ({}); verdict {}",
                                                  str(c, "reason_not_required"), verdict)));
    } else if (verdict == "FAIL") {
      ++failures;
      body = fmt::format("<failure message=\"{}\">{}</failure>",
                         html::escape("required comparison failed: " +
                                      failures_text.substr(0, failures_text.find('\n'))),
                         html::escape(failures_text));
    } else {
      ++errors;
      body =
          fmt::format("<error message=\"{}\"/>", html::escape("not run: " + str(step, "reason")));
    }
    cases += fmt::format(
        "    <testcase classname=\"{}.{}\" name=\"{}\" "
        "time=\"{:.3f}\">{}<system-out>{}</system-out></testcase>\n",
        html::escape(suite), html::escape(str(c, "rule")), html::escape(str(c, "id")), wall, body,
        html::escape(fmt::format("{} vs {}; comparisons/{}/scores.json", c["reference"].dump(),
                                 c["other"].dump(), str(c, "id"))));
  }
  return fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites>\n  <testsuite name=\"{}\" "
      "tests=\"{}\" failures=\"{}\" errors=\"{}\" skipped=\"{}\">\n{}  "
      "</testsuite>\n</testsuites>\n",
      html::escape(suite), m["comparisons"].size(), failures, errors, skipped, cases);
}

// The page's sections, in the order write_report puts them, and their parts.
namespace {

using html::Attrs;
using html::Markup;
using html::td;
using html::text;

/// A comparison's verdict, "NOT RUN" when it has none.
std::string verdict_of(const json& c) {
  const std::string v = str(c, "verdict");
  return v.empty() ? "NOT RUN" : v;
}

/// A step that did not run to completion: its status "failed" or "skipped".
bool failed_or_skipped(const json& step) {
  return step["status"] == "failed" || step["status"] == "skipped";
}

/// The counts the banner gives: comparison verdicts and case states.
struct Tally {
  int pass = 0, fail = 0, not_run = 0, required_not_passed = 0;
  int cases_done = 0, cases_failed = 0;
};

Tally tally(const json& m) {
  Tally t;
  for (const json& c : m["comparisons"]) {
    const std::string v = verdict_of(c);
    t.pass += v == "PASS";
    t.fail += v == "FAIL";
    t.not_run += v != "PASS" && v != "FAIL";
    if (c.value("required", true) && v != "PASS") ++t.required_not_passed;
  }
  for (const json& c : m["cases"]) {
    t.cases_failed += c["status"] == "failed";
    t.cases_done += c["status"] == "complete";
  }
  return t;
}

/// The report's images: each copied into the staged report's img/ folder under a name of its
/// own, and counted for the closing log line.
class ReportImages {
 public:
  explicit ReportImages(fs::path img_dir) : dir_(std::move(img_dir)) {}
  /// <img src="img/NAME" alt="ALT"> of `src` copied to img/NAME, or a note when `src` is missing.
  Markup copy(const fs::path& src, const std::string& name, const std::string& alt) {
    if (!fs::exists(src))
      return html::element("p", {{"class", "note"}},
                           text(fmt::format("({} not found: {})", alt, src.string())));
    fs::copy_file(src, dir_ / name, fs::copy_options::overwrite_existing);
    names_.insert(name);
    return html::image("img/" + name, alt);
  }
  /// An image the study-figure script wrote into img/ itself.
  void add(const std::string& name) { names_.insert(name); }
  const fs::path& dir() const { return dir_; }
  std::size_t count() const { return names_.size(); }

 private:
  fs::path dir_;
  std::set<std::string> names_;
};

/// The page's title lines and the banner: cases complete and failed, comparison verdicts, and
/// whether every required comparison passed (green) or not (red).
Markup banner(const json& m, const Tally& t) {
  const json& study = m["study"];
  const bool ok = t.required_not_passed == 0 && t.cases_failed == 0;
  const std::string verdict =
      t.required_not_passed == 0
          ? "every required comparison passed"
          : fmt::format("{} required comparison(s) did not pass", t.required_not_passed);
  return html::element("h1", "Study " + str(study, "name")) +
         html::element("p", str(study, "description")) + html::newline() +
         html::element("div", {{"class", ok ? "banner ok" : "banner bad"}},
                       text(fmt::format("{} of {} cases complete, {} failed; comparisons: {} "
                                        "PASS, {} FAIL, {} not run; {}",
                                        t.cases_done, m["cases"].size(), t.cases_failed, t.pass,
                                        t.fail, t.not_run, verdict))) +
         html::newline();
}

/// Every step that failed or was skipped, the cases' and the comparisons', first and in red;
/// nothing when there is none.
Markup failures_section(const json& m) {
  html::Table t;
  t.header({"step", "status", "reason", "log"});
  bool any = false;
  const auto add = [&](const std::string& id, const json& step) {
    t.row({td(id), td(str(step, "status")), td(str(step, "reason")),
           td(html::code(str(step, "log")))},
          {{"class", "failed"}});
    any = true;
  };
  for (const json& c : m["cases"])
    for (const json& s : c["steps"])
      if (failed_or_skipped(s)) add(str(s, "id"), s);
  for (const json& c : m["comparisons"])
    if (c.contains("step") && failed_or_skipped(c["step"]))
      add("compare/" + str(c, "id"), c["step"]);
  if (!any) return {};
  return html::element("h2", {{"class", "fail"}}, text("Failures")) + t.markup();
}

/// "CASE / MODEL" of a comparison's reference or other side (`sep` between them).
std::string side(const json& s, const char* sep) { return str(s, "case") + sep + str(s, "model"); }

/// The comparisons summary: one row per comparison, linked to its detail, with its verdict and
/// failed checks.
Markup comparisons_table(const json& m) {
  html::Table t;
  t.header({"comparison", "reference", "other", "required", "verdict", "failed checks"});
  for (const json& c : m["comparisons"]) {
    const std::string id = str(c, "id"), v = verdict_of(c);
    Markup failed_checks;
    for (const json& f : c.value("failures", json::array()))
      failed_checks += text(f.get<std::string>()) + html::void_element("br");
    const Markup required =
        c.value("required", true)
            ? text("required")
            : html::span("notreq", text("not required: " + str(c, "reason_not_required")));
    t.row({td(html::link("#cmp-" + id, text(id))), td(side(c["reference"], " / ")),
           td(side(c["other"], " / ")), td(required), td(v == "PASS" ? "pass" : "fail", text(v)),
           td(failed_checks)});
  }
  return html::element("h2", "Comparisons") + t.markup();
}

/// What the study-figure script said: the figures it wrote ("FILE\tCAPTION") and its notes.
struct StudyPlots {
  std::vector<std::string> figures, notes;
};

/// Runs python/study_plots.py on the study in `dir`, writing its figures into `img_dir`.
/// Throws delam::Error "study figures: ..." with the script's own error line, or the end of its
/// output, when it fails.
StudyPlots run_study_plots(const fs::path& dir, const fs::path& img_dir) {
  const fs::path script = study_plots_script();
  StudyPlots plots;
  std::string output, error_line;
  try {
    ProcessResult r =
        run_process({"/usr/bin/python3", script.string(), (dir / "manifest.json").string(),
                     dir.string(), img_dir.string()},
                    {}, [&](std::string_view line) {
                      output += std::string(line) + "\n";
                      if (line.rfind("figure: ", 0) == 0)
                        plots.figures.emplace_back(line.substr(8));
                      if (line.rfind("note: ", 0) == 0) plots.notes.emplace_back(line.substr(6));
                      if (line.rfind("error: ", 0) == 0) error_line = line.substr(7);
                    });
    if (!r.ok())
      throw Error(
          fmt::format("{} {}: {}", script.string(), r.describe(),
                      error_line.empty()
                          ? one_line(output.substr(output.size() > 300 ? output.size() - 300 : 0))
                          : one_line(error_line)));
  } catch (const Error& e) {
    throw Error(fmt::format("study figures: {}", e.what()));
  }
  return plots;
}

/// The study-level figures (run_study_plots), or a note saying why the study's axes allow none.
Markup study_figures_section(const fs::path& dir, ReportImages& images) {
  const StudyPlots plots = run_study_plots(dir, images.dir());
  Markup notes;
  for (const std::string& n : plots.notes)
    notes += html::element("p", {{"class", "note"}}, text(n)) + html::newline();
  if (plots.figures.empty())
    return html::element("h2", "Study figures") +
           html::element("p", {{"class", "note"}},
                         text("The axes of this study allow no study-level figure (they need a "
                              "boundary axis with open/periodic comparisons, two or more particle "
                              "spacings, or nucleus pairs at two or more tip separations).")) +
           html::newline() + notes;
  Markup h = html::element("h2", "Study figures") + html::newline() + notes;
  for (const std::string& line : plots.figures) {
    const auto tab = line.find('\t');
    const std::string file = line.substr(0, tab),
                      caption = tab == std::string::npos ? "" : line.substr(tab + 1);
    images.add(file);
    h += html::figure(html::image("img/" + file, caption), text(caption)) + html::newline();
  }
  return h;
}

/// The literature reference values (delam::properties::reference_values) beside each model's
/// value, with model / reference and the "far" flag (ratio outside [1/kFarFactor, kFarFactor]);
/// nothing when properties.json has no value a reference covers.
Markup reference_table(const json& props) {
  namespace dp = delam::properties;
  const auto rows = dp::reference_rows(props);
  if (rows.empty()) return {};
  std::vector<std::string> header{"literature reference", "value (range)", "source"};
  for (const auto& c : rows.front().models) header.push_back(c.model + ": model / reference");
  html::Table t(Attrs{{"class", "references"}});
  t.header(header);
  for (const auto& row : rows) {
    std::vector<html::Cell> cells{
        td(std::string(row.reference->property)),
        td(fmt::format("{:.4g} ({:.4g}-{:.4g}) {}", row.scaled.value, row.scaled.low,
                       row.scaled.high, row.reference->unit)),
        td(std::string(row.reference->citation) + "; " + row.scaled.note)};
    for (const auto& c : row.models)
      cells.push_back(c.far ? td("fail", text(c.verdict)) : td(c.verdict));
    t.row(cells);
  }
  // A literal of this program; raw: its apostrophe stays as reports have always written it.
  return t.markup() +
         html::element("p", {{"class", "note"}},
                       html::raw(fmt::format("far: model / reference outside [1/{0}, "
                                             "{0}] (red); within: inside the "
                                             "reference's range.",
                                             dp::kFarFactor))) +
         html::newline();
}

/// One row of the material-property table: its label (markup: entities, sub- and superscripts)
/// and where properties.json's models.<model> holds the value, times `scale` for the unit shown.
struct PropertyRow {
  std::string_view label;
  std::vector<std::string> path;
  double scale;
};

const std::vector<PropertyRow>& property_rows() {
  static const std::vector<PropertyRow> rows{
      {"C11 / C22 / C12 (N/m)", {"elastic", "C11_N_per_m"}, 1},
      {"E2D (N/m)", {"elastic", "E2D_N_per_m"}, 1},
      {"E2D (eV/&Aring;<sup>2</sup>)", {"elastic", "E2D_eV_per_A2"}, 1},
      {"Poisson ratio &nu;<sub>xy</sub>", {"elastic", "poisson_xy"}, 1},
      {"bending rigidity &kappa; (eV)", {"bending", "kappa_eV"}, 1},
      {"&kappa;: small-radius deviation", {"bending", "small_radius_deviation_relative"}, 1},
      {"work of adhesion &Gamma; (J/m<sup>2</sup>)", {"adhesion", "work_of_adhesion_J_per_m2"}, 1},
      {"equilibrium height h<sub>0</sub> (&Aring;)", {"adhesion", "equilibrium_height_A"}, 1},
      {"adhesion range (&Aring;)", {"adhesion", "range_A"}, 1},
      {"height where the work = model A's &Gamma; (&Aring;)",
       {"adhesion", "height_for_model_A_work_A"},
       1},
      {"particle radius r (nm)", {"derived", "particle_radius_A"}, 0.1},
      {"delaminated radius R = r (4 E2D / 3&Gamma;)<sup>1/4</sup> (nm)",
       {"derived", "delaminated_radius_A"},
       0.1},
      {"elastocapillary length (&kappa;/&Gamma;)<sup>1/2</sup> (&Aring;)",
       {"derived", "elastocapillary_length_A"},
       1},
      {"wall time (s)", {"wall_seconds"}, 1},
  };
  return rows;
}

/// One model's cell of a property row: the value (C11 with C22 and C12), and whose sheet the
/// sheet results come from when a model shares another's (e.g. coarse-lammps the native CG's).
Markup property_cell(const json& model, const PropertyRow& r) {
  std::string v = property_value(model, r.path, r.scale);
  if (r.path.back() == "C11_N_per_m")
    v += " / " + property_value(model, {"elastic", "C22_N_per_m"}, 1) + " / " +
         property_value(model, {"elastic", "C12_N_per_m"}, 1);
  Markup cell = text(v);
  const std::string& part = r.path.front();
  if (model.contains("sheet_results_from_model") && part != "adhesion" && part != "derived" &&
      part != "wall_seconds")
    // raw: the apostrophe stays as reports have always written it.
    cell += text(" (" + str(model, "sheet_results_from_model")) + html::raw("'s sheet)");
  return cell;
}

/// The property table of one properties.json: a row per property, a column per model in the
/// registry's order.
Markup property_table(const json& ms) {
  std::vector<std::string> order;
  for (const scenario::ModelInfo& k : scenario::models())
    if (k.in_properties && ms.contains(k.study_name)) order.emplace_back(k.study_name);
  std::vector<std::string> header{"property"};
  header.insert(header.end(), order.begin(), order.end());
  html::Table t;
  t.header(header);
  for (const PropertyRow& r : property_rows()) {
    std::vector<html::Cell> cells{td(html::raw(r.label))};  // a label of this program
    for (const std::string& k : order) cells.push_back(td(property_cell(ms[k], r)));
    t.row(cells);
  }
  return t.markup();
}

/// The material of one properties run: who shares it, its property and reference tables and
/// its figures, or a note when its properties.json is missing or not delam-properties 1.
Markup material(const fs::path& dir, const std::string& out, const std::vector<std::string>& cases,
                ReportImages& images) {
  Markup h = html::element("h3", out) +
             html::element("p", fmt::format("cases: {}", fmt::join(cases, ", "))) + html::newline();
  const auto props = read_json(dir / out / "properties.json");
  if (!props || !props->contains("models") || props->value("format", "") != "delam-properties" ||
      props->value("version", 0) != 1)
    return h +
           html::element("p", {{"class", "fail"}},
                         text(fmt::format("no properties table: {} is missing or not "
                                          "delam-properties version 1 (see the failures above)",
                                          out + "/properties.json"))) +
           html::newline();
  Markup figures;
  for (const char* png : {"elastic.png", "bending.png", "adhesion.png"})
    if (fs::exists(dir / out / png))
      figures += html::figure(images.copy(
          dir / out / png,
          fmt::format("properties-{}-{}", fs::path(out).parent_path().filename().string(), png),
          out + " " + png));
  return h + property_table((*props)["models"]) + reference_table(*props) +
         html::element("div", {{"class", "pair"}}, figures) + html::newline();
}

/// The material-property section: one table per properties run (a distinct material), one
/// column per model, from `delam properties`' properties.json (format delam-properties 1);
/// nothing when no case measures properties.
Markup properties_section(const json& m, const fs::path& dir, ReportImages& images) {
  std::map<std::string, std::vector<std::string>> shared;  // output -> cases
  std::vector<std::string> outputs;
  for (const json& c : m["cases"]) {
    if (!c.contains("properties") || !c["properties"].is_object()) continue;
    const std::string out = str(c["properties"], "output");
    if (!shared.count(out)) outputs.push_back(out);
    shared[out].push_back(str(c, "name"));
  }
  if (outputs.empty()) return {};
  // A literal of this program; raw: its quotes and apostrophe stay as reports have always
  // written them.
  Markup h = html::element("h2", {{"id", "properties"}}, text("Material properties")) +
             html::newline() +
             html::element(
                 "p", {{"class", "note"}},
                 html::raw("delam properties: the same virtual experiments on every model "
                           "(README \"Material properties\"); one run per distinct material "
                           "(sheet.layers, [coarse], the first particle's diameter, and "
                           "[atomistic] when A or B is measured), shared by every case with that "
                           "material. n/a: not defined for the model (e.g. the CG's "
                           "constant-force adhesion has no finite work of adhesion); -: not "
                           "measured.")) +
             html::newline();
  for (const std::string& out : outputs) h += material(dir, out, shared[out], images);
  return h;
}

/// A step's command line, its arguments joined by spaces (one after each).
std::string command_text(const json& argv) {
  std::string cmd;
  for (const json& a : argv) cmd += a.get<std::string>() + " ";
  return cmd;
}

/// A case's heading (its axis settings, scenario and its hash) and its table of steps.
Markup case_heading_and_steps(const json& c) {
  const std::string name = str(c, "name");
  Markup axes;
  for (const json& a : c["axes"])
    axes += html::code(str(a, "key") + " = " + str(a, "value")) + text(" ");
  Markup h = html::element(
                 "h3", {{"id", "case-" + name}, {"class", c["status"] == "failed" ? "fail" : ""}},
                 text(fmt::format("Case {} ({})", name, str(c, "status")))) +
             html::element("p", axes + text(" scenario ") + html::code(str(c, "scenario")) +
                                    text(" sha256 ") +
                                    html::code(str(c, "scenario_sha256").substr(0, 16))) +
             html::newline();
  html::Table t;
  t.header({"step", "status", "wall", "command", "reason"});
  for (const json& s : c["steps"]) {
    const std::string wall = s.contains("wall_s") && s["wall_s"].is_number()
                                 ? fmt::format("{:.1f} s", s["wall_s"].get<double>())
                                 : "-";
    t.row({td(str(s, "id")), td(str(s, "status")), td(wall),
           td(html::code(command_text(s["command"]))), td(str(s, "reason"))},
          {{"class", failed_or_skipped(s) ? "failed" : ""}});
  }
  return h + t.markup();
}

/// One row of metrics.json's scalars the case table shows (compare's metric table), on one line.
Markup case_metrics(const json& metrics) {
  const std::vector<std::string> keys = compare::case_table_keys();
  html::Table t(Attrs{}, html::Table::Layout::compact);
  t.header(keys);
  std::vector<html::Cell> cells;
  for (const std::string& k : keys) {
    json v = metrics.contains(k) ? metrics[k] : json();
    // Older metrics.json files hold z_conformed_A inside a z_conformed object.
    if (v.is_null() && metrics.contains("z_conformed") && metrics["z_conformed"].is_object() &&
        k == "z_conformed_A")
      v = metrics["z_conformed"].value("z_conformed_A", json());
    cells.push_back(td(number(v)));
  }
  t.row(cells);
  return t.markup();
}

/// What one model of a case measured: its metrics and height (and stress trace) maps, a link
/// to the material-property section for "properties", or a note when it was not measured.
Markup case_model(const json& c, const std::string& model, const fs::path& dir,
                  ReportImages& images) {
  const std::string name = str(c, "name");
  if (model == "properties") {
    const std::string out = c.contains("properties") && c["properties"].is_object()
                                ? str(c["properties"], "output")
                                : "";
    return html::element("p", text(name + " / properties: see ") +
                                  html::link("#properties", text("Material properties")) +
                                  text(" (" + out + ")")) +
           html::newline();
  }
  const fs::path mdir = dir / "cases" / name / ("measure-" + model);
  if (!fs::is_directory(mdir))
    return html::element(
               "p", {{"class", "fail"}},
               text(fmt::format("{} / {}: not measured (see the failures above)", name, model))) +
           html::newline();
  Markup h = html::element("h4", name + " / " + model) + html::newline();
  if (auto metrics = read_json(mdir / "metrics.json")) h += case_metrics(*metrics);
  Markup maps = html::figure(images.copy(mdir / "height.png",
                                         fmt::format("case-{}-{}-height.png", name, model),
                                         name + " " + model + " height map"));
  if (fs::exists(mdir / "stress_trace.png"))
    maps += html::figure(images.copy(mdir / "stress_trace.png",
                                     fmt::format("case-{}-{}-stress.png", name, model),
                                     name + " " + model + " stress trace map"));
  return h + html::element("div", {{"class", "pair"}}, maps) + html::newline();
}

/// Every case: its heading, steps and what each of its models measured.
Markup cases_section(const json& m, const fs::path& dir, ReportImages& images) {
  Markup h = html::element("h2", "Cases") + html::newline();
  for (const json& c : m["cases"]) {
    h += case_heading_and_steps(c);
    for (const json& model : c["models"]) h += case_model(c, model.get<std::string>(), dir, images);
  }
  return h;
}

/// A comparison's score table from its scores.json: one row per check of every pair. Rows that
/// are not objects (a corrupt scores.json) are left out.
Markup score_table(const json& scores) {
  html::Table t;
  t.header({"check", "reference", "other", "value", "kind", "tolerance", "result", "note"});
  const json pairs = scores.value("pairs", json::array());
  for (const json& p : pairs.is_array() ? pairs : json::array())
    for (const json& k : p.is_object() && p.contains("checks") && p["checks"].is_array()
                             ? p["checks"]
                             : json::array()) {
      if (!k.is_object()) continue;
      const auto field = [&](const char* key) { return k.contains(key) ? k[key] : json(); };
      const bool pass = field("pass").is_boolean() && field("pass").get<bool>();
      // "scored": false (compare: a wrinkle feature of a sheet that is not attached) is shown
      // as such, not as a PASS; scores.json before that field scored every check.
      const bool scored = !field("scored").is_boolean() || field("scored").get<bool>();
      const html::Cell result = !scored ? td("notreq", text("not scored"))
                                : pass  ? td("pass", text("PASS"))
                                        : td("fail", text("FAIL"));
      t.row({td(str(k, "name")), td(number(field("a"))), td(number(field("b"))),
             td(number(field("value"))), td(str(k, "kind")), td(number(field("tolerance"))), result,
             td(str(k, "note"))});
    }
  return t.markup();
}

/// One comparison in detail: its verdict, the maps on one colour scale, the difference map,
/// the profile overlays (and stress traces) and its score table; or why it did not run.
Markup comparison_detail(const json& c, const fs::path& dir, ReportImages& images) {
  const std::string id = str(c, "id"), v = verdict_of(c);
  const Markup not_required =
      c.value("required", true)
          ? Markup()
          : text(" ") +
                html::span("notreq", text("(not required: " + str(c, "reason_not_required") + ")"));
  Markup h = html::element("h3", {{"id", "cmp-" + id}},
                           text(id + ": ") + html::span(v == "PASS" ? "pass" : "fail", text(v)) +
                               not_required) +
             html::newline();
  const std::string across =
      c.value("across_cases", false)
          ? fmt::format(
                "; the cases differ in {} and both are measured on the reference case's grid",
                str(c, "axis"))
          : "";
  h += html::element("p", text("reference ") + html::code(side(c["reference"], "/")) +
                              text(", other ") + html::code(side(c["other"], "/")) + text(across)) +
       html::newline();
  const fs::path cdir = dir / "comparisons" / id;
  if (!fs::is_directory(cdir))
    return h +
           html::element("p", {{"class", "fail"}},
                         text("not run: " + (c.contains("step") ? str(c["step"], "reason") : ""))) +
           html::newline();
  const auto map = [&](const char* file, const std::string& name, const std::string& alt,
                       const char* caption) {
    return html::figure(images.copy(cdir / file, "cmp-" + id + "-" + name, id + " " + alt),
                        text(caption));
  };
  h += html::element("div", {{"class", "pair"}},
                     map("heights.png", "heights.png", "height maps on one colour scale",
                         "heights, one colour scale") +
                         map("difference.png", "difference.png", "difference map", "difference")) +
       html::newline();
  Markup second = map("profiles.png", "profiles.png", "profile overlays", "profiles");
  if (fs::exists(cdir / "stress_trace.png"))
    second += map("stress_trace.png", "stress.png", "stress trace", "stress trace");
  h += html::element("div", {{"class", "pair"}}, second) + html::newline();
  if (auto scores = read_json(cdir / "scores.json")) h += score_table(*scores);
  return h;
}

/// Every comparison in detail (comparison_detail), each linked from the comparisons table.
Markup comparisons_in_detail(const json& m, const fs::path& dir, ReportImages& images) {
  Markup h = html::element("h2", "Comparisons in detail") + html::newline();
  for (const json& c : m["comparisons"]) h += comparison_detail(c, dir, images);
  return h;
}

/// Provenance: delam, its git revision, LAMMPS and the host; the study file, every input and
/// potential with their sha256; every invocation; and which delam wrote this report.
Markup provenance_section(const json& m) {
  const json& prov = m["provenance"];
  const json& study = m["study"];
  html::Table t(Attrs{}, html::Table::Layout::lines);
  const auto hashed = [](const std::string& path, const std::string& sha) {
    return td(html::code(path) + text(" sha256 ") + html::code(sha));
  };
  for (const char* k : {"delam_version", "git_revision", "lammps_version", "host"})
    t.row({html::th(k), td(html::code(str(prov, k)))});
  t.row({html::th("study file"), hashed(str(study, "file"), str(study, "sha256"))});
  for (const json& in : m["inputs"])
    t.row({html::th("input"), hashed(str(in, "path"), str(in, "sha256"))});
  std::set<std::string> potentials;
  for (const json& c : m["cases"])
    for (const json& s : c["steps"])
      if (s.contains("potentials_sha256"))
        for (auto it = s["potentials_sha256"].begin(); it != s["potentials_sha256"].end(); ++it)
          potentials.insert(it.key() + " " + it.value().get<std::string>());
  for (const std::string& p : potentials) t.row({html::th("potential"), td(html::code(p))});
  for (const json& inv : m["invocations"])
    t.row({html::th("run " + str(inv, "started")),
           td(html::code(command_text(inv["command_line"])) +
              text(fmt::format(" on {} {}", str(inv, "host"),
                               inv.value("resume", false) ? "(resumed)" : "")))});
  // is_delam_report recognises a report of a delam from before the marker by this row.
  t.row(
      {html::th("report"), td(fmt::format("written by delam {} ({})", version(), git_revision()))});
  return html::element("h2", "Provenance") + t.markup();
}

/// Moves the complete staged report (DIR/report.new) into place as DIR/report: the earlier
/// report, checked to be delam's again right here, is moved aside under a name only this
/// process uses, then removed. Returns DIR/report/index.html. Throws delam::Error when the
/// earlier report changed meanwhile or a rename fails (the new report stays in DIR/report.new).
fs::path install_report(const fs::path& dir) {
  const fs::path out = dir / "report";
  const fs::path fresh = out.string() + ".new";
  const fs::path old = dir / fmt::format(".report.replaced-{}", ::getpid());
  std::error_code ec;
  if (fs::exists(fs::symlink_status(out, ec))) {
    if (!is_delam_report(out) || fs::exists(fs::symlink_status(old, ec)))
      throw Error(fmt::format("{}: changed while the report was written; the new report is in {}",
                              out.string(), fresh.string()));
    fs::rename(out, old, ec);
    if (ec)
      throw Error(
          fmt::format("{}: cannot move the earlier report aside: {}; the new report is in {}",
                      out.string(), ec.message(), fresh.string()));
  }
  fs::rename(fresh, out, ec);
  if (ec)
    throw Error(
        fmt::format("{}: cannot move the report into place: {}", out.string(), ec.message()));
  fs::remove_all(old, ec);
  return out / "index.html";
}

}  // namespace

ReportResult write_report(const fs::path& dir, const ReportOptions& o, std::ostream& log) {
  const json m = read_study_manifest(dir / "manifest.json");
  // Everything that could refuse is checked before the work: the JUnit path, and that an
  // existing DIR/report is delam's own (only that is ever replaced, and only once the new one is
  // complete).
  const fs::path junit = o.junit.empty() ? fs::path() : check_junit_path(o.junit.string(), dir);
  check_report_replaceable(dir);
  StagedDirectory staged((dir / "report").string() + ".new", ExistingOutput::refuse);
  const fs::path tmp = staged.path();
  fs::create_directories(tmp / "img");
  ReportImages images(tmp / "img");

  const Tally t = tally(m);
  Markup body = banner(m, t) + failures_section(m) + comparisons_table(m);
  if (o.plots) body += study_figures_section(dir, images);
  body += properties_section(m, dir, images) + cases_section(m, dir, images) +
          comparisons_in_detail(m, dir, images) + provenance_section(m);
  const Markup page = html::document("en", "delam study " + str(m["study"], "name"), css, body);

  write_file_atomically(tmp / "index.html", page.str());
  write_file_atomically(tmp / kReportMarker, "delam-report 1\n");
  const std::string junit_text = junit.empty() ? std::string() : junit_xml(dir);
  staged.commit();
  ReportResult result;
  result.comparisons = static_cast<int>(m["comparisons"].size());
  result.required_not_passed = t.required_not_passed;
  result.index = install_report(dir);
  if (!junit.empty()) write_file_atomically(junit, junit_text);
  log << fmt::format("report: {} ({} images){}\n", fs::absolute(result.index).string(),
                     images.count(),
                     junit.empty() ? "" : fmt::format("; JUnit {}", junit.string()));
  return result;
}

}  // namespace delam::study
