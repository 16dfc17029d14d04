#include "delam/study/report.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <fstream>
#include <set>

#include "delam/common/atomic_output.hpp"
#include "delam/common/error.hpp"
#include "delam/common/process.hpp"
#include "delam/common/version.hpp"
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

std::optional<json> read_json(const fs::path& p) {
  std::ifstream in(p);
  if (!in) return std::nullopt;
  try {
    return json::parse(in);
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

}  // namespace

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
  // The report directory is delam's own output: an earlier report is replaced as a whole.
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
    std::vector<std::string> made;
    std::string output;
    try {
      ProcessResult r =
          run_process({"/usr/bin/python3", script.string(), (dir / "manifest.json").string(),
                       dir.string(), (tmp / "img").string()},
                      {}, [&](std::string_view line) {
                        output += std::string(line) + "\n";
                        if (line.rfind("figure: ", 0) == 0) made.emplace_back(line.substr(8));
                      });
      if (!r.ok())
        throw Error(fmt::format("{} {}: {}", script.string(), r.describe(), one_line(output)));
    } catch (const Error& e) {
      throw Error(fmt::format("study figures: {}", e.what()));
    }
    if (!made.empty()) {
      h += "<h2>Study figures</h2>\n";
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
           "figure (they need a boundary axis with open/periodic comparisons, or layers and "
           "spacing axes).</p>\n";
    }
  }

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
      const fs::path mdir = dir / "cases" / name / ("measure-" + model);
      if (!fs::is_directory(mdir)) {
        h += fmt::format("<p class=\"fail\">{} / {}: not measured (see the failures above)</p>\n",
                         esc(name), esc(model));
        continue;
      }
      h += fmt::format("<h4>{} / {}</h4>\n", esc(name), esc(model));
      if (auto metrics = read_json(mdir / "metrics.json")) {
        h += "<table><tr>";
        for (const char* k : {"z_conformed_A", "delaminated_fraction", "max_height_A",
                              "center_height_A", "mean_ridges_per_particle"})
          h += fmt::format("<th>{}</th>", k);
        h += "</tr><tr>";
        for (const char* k : {"z_conformed_A", "delaminated_fraction", "max_height_A",
                              "center_height_A", "mean_ridges_per_particle"}) {
          json v = metrics->contains(k) ? (*metrics)[k] : json();
          if (v.is_null() && metrics->contains("z_conformed") && std::string(k) == "z_conformed_A")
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
      for (const json& p : (*scores)["pairs"])
        for (const json& k : p["checks"])
          h += fmt::format(
              "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td "
              "class=\"{}\">{}</td><td>{}</td></tr>\n",
              esc(str(k, "name")), number(k["a"]), number(k["b"]), number(k["value"]),
              esc(str(k, "kind")), number(k["tolerance"]), k.value("pass", false) ? "pass" : "fail",
              k.value("pass", false) ? "PASS" : "FAIL", esc(str(k, "note")));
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
  staged.commit();
  const fs::path old = dir / "report.old";
  fs::remove_all(old, ec);
  if (fs::exists(out)) fs::rename(out, old, ec);
  fs::rename(out.string() + ".new", out, ec);
  if (ec)
    throw Error(
        fmt::format("{}: cannot move the report into place: {}", out.string(), ec.message()));
  fs::remove_all(old, ec);
  result.index = out / "index.html";
  if (!o.junit.empty()) write_file_atomically(o.junit, junit_xml(dir));
  log << fmt::format("report: {} ({} images){}\n", fs::absolute(result.index).string(),
                     images.size(),
                     o.junit.empty() ? "" : fmt::format("; JUnit {}", o.junit.string()));
  return result;
}

}  // namespace delam::study
