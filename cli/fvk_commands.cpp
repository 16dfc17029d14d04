// `delam fvk` (paper Appendix D): argument parsing, and the coarse-run slices of
// `delam fvk --from-run`, which join delam::compare (load and rasterize a run) with delam::fvk
// (the slices' power-law fits, the decay outputs): neither library includes the other.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.hpp"
#include "delam/common/atomic_output.hpp"
#include "delam/common/error.hpp"
#include "delam/common/version.hpp"
#include "delam/compare/report.hpp"
#include "delam/fvk/study.hpp"
#include "options.hpp"

namespace fs = std::filesystem;

namespace delam::cli {
namespace {

struct FvkArgs {
  fvk::FvkParameters p;
  std::string out, from_run, fit_along, fit_across, equation = "biharmonic";
  bool no_convergence = false, no_plots = false, no_image_correction = false;
  double slice_step_A = 2.5;
};

std::array<double, 2> range_option(const std::string& key, const std::string& text) {
  const std::size_t comma = text.find(',');
  try {
    if (comma != std::string::npos) {
      std::size_t u0 = 0, u1 = 0;
      const double a = std::stod(text.substr(0, comma), &u0);
      const std::string rest = text.substr(comma + 1);
      const double b = std::stod(rest, &u1);
      if (u0 == comma && u1 == rest.size() && a > 0 && b > a) return {a, b};
    }
  } catch (const std::exception&) {
  }
  throw Error(fmt::format("{} = {}: expected MIN,MAX in nm with 0 < MIN < MAX", key, text));
}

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

void run_from_run(const FvkArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  fvk::validate_parameters(a.p);  // before the (slow) measurement
  StagedDirectory staged(a.out, ExistingOutput::refuse);
  compare::MeasureOptions mo;
  mo.plots = false;
  mo.quiet = a.p.quiet;
  const compare::MeasuredRun r =
      compare::measure_run(a.from_run, mo, nullptr, a.p.quiet ? nullptr : &std::cerr);
  int nucleus = 0;
  std::string tip_note;
  fvk::DecayReport rep = coarse_decay(r, a.slice_step_A, &nucleus, &tip_note);
  rep.fits = fvk::fit_slices(rep.slices, a.p.ranges);
  fvk::write_decay_outputs(rep, staged.path(), a.p.plots);

  // The FvK wrinkle's exponents over the same ranges, side by side.
  fvk::FvkParameters fp = a.p;
  fp.convergence = false;
  const fs::path fvk_dir = staged.path() / "fvk";
  std::ostringstream fvk_log;
  fp.quiet = true;
  fvk::run_fvk(fp, fvk_dir, fvk_log);

  nlohmann::json s;
  s["format"] = "delam-fvk-from-run";
  s["format_version"] = fvk::kDecayFormatVersion;
  s["delam_version"] = std::string(version());
  s["run"] = fs::absolute(a.from_run).string();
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
    std::cout << fmt::format(
        "fvk --from-run: {}: coarse {} | FvK {} over [{}, {}] nm\n", rep.slices[k].name,
        f.valid ? fmt::format("r^-{:.3f} +- {:.3f}", f.exponent, f.stderr_exponent)
                : "no fit (" + f.reason + ")",
        g.value("valid", false) ? fmt::format("r^-{:.3f}", g["exponent"].get<double>()) : "-",
        f.r_min_nm, f.r_max_nm);
  }
  std::cout << fmt::format("fvk --from-run: wrote {}\n", a.out);
}

}  // namespace

