#include "delam/study/report.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <functional>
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

namespace delam::study {
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

std::string esc(std::string_view s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out.push_back(c);
    }
  }
  return out;
}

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

std::string number(const json& v, int digits = 4) {
  if (v.is_number()) return fmt::format("{:.{}g}", v.get<double>(), digits);
  if (v.is_null()) return "-";
  if (v.is_string()) return esc(v.get<std::string>());
  return esc(v.dump());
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

/// The literature reference values (delam::properties::reference_values) beside each model's
/// value, with model / reference and the "far" flag (ratio outside [1/kFarFactor, kFarFactor]).
std::string reference_table_html(const json& props) {
  namespace dp = delam::properties;
  const auto rows = dp::reference_rows(props);
  if (rows.empty()) return "";
  std::string h = fmt::format(
      "<table class=\"references\"><tr><th>literature reference</th><th>value (range)</th>"
      "<th>source</th>");
  for (const auto& c : rows.front().models)
    h += fmt::format("<th>{}: model / reference</th>", esc(c.model));
  h += "</tr>\n";
  for (const auto& row : rows) {
    h += fmt::format("<tr><td>{}</td><td>{:.4g} ({:.4g}-{:.4g}) {}</td><td>{}</td>",
                     esc(std::string(row.reference->property)), row.scaled.value, row.scaled.low,
                     row.scaled.high, esc(std::string(row.reference->unit)),
                     esc(std::string(row.reference->citation) + "; " + row.scaled.note));
    for (const auto& c : row.models)
      h += fmt::format("<td{}>{}</td>", c.far ? " class=\"fail\"" : "", esc(c.verdict));
    h += "</tr>\n";
  }
  return h + fmt::format(
                 "</table>\n<p class=\"note\">far: model / reference outside [1/{0}, {0}] "
                 "(red); within: inside the reference's range.</p>\n",
                 dp::kFarFactor);
}

/// The material-property section: one table per properties run (a distinct material), one
/// column per model, from `delam properties`' properties.json (format delam-properties 1).
std::string properties_section(const json& m, const fs::path& dir,
                               const std::function<std::string(const fs::path&, const std::string&,
                                                               const std::string&)>& image) {
  std::map<std::string, std::vector<std::string>> shared;  // output -> cases
  std::vector<std::string> outputs;
  for (const json& c : m["cases"]) {
    if (!c.contains("properties") || !c["properties"].is_object()) continue;
    const std::string out = str(c["properties"], "output");
    if (!shared.count(out)) outputs.push_back(out);
    shared[out].push_back(str(c, "name"));
  }
  if (outputs.empty()) return "";
  struct Row {
    const char* label;
    std::vector<std::string> path;
    double scale;
  };
  static const std::vector<Row> rows{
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
  std::string h =
      "<h2 id=\"properties\">Material properties</h2>\n<p class=\"note\">delam "
      "properties: the same virtual experiments on every model (README \"Material "
      "properties\"); one run per distinct material (sheet.layers, [coarse], the first "
      "particle's diameter, and [atomistic] when A or B is measured), shared by every "
      "case with that material. n/a: not defined for the model (e.g. the CG's "
      "constant-force adhesion has no finite work of adhesion); -: not measured.</p>\n";
  for (const std::string& out : outputs) {
    const auto props = read_json(dir / out / "properties.json");
    h += fmt::format("<h3>{}</h3><p>cases: {}</p>\n", esc(out),
                     esc(fmt::format("{}", fmt::join(shared[out], ", "))));
    if (!props || !props->contains("models") || props->value("format", "") != "delam-properties" ||
        props->value("version", 0) != 1) {
      h += fmt::format(
          "<p class=\"fail\">no properties table: {} is missing or not delam-properties "
          "version 1 (see the failures above)</p>\n",
          esc(out + "/properties.json"));
      continue;
    }
    const json& ms = (*props)["models"];
    std::vector<std::string> order;
    for (const scenario::ModelInfo& k : scenario::models())
      if (k.in_properties && ms.contains(k.study_name)) order.emplace_back(k.study_name);
    h += "<table><tr><th>property</th>";
    for (const std::string& k : order) h += fmt::format("<th>{}</th>", esc(k));
    h += "</tr>\n";
    for (const Row& r : rows) {
      h += fmt::format("<tr><td>{}</td>", r.label);
      for (const std::string& k : order) {
        std::string v = property_value(ms[k], r.path, r.scale);
        if (r.path.back() == "C11_N_per_m")
          v += " / " + property_value(ms[k], {"elastic", "C22_N_per_m"}, 1) + " / " +
               property_value(ms[k], {"elastic", "C12_N_per_m"}, 1);
        if (ms[k].contains("sheet_results_from_model") && r.path.front() != "adhesion" &&
            r.path.front() != "derived" && r.path.front() != "wall_seconds")
          v += " (" + esc(str(ms[k], "sheet_results_from_model")) + "'s sheet)";
        h += fmt::format("<td>{}</td>", v);
      }
      h += "</tr>\n";
    }
    h += "</table>\n" + reference_table_html(*props) + "<div class=\"pair\">";
    for (const char* png : {"elastic.png", "bending.png", "adhesion.png"})
      if (fs::exists(dir / out / png))
        h += "<figure>" +
             image(dir / out / png,
                   fmt::format("properties-{}-{}", fs::path(out).parent_path().filename().string(),
                               png),
                   out + " " + png) +
             "</figure>";
    h += "</div>\n";
  }
  return h;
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
                         esc(fmt::format("not required ({}); verdict {}",
                                         str(c, "reason_not_required"), verdict)));
    } else if (verdict == "FAIL") {
      ++failures;
      body = fmt::format(
          "<failure message=\"{}\">{}</failure>",
          esc("required comparison failed: " + failures_text.substr(0, failures_text.find('\n'))),
          esc(failures_text));
    } else {
      ++errors;
      body = fmt::format("<error message=\"{}\"/>", esc("not run: " + str(step, "reason")));
    }
    cases += fmt::format(
        "    <testcase classname=\"{}.{}\" name=\"{}\" "
        "time=\"{:.3f}\">{}<system-out>{}</system-out></testcase>\n",
        esc(suite), esc(str(c, "rule")), esc(str(c, "id")), wall, body,
        esc(fmt::format("{} vs {}; comparisons/{}/scores.json", c["reference"].dump(),
                        c["other"].dump(), str(c, "id"))));
  }
  return fmt::format(
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites>\n  <testsuite name=\"{}\" "
      "tests=\"{}\" failures=\"{}\" errors=\"{}\" skipped=\"{}\">\n{}  "
      "</testsuite>\n</testsuites>\n",
      esc(suite), m["comparisons"].size(), failures, errors, skipped, cases);
}

