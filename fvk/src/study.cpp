#include "delam/fvk/study.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "delam/common/atomic_output.hpp"
#include "delam/common/error.hpp"
#include "delam/common/memory_budget.hpp"
#include "delam/common/process.hpp"
#include "delam/common/version.hpp"
#include "delam/io/hdf5.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace delam::fvk {

namespace {

constexpr double kPi = 3.14159265358979323846;
// The paper hides the wrinkle interiors in Fig. 3(c), "defined by a height threshold of 2 A".
constexpr double kInteriorThreshold_nm = 0.2;

std::string csv_num(double v) { return std::isfinite(v) ? fmt::format("{:.10g}", v) : ""; }

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// K_G on the grid from its separable factors (exact closed form at every node).
std::vector<double> curvature_on_grid(const PeriodicGrid& g, const WrinkleShape& s) {
  std::vector<CurvatureFactors> fx(static_cast<std::size_t>(g.n)), fy(fx.size());
  for (int i = 0; i < g.n; ++i) {
    fx[static_cast<std::size_t>(i)] = curvature_factors_x(s, g.coord(i));
    fy[static_cast<std::size_t>(i)] = curvature_factors_y(s, g.coord(i));
  }
  const double a2 = s.amplitude_nm * s.amplitude_nm;
  std::vector<double> k(g.size());
  for (int j = 0; j < g.n; ++j) {
    const CurvatureFactors& y = fy[static_cast<std::size_t>(j)];
    for (int i = 0; i < g.n; ++i) {
      const CurvatureFactors& x = fx[static_cast<std::size_t>(i)];
      k[g.index(i, j)] = a2 * (x.gg2 * y.hh2 - x.g1g1 * y.h1h1);
    }
  }
  return k;
}

// The three slices through the tip (0, 0), on grid nodes: x = 0 in front (y > 0) and behind
// (y < 0, inside the wrinkle), and y = 0 across (x > 0; the field is even in x), out to L/4:
// farther out the periodic images dominate (run_fvk refuses fit ranges beyond it).
std::vector<Slice> grid_slices(const PeriodicGrid& g, const std::vector<double>& t) {
  const int c = g.n / 2;
  Slice front{"along_front", {}, {}}, behind{"along_behind", {}, {}}, across{"across", {}, {}};
  for (int m = 1; m <= g.n / 4; ++m) {
    const double r = m * g.spacing();
    front.r_nm.push_back(r);
    front.trace_GPa.push_back(t[g.index(c, c + m)]);
    behind.r_nm.push_back(r);
    behind.trace_GPa.push_back(t[g.index(c, c - m)]);
    across.r_nm.push_back(r);
    across.trace_GPa.push_back(t[g.index(c + m, c)]);
  }
  return {front, behind, across};
}

// Linear interpolation of a slice at r (exact on nodes), NaN outside.
double slice_at(const Slice& s, double r) {
  for (std::size_t k = 0; k + 1 < s.r_nm.size(); ++k)
    if (r >= s.r_nm[k] && r <= s.r_nm[k + 1]) {
      const double f = (r - s.r_nm[k]) / (s.r_nm[k + 1] - s.r_nm[k]);
      return (1 - f) * s.trace_GPa[k] + f * s.trace_GPa[k + 1];
    }
  return std::nan("");
}

TraceMap window_map(const PeriodicGrid& g, const std::vector<double>& t, const WrinkleShape& s,
                    double half_width) {
  const int c = g.n / 2;
  // Clamped in double first: a cast of a value beyond int (or NaN) is undefined behaviour.
  const double cells = std::floor(half_width / g.spacing());
  const int reach =
      std::isfinite(cells) && cells >= 0 ? static_cast<int>(std::min<double>(c - 1, cells)) : 0;
  const int stride = std::max(1, (2 * reach + 1) / 801 + 1);
  TraceMap m;
  std::vector<int> idx;
  for (int o = -(reach / stride) * stride; o <= reach; o += stride) idx.push_back(c + o);
  for (int i : idx) m.x_nm.push_back(g.coord(i));
  m.y_nm = m.x_nm;
  for (int j : idx)
    for (int i : idx) {
      const double u = wrinkle_height(s, g.coord(i), g.coord(j)).u;
      m.trace_GPa.push_back(u > kInteriorThreshold_nm ? std::nan("") : t[g.index(i, j)]);
    }
  return m;
}

}  // namespace