void add_fvk_commands(CLI::App& app) {
  auto a = std::make_shared<FvkArgs>();
  auto* cmd = app.add_subcommand(
      "fvk",
      "Stress of the paper's idealized FvK wrinkle (Appendix D) and its decay exponents; with "
      "--from-run, the same slices and fits on a coarse run with a wrinkle nucleus");
  cmd->add_option("-o,--output", a->out, "output directory (must not exist or be empty)")
      ->required();
  // The same bounds as fvk::validate_parameters, as usage errors (exit 2) at the command line.
  cmd->add_option("--width-nm", a->p.shape.width_nm, "Gaussian width w of the wrinkle (nm)")
      ->check(number_in(0, 1e5, "nm", true))
      ->capture_default_str();
  cmd->add_option("--amplitude-nm", a->p.shape.amplitude_nm, "height A at the tip (nm)")
      ->check(number_in(0, 1e5, "nm", true))
      ->capture_default_str();
  cmd->add_option("--tip-length-nm", a->p.shape.tip_length_nm,
                  "l in erf(sqrt(pi) y / l); the paper's printed form is l = 1 nm")
      ->check(number_in(0, 1e5, "nm", true))
      ->capture_default_str();
  cmd->add_option("--youngs-modulus-gpa", a->p.youngs_modulus_GPa, "E (GPa; the paper: 2400)")
      ->check(number_in(0, 1e6, "GPa", true))
      ->capture_default_str();
  cmd->add_option("--grid", a->p.grid_points, "grid points per side (even)")
      ->check(integer_in(16, 16384, "points"))
      ->capture_default_str();
  cmd->add_option("--extent-nm", a->p.extent_nm, "periodic cell side L (nm)")
      ->check(number_in(0, 1e6, "nm", true))
      ->capture_default_str();
  cmd->add_option("--equation", a->equation,
                  "biharmonic (FvK: grad^4 chi = -E K_G) or laplacian (as printed: grad^2 chi = "
                  "-E K_G)")
      ->check(CLI::IsMember({"biharmonic", "laplacian"}))
      ->capture_default_str();
  cmd->add_option("--fit-along-nm", a->fit_along,
                  "fit range MIN,MAX along the axis (nm; default 20,100)");
  cmd->add_option("--fit-across-nm", a->fit_across,
                  "fit range MIN,MAX across the axis (nm; default 20,100)");
  cmd->add_option("--map-half-width-nm", a->p.map_half_width_nm,
                  "half width of the Tr(sigma) map written (nm)")
      ->check(number_in(0, 1e6, "nm", true))
      ->capture_default_str();
  cmd->add_flag(
      "--no-convergence", a->no_convergence,
      "skip the convergence ladder (L/4, L/2 at the same spacing; n/4, n/2 at the same L)");
  cmd->add_flag("--no-image-correction", a->no_image_correction,
                "report the raw periodic solution, without the analytic 1/L^2 image term");
  cmd->add_option("--from-run", a->from_run,
                  "a coarse run directory with a nucleus: measure its Tr(sigma) slices and fits "
                  "(and the FvK wrinkle's over the same ranges, without the ladder)");
  // At least 0.01 A: finer than any measurement grid, and the slices stay a few 10^4 samples.
  cmd->add_option("--slice-step-A", a->slice_step_A, "--from-run: slice sampling step (A)")
      ->check(number_in(0.01, 1000, "A"))
      ->capture_default_str();
  cmd->add_flag("--no-plots", a->no_plots, "do not make PNG figures");
  cmd->add_flag("-q,--quiet", a->p.quiet, "no progress lines");
  cmd->callback([a] {
    if (!a->fit_along.empty()) {
      const auto r = range_option("--fit-along-nm", a->fit_along);
      a->p.ranges.along_min_nm = r[0];
      a->p.ranges.along_max_nm = r[1];
    }
    if (!a->fit_across.empty()) {
      const auto r = range_option("--fit-across-nm", a->fit_across);
      a->p.ranges.across_min_nm = r[0];
      a->p.ranges.across_max_nm = r[1];
    }
    a->p.equation =
        a->equation == "laplacian" ? fvk::Compatibility::laplacian : fvk::Compatibility::biharmonic;
    a->p.convergence = !a->no_convergence;
    a->p.image_correction = !a->no_image_correction;
    a->p.plots = !a->no_plots;
    if (!a->from_run.empty())
      run_from_run(*a);
    else
      fvk::run_fvk(a->p, a->out, std::cerr);
  });
}

}  // namespace delam::cli