ReportResult write_report(const fs::path& dir, const ReportOptions& o, std::ostream& log) {
  const json m = read_study_manifest(dir / "manifest.json");
  const fs::path out = dir / "report";
  std::error_code ec;
  // Everything that could refuse is checked before the work: the JUnit path, and that an
  // existing DIR/report is delam's own (only that is ever replaced, and only once the new one is
  // complete).
  const fs::path junit = o.junit.empty() ? fs::path() : check_junit_path(o.junit.string(), dir);
  check_report_replaceable(dir);
  StagedDirectory staged(out.string() + ".new", ExistingOutput::refuse);
  const fs::path tmp = staged.path();
  fs::create_directories(tmp / "img");
  std::set<std::string> images;
  auto image = [&](const fs::path& src, const std::string& name,
                   const std::string& alt) -> std::string {
    if (!fs::exists(src))
      return fmt::format("<p class=\"note\">({} not found: {})</p>", esc(alt), esc(src.string()));
    fs::copy_file(src, tmp / "img" / name, fs::copy_options::overwrite_existing);
    images.insert(name);
    return fmt::format("<img src=\"img/{}\" alt=\"{}\">", esc(name), esc(alt));
  };

  ReportResult result;
  std::string h;
  const json& study = m["study"];
  const json& prov = m["provenance"];
  h += fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>delam study "
      "{}</title><style>{}</style></head><body>\n",
      esc(str(study, "name")), css);
  h += fmt::format("<h1>Study {}</h1><p>{}</p>\n", esc(str(study, "name")),
                   esc(str(study, "description")));

  int pass = 0, fail = 0, notrun = 0, req_bad = 0;
  for (const json& c : m["comparisons"]) {
    const std::string v = str(c, "verdict");
    pass += v == "PASS";
    fail += v == "FAIL";
    notrun += v != "PASS" && v != "FAIL";
    if (c.value("required", true) && v != "PASS") ++req_bad;
  }
  int cases_failed = 0, cases_done = 0;
  for (const json& c : m["cases"]) {
    cases_failed += c["status"] == "failed";
    cases_done += c["status"] == "complete";
  }
  result.comparisons = static_cast<int>(m["comparisons"].size());
  result.required_not_passed = req_bad;
  h += fmt::format(
      "<div class=\"banner {}\">{} of {} cases complete, {} failed; comparisons: {} PASS, {} FAIL, "
      "{} not run; {}</div>\n",
      req_bad == 0 && cases_failed == 0 ? "ok" : "bad", cases_done, m["cases"].size(), cases_failed,
      pass, fail, notrun,
      req_bad == 0 ? "every required comparison passed"
                   : fmt::format("{} required comparison(s) did not pass", req_bad));

  // Failures first, in red.
  std::string failures;
  for (const json& c : m["cases"])
    for (const json& s : c["steps"])
      if (s["status"] == "failed" || s["status"] == "skipped")
        failures += fmt::format(
            "<tr class=\"failed\"><td>{}</td><td>{}</td><td>{}</td><td><code>{}</code></td></tr>\n",
            esc(str(s, "id")), esc(str(s, "status")), esc(str(s, "reason")), esc(str(s, "log")));
  for (const json& c : m["comparisons"])
    if (c.contains("step") && (c["step"]["status"] == "failed" || c["step"]["status"] == "skipped"))
      failures += fmt::format(
          "<tr "
          "class=\"failed\"><td>compare/{}</td><td>{}</td><td>{}</td><td><code>{}</code></td></"
          "tr>\n",
          esc(str(c, "id")), esc(str(c["step"], "status")), esc(str(c["step"], "reason")),
          esc(str(c["step"], "log")));
  if (!failures.empty())
    h += "<h2 "
         "class=\"fail\">Failures</h2><table><tr><th>step</th><th>status</th><th>reason</"
         "th><th>log</th></tr>\n" +
         failures + "</table>\n";

  // Comparisons summary.
  h += "<h2>Comparisons</h2><table><tr><th>comparison</th><th>reference</th><th>other</"
       "th><th>required</th><th>verdict</th><th>failed checks</th></tr>\n";
  for (const json& c : m["comparisons"]) {
    const std::string v = str(c, "verdict").empty() ? "NOT RUN" : str(c, "verdict");
    const bool req = c.value("required", true);
    std::string fl;
    for (const json& f : c.value("failures", json::array()))
      fl += esc(f.get<std::string>()) + "<br>";
    h += fmt::format(
        "<tr><td><a href=\"#cmp-{0}\">{0}</a></td><td>{1}</td><td>{2}</td><td>{3}</td><td "
        "class=\"{4}\">{5}</td><td>{6}</td></tr>\n",
        esc(str(c, "id")), esc(str(c["reference"], "case") + " / " + str(c["reference"], "model")),
        esc(str(c["other"], "case") + " / " + str(c["other"], "model")),
        req ? "required"
            : "<span class=\"notreq\">not required: " + esc(str(c, "reason_not_required")) +
                  "</span>",
        v == "PASS" ? "pass" : "fail", esc(v), fl);
  }
  h += "</table>\n";

  // Study-level figures.
  if (o.plots) {
    const fs::path script = study_plots_script();
    std::vector<std::string> made, notes;
    std::string output, error_line;
    try {
      ProcessResult r =
          run_process({"/usr/bin/python3", script.string(), (dir / "manifest.json").string(),
                       dir.string(), (tmp / "img").string()},
                      {}, [&](std::string_view line) {
                        output += std::string(line) + "\n";
                        if (line.rfind("figure: ", 0) == 0) made.emplace_back(line.substr(8));
                        if (line.rfind("note: ", 0) == 0) notes.emplace_back(line.substr(6));
                        if (line.rfind("error: ", 0) == 0) error_line = line.substr(7);
                      });
      // The script's own one-line "error: ..." when it gave one, else the end of its output.
      if (!r.ok())
        throw Error(
            fmt::format("{} {}: {}", script.string(), r.describe(),
                        error_line.empty()
                            ? one_line(output.substr(output.size() > 300 ? output.size() - 300 : 0))
                            : one_line(error_line)));
    } catch (const Error& e) {
      throw Error(fmt::format("study figures: {}", e.what()));
    }
    std::string notes_html;
    for (const std::string& n : notes)
      notes_html += fmt::format("<p class=\"note\">{}</p>\n", esc(n));
    if (!made.empty()) {
      h += "<h2>Study figures</h2>\n" + notes_html;
      for (const std::string& line : made) {
        const auto tab = line.find('\t');
        const std::string file = line.substr(0, tab),
                          caption = tab == std::string::npos ? "" : line.substr(tab + 1);
        images.insert(file);
        h += fmt::format(
            "<figure><img src=\"img/{}\" alt=\"{}\"><figcaption>{}</figcaption></figure>\n",
            esc(file), esc(caption), esc(caption));
      }
    } else {
      h += "<h2>Study figures</h2><p class=\"note\">The axes of this study allow no study-level "
           "figure (they need a boundary axis with open/periodic comparisons, two or more particle "
           "spacings, or nucleus pairs at two or more tip separations).</p>\n" +
           notes_html;
    }
  }

  h += properties_section(m, dir, image);

  // Cases.
  h += "<h2>Cases</h2>\n";
  for (const json& c : m["cases"]) {
    const std::string name = str(c, "name");
    std::string axes;
    for (const json& a : c["axes"])
      axes += fmt::format("<code>{} = {}</code> ", esc(str(a, "key")), esc(str(a, "value")));
    h += fmt::format(
        "<h3 id=\"case-{0}\" class=\"{2}\">Case {0} ({1})</h3><p>{3} scenario <code>{4}</code> "
        "sha256 <code>{5}</code></p>\n",
        esc(name), esc(str(c, "status")), c["status"] == "failed" ? "fail" : "", axes,
        esc(str(c, "scenario")), esc(str(c, "scenario_sha256").substr(0, 16)));
    h += "<table><tr><th>step</th><th>status</th><th>wall</th><th>command</th><th>reason</th></"
         "tr>\n";
    for (const json& s : c["steps"]) {
      std::string cmd;
      for (const json& a : s["command"]) cmd += a.get<std::string>() + " ";
      h += fmt::format(
          "<tr "
          "class=\"{}\"><td>{}</td><td>{}</td><td>{}</td><td><code>{}</code></td><td>{}</td></"
          "tr>\n",
          s["status"] == "failed" || s["status"] == "skipped" ? "failed" : "", esc(str(s, "id")),
          esc(str(s, "status")),
          s.contains("wall_s") && s["wall_s"].is_number()
              ? fmt::format("{:.1f} s", s["wall_s"].get<double>())
              : "-",
          esc(cmd), esc(str(s, "reason")));
    }
    h += "</table>\n";
    for (const json& mj : c["models"]) {
      const std::string model = mj.get<std::string>();
      if (model == "properties") {
        h += fmt::format(
            "<p>{} / properties: see <a href=\"#properties\">Material properties</a> ({})</p>\n",
            esc(name),
            esc(c.contains("properties") && c["properties"].is_object()
                    ? str(c["properties"], "output")
                    : ""));
        continue;
      }
      const fs::path mdir = dir / "cases" / name / ("measure-" + model);
      if (!fs::is_directory(mdir)) {
        h += fmt::format("<p class=\"fail\">{} / {}: not measured (see the failures above)</p>\n",
                         esc(name), esc(model));
        continue;
      }
      h += fmt::format("<h4>{} / {}</h4>\n", esc(name), esc(model));
      if (auto metrics = read_json(mdir / "metrics.json")) {
        h += "<table><tr>";
        const std::vector<std::string> keys = compare::case_table_keys();  // the metric table's
        for (const std::string& k : keys) h += fmt::format("<th>{}</th>", k);
        h += "</tr><tr>";
        for (const std::string& k : keys) {
          json v = metrics->contains(k) ? (*metrics)[k] : json();
          if (v.is_null() && metrics->contains("z_conformed") &&
              (*metrics)["z_conformed"].is_object() && k == "z_conformed_A")
            v = (*metrics)["z_conformed"].value("z_conformed_A", json());
          h += fmt::format("<td>{}</td>", number(v));
        }
        h += "</tr></table>\n";
      }
      h += "<div class=\"pair\"><figure>" +
           image(mdir / "height.png", fmt::format("case-{}-{}-height.png", name, model),
                 name + " " + model + " height map") +
           "</figure>";
      if (fs::exists(mdir / "stress_trace.png"))
        h += "<figure>" +
             image(mdir / "stress_trace.png", fmt::format("case-{}-{}-stress.png", name, model),
                   name + " " + model + " stress trace map") +
             "</figure>";
      h += "</div>\n";
    }
  }

  // Comparisons in detail.
  h += "<h2>Comparisons in detail</h2>\n";
  for (const json& c : m["comparisons"]) {
    const std::string id = str(c, "id"),
                      v = str(c, "verdict").empty() ? "NOT RUN" : str(c, "verdict");
    const fs::path cdir = dir / "comparisons" / id;
    h += fmt::format("<h3 id=\"cmp-{0}\">{0}: <span class=\"{1}\">{2}</span>{3}</h3>\n", esc(id),
                     v == "PASS" ? "pass" : "fail", esc(v),
                     c.value("required", true)
                         ? ""
                         : " <span class=\"notreq\">(not required: " +
                               esc(str(c, "reason_not_required")) + ")</span>");
    h += fmt::format(
        "<p>reference <code>{}</code>, other <code>{}</code>{}</p>\n",
        esc(str(c["reference"], "case") + "/" + str(c["reference"], "model")),
        esc(str(c["other"], "case") + "/" + str(c["other"], "model")),
        c.value("across_cases", false)
            ? esc(fmt::format(
                  "; the cases differ in {} and both are measured on the reference case's grid",
                  str(c, "axis")))
            : "");
    if (!fs::is_directory(cdir)) {
      h += fmt::format("<p class=\"fail\">not run: {}</p>\n",
                       esc(c.contains("step") ? str(c["step"], "reason") : ""));
      continue;
    }
    h += "<div class=\"pair\"><figure>" +
         image(cdir / "heights.png", "cmp-" + id + "-heights.png",
               id + " height maps on one colour scale") +
         "<figcaption>heights, one colour scale</figcaption></figure><figure>" +
         image(cdir / "difference.png", "cmp-" + id + "-difference.png", id + " difference map") +
         "<figcaption>difference</figcaption></figure></div>\n";
    h += "<div class=\"pair\"><figure>" +
         image(cdir / "profiles.png", "cmp-" + id + "-profiles.png", id + " profile overlays") +
         "<figcaption>profiles</figcaption></figure>";
    if (fs::exists(cdir / "stress_trace.png"))
      h += "<figure>" +
           image(cdir / "stress_trace.png", "cmp-" + id + "-stress.png", id + " stress trace") +
           "<figcaption>stress trace</figcaption></figure>";
    h += "</div>\n";
    if (auto scores = read_json(cdir / "scores.json")) {
      h += "<table><tr><th>check</th><th>reference</th><th>other</th><th>value</th><th>kind</"
           "th><th>tolerance</th><th>result</th><th>note</th></tr>\n";
      const json pairs = scores->value("pairs", json::array());
      for (const json& p : pairs.is_array() ? pairs : json::array())
        for (const json& k : p.is_object() && p.contains("checks") && p["checks"].is_array()
                                 ? p["checks"]
                                 : json::array()) {
          if (!k.is_object()) continue;  // a corrupt scores.json: its rows are left out
          const auto field = [&](const char* key) { return k.contains(key) ? k[key] : json(); };
          const bool pass = field("pass").is_boolean() && field("pass").get<bool>();
          h += fmt::format(
              "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td "
              "class=\"{}\">{}</td><td>{}</td></tr>\n",
              esc(str(k, "name")), number(field("a")), number(field("b")), number(field("value")),
              esc(str(k, "kind")), number(field("tolerance")), pass ? "pass" : "fail",
              pass ? "PASS" : "FAIL", esc(str(k, "note")));
        }
      h += "</table>\n";
    }
  }

  // Provenance.
  h += "<h2>Provenance</h2><table>\n";
  for (const char* k : {"delam_version", "git_revision", "lammps_version", "host"})
    h += fmt::format("<tr><th>{}</th><td><code>{}</code></td></tr>\n", k, esc(str(prov, k)));
  h += fmt::format("<tr><th>study file</th><td><code>{}</code> sha256 <code>{}</code></td></tr>\n",
                   esc(str(study, "file")), esc(str(study, "sha256")));
  for (const json& in : m["inputs"])
    h += fmt::format("<tr><th>input</th><td><code>{}</code> sha256 <code>{}</code></td></tr>\n",
                     esc(str(in, "path")), esc(str(in, "sha256")));
  std::set<std::string> potentials;
  for (const json& c : m["cases"])
    for (const json& s : c["steps"])
      if (s.contains("potentials_sha256"))
        for (auto it = s["potentials_sha256"].begin(); it != s["potentials_sha256"].end(); ++it)
          potentials.insert(it.key() + " " + it.value().get<std::string>());
  for (const std::string& p : potentials)
    h += fmt::format("<tr><th>potential</th><td><code>{}</code></td></tr>\n", esc(p));
  for (const json& inv : m["invocations"]) {
    std::string cmd;
    for (const json& a : inv["command_line"]) cmd += a.get<std::string>() + " ";
    h += fmt::format("<tr><th>run {}</th><td><code>{}</code> on {} {}</td></tr>\n",
                     esc(str(inv, "started")), esc(cmd), esc(str(inv, "host")),
                     inv.value("resume", false) ? "(resumed)" : "");
  }
  h += fmt::format(
      "<tr><th>report</th><td>written by delam {} ({})</td></tr>\n</table>\n</body></html>\n",
      esc(std::string(version())), esc(std::string(git_revision())));

  write_file_atomically(tmp / "index.html", h);
  write_file_atomically(tmp / kReportMarker, "delam-report 1\n");
  const std::string junit_text = junit.empty() ? std::string() : junit_xml(dir);
  staged.commit();
  // The new report is complete (DIR/report.new); only now is the earlier one, checked to be
  // delam's again right here, moved aside under a name only this process uses and removed.
  const fs::path fresh = out.string() + ".new";
  const fs::path old = dir / fmt::format(".report.replaced-{}", ::getpid());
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
  result.index = out / "index.html";
  if (!junit.empty()) write_file_atomically(junit, junit_text);
  log << fmt::format("report: {} ({} images){}\n", fs::absolute(result.index).string(),
                     images.size(), junit.empty() ? "" : fmt::format("; JUnit {}", junit.string()));
  return result;
}

}  // namespace delam::study
