// `delam fvk` (paper Appendix D): argument parsing only; the idealized wrinkle is delam::fvk's,
// the coarse-run slices of --from-run delam::properties' (fvk_from_run).
#include <fmt/format.h>

#include <iostream>

#include "commands.hpp"
#include "delam/common/error.hpp"
#include "delam/fvk/study.hpp"
#include "delam/properties/fvk_from_run.hpp"
#include "options.hpp"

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
      properties::fvk_from_run({a->p, a->from_run, a->out, a->slice_step_A}, std::cout);
    else
      fvk::run_fvk(a->p, a->out, std::cerr);
  });
}

}  // namespace delam::cli