CurvatureMoments curvature_moments(const PeriodicGrid& g, const std::vector<double>& k) {
  CurvatureMoments m;
  const double dA = g.spacing() * g.spacing();
  for (int j = 0; j < g.n; ++j)
    for (int i = 0; i < g.n; ++i) {
      const double x = g.coord(i), y = g.coord(j), v = k[g.index(i, j)] * dA;
      m.integral += v;
      m.px_nm += x * v;
      m.py_nm += y * v;
      m.m2_nm2 += (x * x + y * y) * v;
    }
  return m;
}

double image_correction(const CurvatureMoments& m, double E, double L, double x, double y) {
  return E * (m.px_nm * x + m.py_nm * y) / (2 * L * L) - E * m.m2_nm2 / (4 * L * L);
}

namespace {

// One solve and what the summary needs from it.
struct Solution {
  PeriodicGrid grid;
  std::vector<Slice> slices;
  std::vector<PowerLawFit> fits;
  double seconds = 0;
  double source_mean = 0;
  double trace_min = 0, trace_max = 0;
  bool corrected = false;
  CurvatureMoments moments;
  std::vector<PowerLawFit> raw_fits;  ///< of the uncorrected periodic trace (when corrected)
};

Solution solve_case(const FvkParameters& p, PeriodicGrid g, Compatibility eq,
                    std::vector<double>* trace_out) {
  const auto t0 = std::chrono::steady_clock::now();
  Solution s;
  s.grid = g;
  const std::vector<double> k = curvature_on_grid(g, p.shape);
  AiryStress st = solve_airy(g, k, p.youngs_modulus_GPa, eq, false);
  s.source_mean = st.source_mean;
  s.moments = curvature_moments(g, k);
  // The round-off floor of the trace: far below it a field has no decay to fit.
  double peak = 0;
  for (double v : st.trace) peak = std::max(peak, std::abs(v));
  const double floor = 1e-9 * peak;
  if (eq == Compatibility::biharmonic && p.image_correction) {
    s.raw_fits = fit_slices(grid_slices(g, st.trace), p.ranges, floor);
    for (int j = 0; j < g.n; ++j)
      for (int i = 0; i < g.n; ++i)
        st.trace[g.index(i, j)] +=
            image_correction(s.moments, p.youngs_modulus_GPa, g.extent_nm, g.coord(i), g.coord(j));
    s.corrected = true;
  }
  s.trace_min = 1e300;
  s.trace_max = -1e300;
  for (double v : st.trace) {
    s.trace_min = std::min(s.trace_min, v);
    s.trace_max = std::max(s.trace_max, v);
  }
  s.slices = grid_slices(g, st.trace);
  s.fits = fit_slices(s.slices, p.ranges, floor);
  s.seconds = seconds_since(t0);
  if (trace_out) *trace_out = std::move(st.trace);
  return s;
}

// Probe distances for the convergence table, nm.
const std::vector<double> kProbes_nm{10, 20, 50, 100};

json fit_json(const PowerLawFit& f) {
  json j;
  j["valid"] = f.valid;
  if (!f.valid) {
    j["reason"] = f.reason;
    j["fit_range_nm"] = {f.r_min_nm, f.r_max_nm};
    return j;
  }
  j["exponent"] = f.exponent;
  j["stderr_exponent"] = f.stderr_exponent;
  j["prefactor_GPa_nm^exponent"] = f.prefactor;
  j["fit_range_nm"] = {f.r_min_nm, f.r_max_nm};
  j["points_used_range_nm"] = {f.r_first_nm, f.r_last_nm};
  j["points"] = f.points;
  j["sign"] = f.sign;
  j["r_squared_loglog"] = f.r_squared;
  j["local_exponent_first_quarter"] = f.local_exponent_start;
  j["local_exponent_last_quarter"] = f.local_exponent_end;
  return j;
}

json convergence_row(const Solution& s) {
  json row;
  row["extent_nm"] = s.grid.extent_nm;
  row["grid_points"] = s.grid.n;
  row["spacing_nm"] = s.grid.spacing();
  row["seconds"] = s.seconds;
  json probes;
  for (const Slice& sl : s.slices) {
    json v;
    for (double r : kProbes_nm) v[fmt::format("{:g}", r)] = slice_at(sl, r);
    probes[sl.name] = v;
  }
  row["trace_GPa_at_r_nm"] = probes;
  json ex;
  for (std::size_t k = 0; k < s.fits.size(); ++k)
    ex[s.slices[k].name] = s.fits[k].valid ? json(s.fits[k].exponent) : json(nullptr);
  row["exponent"] = ex;
  if (s.corrected) {
    json raw;
    for (std::size_t k = 0; k < s.raw_fits.size(); ++k)
      raw[s.slices[k].name] = s.raw_fits[k].valid ? json(s.raw_fits[k].exponent) : json(nullptr);
    row["exponent_raw_periodic"] = raw;
  }
  return row;
}

void validate(const FvkParameters& p) {
  auto bad = [](std::string_view key, double v, std::string_view why) {
    throw Error(fmt::format("{} = {}: {}", key, v, why));
  };
  if (p.grid_points < 16 || p.grid_points % 2 != 0)
    bad("--grid", p.grid_points, "must be even and >= 16");
  if (p.grid_points > 16384)
    bad("--grid", p.grid_points, "above 16384 (a 16384^2 grid needs ~8 GB)");
  // Every length and modulus is a finite positive number below a bound no wrinkle reaches (nan,
  // inf or 1e300 would give NaN results or, in the map window, an out-of-range index).
  auto positive = [&](std::string_view key, double v, double max, std::string_view unit) {
    if (!std::isfinite(v) || !(v > 0) || v > max)
      bad(key, v, fmt::format("must be a finite number in (0, {:g}] {}", max, unit));
  };
  positive("--extent-nm", p.extent_nm, 1e6, "nm");
  positive("--width-nm", p.shape.width_nm, 1e5, "nm");
  positive("--amplitude-nm", p.shape.amplitude_nm, 1e5, "nm");
  positive("--tip-length-nm", p.shape.tip_length_nm, 1e5, "nm");
  positive("--youngs-modulus-gpa", p.youngs_modulus_GPa, 1e6, "GPa");
  positive("--map-half-width-nm", p.map_half_width_nm, 1e6, "nm");
  // Memory: the curvature, the source, two full complex spectra and the outputs of the solve,
  // about 80 bytes per grid point at the peak (measured shape of solve_airy's buffers).
  check_memory_estimate("--grid", std::to_string(p.grid_points),
                        80.0 * p.grid_points * static_cast<double>(p.grid_points),
                        fmt::format("{0} x {0} grid points at ~80 bytes each", p.grid_points));
  const double dx = p.extent_nm / p.grid_points;
  // Measured (README): at 0.25 nm the l = 1 nm tip is converged (0.125 nm agrees to 1e-4 GPa);
  // at 0.5 nm the exponents are off by 0.2 and more.
  const double finest = std::min(p.shape.width_nm, p.shape.tip_length_nm);
  if (dx > finest / 4 * (1 + 1e-12))
    bad("--grid", p.grid_points,
        fmt::format("spacing {:.3g} nm does not resolve the wrinkle (needs <= {:.3g} nm: a "
                    "quarter of min(width, tip length))",
                    dx, finest / 4));
  const FitRanges& r = p.ranges;
  if (!(r.along_min_nm > 0 && r.along_max_nm > r.along_min_nm))
    bad("--fit-along-nm", r.along_min_nm, "needs 0 < min < max");
  if (!(r.across_min_nm > 0 && r.across_max_nm > r.across_min_nm))
    bad("--fit-across-nm", r.across_min_nm, "needs 0 < min < max");
  const double rmax = std::max(r.along_max_nm, r.across_max_nm);
  if (rmax > p.extent_nm / 4)
    bad("--extent-nm", p.extent_nm,
        fmt::format("the fit ranges reach {} nm: the periodic images dominate beyond L/4 (use "
                    "L >= {} nm)",
                    rmax, 4 * rmax));
}

}  // namespace

