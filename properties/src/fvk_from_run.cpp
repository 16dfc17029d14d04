// `delam fvk --from-run` (paper Appendix D on a coarse run): the run's stress slices through its
// wrinkle tip, fitted as the FvK wrinkle's are. It joins delam::compare (load and rasterize a
// run) with delam::fvk (the slices' power-law fits, the decay outputs), which do not include
// each other; the properties layer sits above both.
#include "delam/properties/fvk_from_run.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "delam/common/atomic_output.hpp"
#include "delam/common/error.hpp"
#include "delam/common/version.hpp"
#include "delam/compare/report.hpp"

namespace fs = std::filesystem;

namespace delam::properties {
namespace {

// The coarse run's stress slices through its wrinkle tip: along the nucleus axis in front of
// the tip and behind it, and across the axis through the tip (to the left of from -> to), every
// `step` A on the sheet's triangulation. Points inside a wrinkle (h > threshold) or off the
// sheet are NaN, as the paper leaves the interiors out.
fvk::DecayReport coarse_decay(const compare::MeasuredRun& r, double step_A, int* nucleus_out,
                              std::string* tip_note) {
  const auto& s = r.run.scenario;
  if (s.nuclei.empty())
    throw Error(fmt::format("{}: --from-run needs a scenario with a wrinkle nucleus (it has none)",
                            r.run.sheet.source));
  if (!r.m.field.has_stress)
    throw Error(fmt::format("{}: the run has no per-atom stress", r.run.sheet.source));
  const int nk = 0;
  const auto& n = s.nuclei[nk];
  double ux = n.to_nm.x - n.from_nm.x, uy = n.to_nm.y - n.from_nm.y;
  const double len = std::hypot(ux, uy);
  ux /= len;
  uy /= len;
  double tx = n.to_A().x, ty = n.to_A().y;
  const auto& w = r.m.wrinkles;
  if (static_cast<std::size_t>(nk) < w.nuclei.size() && w.nuclei[nk].grown) {
    tx = w.nuclei[nk].tip_x_A;
    ty = w.nuclei[nk].tip_y_A;
    *tip_note = "the measured tip of the wrinkle grown beyond the nucleus end (delam measure)";
  } else {
    *tip_note = "the nucleus end (no wrinkle grew beyond it)";
  }
  const double threshold = w.threshold_A;
  auto sample = [&](const std::string& name, double dx, double dy) {
    fvk::Slice sl{name, {}, {}};
    for (int k = 1;; ++k) {
      const double d = k * step_A;
      double h = 0, t = 0;
      if (!r.m.field.at(tx + d * dx, ty + d * dy, h, &t)) break;
      sl.r_nm.push_back(d / 10);
      sl.trace_GPa.push_back(h > threshold ? std::nan("") : t);
    }
    return sl;
  };
  fvk::DecayReport rep;
  rep.source = "coarse";
  rep.title = fmt::format("coarse-grained run {} ({}), nucleus {}", r.run.sheet.label, s.name, nk);
  rep.slices = {sample("along_front", ux, uy), sample("along_behind", -ux, -uy),
                sample("across", -uy, ux)};
  rep.tip_x_nm = tx / 10;
  rep.tip_y_nm = ty / 10;
  rep.axis_x = ux;
  rep.axis_y = uy;
  const auto& g = r.m.field.grid;
  for (int i = 0; i < g.nx; ++i) rep.map.x_nm.push_back(g.x(i) / 10);
  for (int j = 0; j < g.ny; ++j) rep.map.y_nm.push_back(g.y(j) / 10);
  rep.map.trace_GPa.resize(g.size());
  for (std::size_t k = 0; k < g.size(); ++k)
    rep.map.trace_GPa[k] = r.m.field.h[k] > threshold ? std::nan("") : r.m.field.trace_GPa[k];
  *nucleus_out = nk;
  return rep;
}

}  // namespace

void fvk_from_run(const FvkFromRun& a, std::ostream& out) {
  const auto t0 = std::chrono::steady_clock::now();
  fvk::validate_parameters(a.parameters);  // before the (slow) measurement
  StagedDirectory staged(a.output, ExistingOutput::refuse);
  compare::MeasureOptions mo;
  mo.plots = false;
  mo.quiet = a.parameters.quiet;
  const compare::MeasuredRun r =
      compare::measure_run(a.run.string(), mo, nullptr, a.parameters.quiet ? nullptr : &std::cerr);
  int nucleus = 0;
  std::string tip_note;
  fvk::DecayReport rep = coarse_decay(r, a.slice_step_A, &nucleus, &tip_note);
  rep.fits = fvk::fit_slices(rep.slices, a.parameters.ranges);
  fvk::write_decay_outputs(rep, staged.path(), a.parameters.plots);

  // The FvK wrinkle's exponents over the same ranges, side by side.
  fvk::FvkParameters fp = a.parameters;
  fp.convergence = false;
  const fs::path fvk_dir = staged.path() / "fvk";
  std::ostringstream fvk_log;
  fp.quiet = true;
  fvk::run_fvk(fp, fvk_dir, fvk_log);

  nlohmann::json s;
  s["format"] = "delam-fvk-from-run";
  s["format_version"] = fvk::kDecayFormatVersion;
  s["delam_version"] = std::string(version());
  s["run"] = fs::absolute(a.run).string();
  s["scenario"] = r.run.scenario.name;
  s["nucleus"] = nucleus;
  s["tip_nm"] = {rep.tip_x_nm, rep.tip_y_nm};
  s["tip"] = tip_note;
  s["front_direction"] = {rep.axis_x, rep.axis_y};
  s["sheet_size_nm"] = {r.run.scenario.sheet.size_nm.x, r.run.scenario.sheet.size_nm.y};
  s["slice_step_nm"] = a.slice_step_A / 10;
  s["slices"] = {{"along_front", "from the tip along the nucleus direction (from -> to)"},
                 {"along_behind", "from the tip back along the wrinkle (interior points masked)"},
                 {"across", "through the tip, perpendicular, to the left of from -> to"}};
  s["masked"] = "points with h > 2 A (wrinkle interiors) or off the sheet";
  s["coarse_decay"] = nlohmann::json::parse(fvk::fits_json(rep.fits, rep.slices));
  const nlohmann::json fvk_summary = nlohmann::json::parse(std::ifstream(fvk_dir / "summary.json"));
  s["fvk_decay_same_ranges"] = fvk_summary["decay"];
  s["fvk_parameters"] = fvk_summary["parameters"];
  s["wall_time_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  write_file_atomically(staged.path() / "summary.json", s.dump(2) + "\n");
  staged.commit();
  for (std::size_t k = 0; k < rep.fits.size(); ++k) {
    const auto& f = rep.fits[k];
    const auto& g = fvk_summary["decay"][rep.slices[k].name];
    out << fmt::format(
        "fvk --from-run: {}: coarse {} | FvK {} over [{}, {}] nm\n", rep.slices[k].name,
        f.valid ? fmt::format("r^-{:.3f} +- {:.3f}", f.exponent, f.stderr_exponent)
                : "no fit (" + f.reason + ")",
        g.value("valid", false) ? fmt::format("r^-{:.3f}", g["exponent"].get<double>()) : "-",
        f.r_min_nm, f.r_max_nm);
  }
  out << fmt::format("fvk --from-run: wrote {}\n", a.output.string());
}

}  // namespace delam::properties