void validate_parameters(const FvkParameters& p) { validate(p); }

fs::path fvk_plots_script() {
  if (const char* env = std::getenv("DELAM_FVK_PLOTS_SCRIPT"); env && *env) return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "delam" / "fvk_plots.py";
    if (fs::exists(installed)) return installed;
  }
  const fs::path source = fs::path(DELAM_FVK_PYTHON_DIR) / "fvk_plots.py";
  if (fs::exists(source)) return source;
  throw Error(
      "fvk_plots.py not found (looked in $DELAM_FVK_PLOTS_SCRIPT, <delam>/../share/delam/, the "
      "source tree); use --no-plots");
}

std::string fits_json(const std::vector<PowerLawFit>& fits, const std::vector<Slice>& slices) {
  json j = json::object();
  for (std::size_t k = 0; k < fits.size() && k < slices.size(); ++k) {
    j[slices[k].name] = fit_json(fits[k]);
    j[slices[k].name]["sign_changes_at_r_nm"] = sign_changes(slices[k].r_nm, slices[k].trace_GPa);
  }
  return j.dump();
}

void write_decay_outputs(const DecayReport& rep, const fs::path& dir, bool plots) {
  {
    io::h5::Node f = io::h5::create_file(dir / "decay.h5");
    f.attr("format", std::string_view("delam-fvk-decay"));
    f.attr("format_version", static_cast<std::int64_t>(kDecayFormatVersion));
    f.attr("delam_version", std::string(version()));
    f.attr("source", rep.source);
    f.attr("title", rep.title);
    f.attr("tip_nm_x", rep.tip_x_nm);
    f.attr("tip_nm_y", rep.tip_y_nm);
    f.attr("front_direction_x", rep.axis_x);
    f.attr("front_direction_y", rep.axis_y);
    io::h5::Node m = f.create_group("map");
    m.write("x_nm", rep.map.x_nm, {rep.map.x_nm.size()});
    m.write("y_nm", rep.map.y_nm, {rep.map.y_nm.size()});
    m.write("trace_GPa", rep.map.trace_GPa, {rep.map.y_nm.size(), rep.map.x_nm.size()});
    io::h5::Node sl = f.create_group("slices");
    for (std::size_t k = 0; k < rep.slices.size(); ++k) {
      const Slice& s = rep.slices[k];
      io::h5::Node g = sl.create_group(s.name);
      g.write("r_nm", s.r_nm, {s.r_nm.size()});
      g.write("trace_GPa", s.trace_GPa, {s.trace_GPa.size()});
      if (k < rep.fits.size()) {
        const PowerLawFit& fit = rep.fits[k];
        g.attr("fit_valid", static_cast<std::int64_t>(fit.valid));
        g.attr("fit_r_min_nm", fit.r_min_nm);
        g.attr("fit_r_max_nm", fit.r_max_nm);
        g.attr("fit_exponent", fit.exponent);
        g.attr("fit_stderr", fit.stderr_exponent);
        g.attr("fit_prefactor", fit.prefactor);
      }
    }
  }
  std::string csv = "slice,r_nm,trace_GPa\n";
  for (const Slice& s : rep.slices)
    for (std::size_t k = 0; k < s.r_nm.size(); ++k)
      csv += fmt::format("{},{},{}\n", s.name, csv_num(s.r_nm[k]), csv_num(s.trace_GPa[k]));
  write_file_atomically(dir / "slices.csv", csv);
  std::string map = "x_nm,y_nm,trace_GPa\n";
  for (std::size_t j = 0; j < rep.map.y_nm.size(); ++j)
    for (std::size_t i = 0; i < rep.map.x_nm.size(); ++i)
      map += fmt::format("{},{},{}\n", csv_num(rep.map.x_nm[i]), csv_num(rep.map.y_nm[j]),
                         csv_num(rep.map.trace_GPa[j * rep.map.x_nm.size() + i]));
  write_file_atomically(dir / "trace_map.csv", map);
  if (!plots) return;
  const fs::path script = fvk_plots_script();
  const char* py = std::getenv("DELAM_PYTHON");
  std::vector<std::string> argv{py && *py ? py : "/usr/bin/python3", script.string(),
                                (dir / "decay.h5").string(), dir.string()};
  std::string output;
  const ProcessResult res = run_process(argv, {}, [&](std::string_view line) {
    output.append(line);
    output.push_back('\n');
  });
  if (!res.ok()) {
    const std::string tail = output.size() > 600 ? output.substr(output.size() - 600) : output;
    throw Error(fmt::format("plotting failed ({} {}: {}): {} (use --no-plots to skip figures)",
                            argv[0], script.string(), res.describe(), one_line(tail)));
  }
}

void run_fvk(const FvkParameters& p, const fs::path& dir, std::ostream& log) {
  validate(p);
  StagedDirectory staged(dir, ExistingOutput::refuse);
  const auto t0 = std::chrono::steady_clock::now();
  const PeriodicGrid main{p.grid_points, p.extent_nm};
  auto say = [&](const std::string& s) {
    if (!p.quiet)
      log << "fvk: " << s << " (" << fmt::format("{:.1f}", seconds_since(t0)) << " s)\n"
          << std::flush;
  };
  const char* eq_name = p.equation == Compatibility::biharmonic ? "biharmonic" : "laplacian";
  const Compatibility other = p.equation == Compatibility::biharmonic ? Compatibility::laplacian
                                                                      : Compatibility::biharmonic;
  const char* other_name = other == Compatibility::biharmonic ? "biharmonic" : "laplacian";

  // The ladder: the extent at fixed spacing (L/4, L/2, L), the spacing at fixed extent (dx/2 at
  // L/4; 2 dx at L). The main case comes last.
  std::vector<PeriodicGrid> ladder;
  if (p.convergence && p.grid_points % 8 == 0)
    ladder = {{p.grid_points / 4, p.extent_nm / 4},
              {p.grid_points / 2, p.extent_nm / 4},
              {p.grid_points / 2, p.extent_nm / 2},
              {p.grid_points / 2, p.extent_nm}};
  // ETA from the cost of an FFT solve, ~ n^2 log n (the main case and the other equation: 2).
  auto cost = [](int n) { return static_cast<double>(n) * n * std::log2(static_cast<double>(n)); };
  double total_cost = 2 * cost(p.grid_points), done_cost = 0;
  for (const PeriodicGrid& g : ladder) total_cost += cost(g.n);
  auto eta = [&] {
    return done_cost > 0 ? fmt::format(", ETA {:.0f} s",
                                       seconds_since(t0) / done_cost * (total_cost - done_cost))
                         : std::string();
  };
  const std::size_t total = ladder.size() + 2;
  std::vector<Solution> rungs;
  for (std::size_t k = 0; k < ladder.size(); ++k) {
    say(fmt::format("[{}/{}] convergence: {} x {} grid, L = {} nm{}", k + 1, total, ladder[k].n,
                    ladder[k].n, ladder[k].extent_nm, eta()));
    // Rungs whose fit ranges exceed L/4 of their smaller cell are still solved: that is the
    // evidence of what a too-small cell does.
    rungs.push_back(solve_case(p, ladder[k], p.equation, nullptr));
    done_cost += cost(ladder[k].n);
  }
  say(fmt::format("[{}/{}] main: {} x {} grid, L = {} nm, {}{}", total - 1, total, main.n, main.n,
                  main.extent_nm, eq_name, eta()));
  std::vector<double> trace;
  const Solution best = solve_case(p, main, p.equation, &trace);
  DecayReport rep;
  rep.source = "fvk";
  rep.title = fmt::format("FvK idealized wrinkle ({}): A = {} nm, w = {} nm, l = {} nm, E = {} GPa",
                          eq_name, p.shape.amplitude_nm, p.shape.width_nm, p.shape.tip_length_nm,
                          p.youngs_modulus_GPa);
  rep.map = window_map(main, trace, p.shape, p.map_half_width_nm);
  trace.clear();
  trace.shrink_to_fit();
  rep.slices = best.slices;
  rep.fits = best.fits;
  done_cost += cost(main.n);
  say(fmt::format("[{}/{}] the other equation ({}) on the main grid{}", total, total, other_name,
                  eta()));
  const Solution alt = solve_case(p, main, other, nullptr);

  say("writing outputs");
  write_decay_outputs(rep, staged.path(), p.plots);

  const double py = curvature_dipole_nm(p.shape);
  json s;
  s["format"] = "delam-fvk";
  s["format_version"] = kDecayFormatVersion;
  s["delam_version"] = std::string(version());
  s["parameters"] = {{"amplitude_nm", p.shape.amplitude_nm},
                     {"width_nm", p.shape.width_nm},
                     {"tip_length_nm", p.shape.tip_length_nm},
                     {"youngs_modulus_GPa", p.youngs_modulus_GPa},
                     {"grid_points", p.grid_points},
                     {"extent_nm", p.extent_nm},
                     {"spacing_nm", main.spacing()},
                     {"equation", eq_name},
                     {"image_correction", p.image_correction},
                     {"height",
                      "u = A exp(-(x/w)^2) (1 - erf(sqrt(pi) y / l)), tip at (0, 0), "
                      "wrinkle along -y"}};
  s["slices"] = {{"along_front", "x = 0, y = r > 0 (in front of the tip)"},
                 {"along_behind", "x = 0, y = -r (behind the tip, inside the wrinkle)"},
                 {"across", "y = 0, x = r (through the tip, across the axis)"}};
  s["decay"] = json::parse(fits_json(best.fits, best.slices));
  s["trace_range_GPa"] = {best.trace_min, best.trace_max};
  s["curvature_moments"] = {{"integral", best.moments.integral},
                            {"px_nm", best.moments.px_nm},
                            {"py_nm", best.moments.py_nm},
                            {"m2_nm2", best.moments.m2_nm2}};
  s["image_correction"] =
      p.image_correction
          ? "added E (p.r)/(2 L^2) - E M2/(4 L^2): the leading periodic-image term (errors "
            "O(r^3/L^4)); exponent_raw_periodic in the convergence rows is without it"
          : "none: the raw periodic solution";
  if (best.corrected) s["decay_raw_periodic"] = json::parse(fits_json(best.raw_fits, best.slices));
  s["dropped_source_mean_GPa_per_nm2"] = best.source_mean;
  s["far_field_analytic"] = {
      {"curvature_dipole_py_nm", py},
      {"along_axis", "Tr(sigma)(0, y) -> E p_y / (2 pi y) (biharmonic): exponent 1"},
      {"along_axis_coefficient_GPa_nm", p.youngs_modulus_GPa * py / (2 * kPi)},
      {"across", "dipole term vanishes on y = 0; quadrupole: exponent 2"}};
  json probes;
  for (const Slice& sl : best.slices) {
    json v;
    for (double r : kProbes_nm) v[fmt::format("{:g}", r)] = slice_at(sl, r);
    probes[sl.name] = v;
  }
  s["trace_GPa_at_r_nm"] = probes;
  json conv = json::array();
  for (const Solution& r : rungs) conv.push_back(convergence_row(r));
  conv.push_back(convergence_row(best));
  s["convergence"] = conv;
  json alt_probes;
  double alt_peak = 0, alt_beyond = 0;
  for (const Slice& sl : alt.slices) {
    json v;
    for (double r : kProbes_nm) v[fmt::format("{:g}", r)] = slice_at(sl, r);
    alt_probes[sl.name] = v;
    for (std::size_t k = 0; k < sl.r_nm.size(); ++k) {
      alt_peak = std::max(alt_peak, std::abs(sl.trace_GPa[k]));
      if (sl.r_nm[k] >= 10) alt_beyond = std::max(alt_beyond, std::abs(sl.trace_GPa[k]));
    }
  }
  s["other_equation"] = {{"equation", other_name},
                         {"decay", json::parse(fits_json(alt.fits, alt.slices))},
                         {"trace_GPa_at_r_nm", alt_probes},
                         {"max_abs_trace_on_slices_GPa", alt_peak},
                         {"max_abs_trace_on_slices_beyond_10nm_GPa", alt_beyond},
                         {"trace_range_GPa", {alt.trace_min, alt.trace_max}},
                         {"seconds", alt.seconds}};
  s["wall_time_s"] = seconds_since(t0);
  write_file_atomically(staged.path() / "summary.json", s.dump(2) + "\n");
  staged.commit();
  for (std::size_t k = 0; k < best.fits.size(); ++k) {
    const PowerLawFit& f = best.fits[k];
    if (f.valid)
      log << fmt::format("fvk: {}: |Tr(sigma)| ~ r^-{:.4f} +- {:.4f} over [{}, {}] nm\n",
                         best.slices[k].name, f.exponent, f.stderr_exponent, f.r_min_nm,
                         f.r_max_nm);
    else
      log << fmt::format("fvk: {}: no fit ({})\n", best.slices[k].name, f.reason);
  }
  log << fmt::format("fvk: wrote {} in {:.1f} s\n", dir.string(), seconds_since(t0));
}

}  // namespace delam::fvk
