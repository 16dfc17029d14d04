#include "delam/compare/scores.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "delam/common/error.hpp"
#include "delam/common/input_file.hpp"
#include "delam/compare/metric_table.hpp"
#include "delam/scenario/toml_reader.hpp"

namespace delam::compare {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// (key, default tolerance) of every metric, in the table's order.
const std::vector<std::pair<std::string, double>>& defaults() {
  static const std::vector<std::pair<std::string, double>> d = [] {
    std::vector<std::pair<std::string, double>> v;
    for (const MetricInfo& m : kMetrics) v.emplace_back(std::string(m.key), m.default_tolerance);
    return v;
  }();
  return d;
}
}  // namespace

Tolerances default_tolerances() {
  Tolerances t;
  for (const auto& [k, v] : defaults()) t.value[k] = v;
  return t;
}

Tolerances read_tolerances(const std::filesystem::path& file) {
  const std::string text = read_input_file(file, "tolerance file", kMaxScenarioBytes);
  scenario::TomlDocument doc(text, file.string());
  scenario::TomlTable root = doc.root();
  const std::string format = root.string("format");
  if (format != "delam-tolerances") root.fail("format", "expected \"delam-tolerances\"");
  const std::int64_t version = root.integer("version");
  if (version != kTolerancesVersion)
    root.fail("version", fmt::format("unsupported tolerance file version (this delam reads {})",
                                     kTolerancesVersion));
  Tolerances t = default_tolerances();
  t.source = file.string();
  for (const char* table : {"height", "metrics", "stress"}) {
    auto sub = root.table(table);
    if (!sub) continue;
    for (const auto& [key, v] : defaults()) {
      if (key.rfind(std::string(table) + ".", 0) != 0) continue;
      const std::string name = key.substr(std::string(table).size() + 1);
      double value = v;
      if (sub->has(name)) {
        // TomlTable reads finite numbers only; `inf` (or "off") disables a check.
        const std::string raw = sub->value_text(name);
        if (raw == "inf" || raw == "+inf" || raw == "\"off\"" || raw == "\"inf\"") {
          value = kInf;
          try {
            (void)sub->string(name);
          } catch (const InputError&) {
            try {
              (void)sub->number(name);
            } catch (const InputError&) {  // ticked off either way; the value is inf
            }
          }
        } else {
          value = sub->number(name);
          if (value < 0) sub->fail(name, "must be a non-negative number (inf disables the check)");
        }
      }
      t.value[key] = value;
    }
    sub->finish();
  }
  root.finish();
  return t;
}

void apply_tolerance_override(Tolerances& t, const std::string& a) {
  const auto eq = a.find('=');
  if (eq == std::string::npos) throw Error(fmt::format("--tol {}: expected table.key=value", a));
  const std::string key = a.substr(0, eq), val = a.substr(eq + 1);
  if (!t.value.count(key)) {
    std::vector<std::string> keys;
    for (const auto& [k, v] : defaults()) keys.push_back(k);
    throw Error(fmt::format("--tol {}: unknown tolerance \"{}\" (known: {})", a, key,
                            fmt::join(keys, ", ")));
  }
  double v = 0;
  if (val == "inf") {
    v = kInf;
  } else {
    std::size_t used = 0;
    try {
      v = std::stod(val, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != val.size() || std::isnan(v) || v < 0)
      throw Error(fmt::format("--tol {}: \"{}\" is not a non-negative number", a, val));
  }
  t.value[key] = v;
  if (t.source.find("--tol") == std::string::npos) t.source += " + --tol";
}

FieldScores score_fields(const HeightField& a, const HeightField& b) {
  if (a.grid.nx != b.grid.nx || a.grid.ny != b.grid.ny || std::abs(a.grid.x0 - b.grid.x0) > 1e-6 ||
      std::abs(a.grid.y0 - b.grid.y0) > 1e-6 || std::abs(a.grid.dx - b.grid.dx) > 1e-9)
    throw Error(
        "compare: the runs' height fields are on different grids (different scenarios or periodic "
        "boxes?)");
  FieldScores s;
  s.dh.assign(a.h.size(), kNaN);
  std::size_t either = 0;
  double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0, sdd = 0, sd = 0;
  for (std::size_t k = 0; k < a.h.size(); ++k) {
    const bool va = !std::isnan(a.h[k]), vb = !std::isnan(b.h[k]);
    if (va || vb) ++either;
    if (!(va && vb)) continue;
    const double x = a.h[k], y = b.h[k], d = y - x;
    s.dh[k] = d;
    ++s.common_cells;
    sa += x;
    sb += y;
    saa += x * x;
    sbb += y * y;
    sab += x * y;
    sdd += d * d;
    sd += d;
    s.max_abs_dh_A = std::max(s.max_abs_dh_A, std::abs(d));
  }
  const double n = static_cast<double>(s.common_cells);
  s.common_fraction = either ? n / static_cast<double>(either) : 0;
  if (s.common_cells == 0) {
    s.rmse_A = s.max_abs_dh_A = s.pearson_r = s.mean_dh_A = kNaN;
    return s;
  }
  s.rmse_A = std::sqrt(sdd / n);
  s.mean_dh_A = sd / n;
  const double va = saa / n - (sa / n) * (sa / n), vb = sbb / n - (sb / n) * (sb / n);
  const double cov = sab / n - (sa / n) * (sb / n);
  // Two flat fields correlate perfectly by convention when they also agree.
  s.pearson_r =
      (va > 1e-24 && vb > 1e-24) ? cov / std::sqrt(va * vb) : (s.rmse_A < 1e-9 ? 1.0 : 0.0);
  return s;
}

namespace {

/// Appends checks to a pair's list: each compares `value` with the tolerance of its metric, in the
/// way the metric table says (kMetrics: "min": value >= tolerance passes, "max": value <=
/// tolerance); an infinite tolerance always passes, a NaN value (not measurable in a run) fails.
/// a, b: the two runs' values (NaN: not shown).
struct CheckList {
  const Tolerances& t;
  std::vector<Check>& checks;

  void add(Metric m, double a, double b, double value, std::string note = {}) {
    const MetricInfo& row = info(m);
    Check c;
    c.name = std::string(row.key);
    c.a = a;
    c.b = b;
    c.value = value;
    c.tolerance = t.value.at(c.name);
    c.kind = std::string(kind_name(row.kind));
    c.note = std::move(note);
    if (std::isinf(c.tolerance)) {
      c.pass = true;
    } else if (std::isnan(value)) {
      c.pass = false;
      if (c.note.empty()) c.note = "not measurable in one of the runs";
    } else {
      c.pass = row.kind == ScoreKind::min ? value >= c.tolerance : value <= c.tolerance;
    }
    checks.push_back(c);
  }
  /// |b - a| against a "max" tolerance.
  void diff(Metric m, double a, double b) { add(m, a, b, std::abs(b - a)); }
  /// Marks the checks added since `first` as not scored, with `why` in front of their notes.
  void unscore_since(std::size_t first, const std::string& why) {
    for (std::size_t k = first; k < checks.size(); ++k) {
      checks[k].scored = false;
      checks[k].pass = true;
      checks[k].note = checks[k].note.empty() ? why : why + "; " + checks[k].note;
    }
  }
};

/// Why the wrinkle features of A against B are not meaningful (empty when they are): a sheet
/// that is not attached has no wrinkles on the substrate, only its own lifted shape, so its
/// ridges, joins and nuclei are not comparable with anything (compare's report says the same in
/// metrics.json's not_meaningful).
std::string wrinkle_features_not_meaningful(const RunMeasurement& A, const RunMeasurement& B) {
  std::vector<std::string> detached;
  for (const RunMeasurement* r : {&A, &B})
    if (!r->attached) detached.push_back(r->label);
  if (detached.empty()) return "";
  return fmt::format(
      "not scored: no sheet attached in {} (ridges and joins are then the lifted "
      "sheet's own shape)",
      fmt::join(detached, " and "));
}

/// The height-field checks: common fraction, RMSE (A), max |dh| (A), Pearson r.
void height_checks(CheckList& checks, const FieldScores& F) {
  checks.add(Metric::height_common_fraction, kNaN, kNaN, F.common_fraction);
  checks.add(Metric::height_rmse, kNaN, kNaN, F.rmse_A);
  checks.add(Metric::height_max_abs_dh, kNaN, kNaN, F.max_abs_dh_A);
  checks.add(Metric::height_pearson_r, kNaN, kNaN, F.pearson_r);
}

/// The RMSE (A) of every profile (same lines in both runs: same scenario and options, samples
/// valid in both) into `profiles`, and the check on the worst one (NaN when a profile has no
/// common sample or there are no profiles).
void profile_checks(CheckList& checks, const RunMeasurement& A, const RunMeasurement& B,
                    std::vector<ProfileScore>& profiles) {
  double worst_profile = 0;
  bool profile_missing = false;
  std::string worst_name;
  for (std::size_t k = 0; k < std::min(A.profiles.size(), B.profiles.size()); ++k) {
    const Profile& a = A.profiles[k];
    const Profile& b = B.profiles[k];
    ProfileScore ps;
    ps.name = a.line.name;
    double sum = 0;
    for (std::size_t m = 0; m < std::min(a.h_A.size(), b.h_A.size()); ++m) {
      if (std::isnan(a.h_A[m]) || std::isnan(b.h_A[m])) continue;
      sum += (a.h_A[m] - b.h_A[m]) * (a.h_A[m] - b.h_A[m]);
      ++ps.samples;
    }
    ps.rmse_A = ps.samples ? std::sqrt(sum / static_cast<double>(ps.samples)) : kNaN;
    if (std::isnan(ps.rmse_A)) {
      profile_missing = true;
      worst_name = ps.name;
    } else if (!profile_missing && (worst_name.empty() || ps.rmse_A > worst_profile)) {
      worst_profile = ps.rmse_A;
      worst_name = ps.name;
    }
    profiles.push_back(ps);
  }
  checks.add(Metric::height_profile_rmse, kNaN, kNaN,
             profiles.empty() || profile_missing ? kNaN : worst_profile,
             profiles.empty() ? "no profiles" : "worst profile: " + worst_name);
}

double total_ridge_length_nm(const WrinkleMetrics& w) {
  double s = 0;
  for (const Ridge& r : w.ridges) s += r.length_nm;
  return s;
}

/// Mean FWHM of the ridges whose FWHM resolves, nm (NaN: none).
double mean_ridge_fwhm_nm(const WrinkleMetrics& w) {
  double s = 0;
  int n = 0;
  for (const Ridge& r : w.ridges)
    if (!std::isnan(r.fwhm_nm)) {
      s += r.fwhm_nm;
      ++n;
    }
  return n ? s / n : kNaN;
}

/// The sheet-level checks (differences): z_conformed (A), delaminated fraction, max and centre
/// height (A). Meaningful whether or not a sheet is attached.
void sheet_level_checks(CheckList& checks, const RunMeasurement& A, const RunMeasurement& B) {
  const WrinkleMetrics& wa = A.wrinkles;
  const WrinkleMetrics& wb = B.wrinkles;
  checks.diff(Metric::z_conformed, A.field.z_conformed_A, B.field.z_conformed_A);
  checks.diff(Metric::delaminated_fraction, wa.delaminated_fraction, wb.delaminated_fraction);
  checks.diff(Metric::max_height, wa.max_height_A, wb.max_height_A);
  checks.diff(Metric::center_height, wa.center_height_A, wb.center_height_A);
}

/// The ridge checks (differences): ridge count, total length and mean FWHM (nm), ridges per
/// particle (the largest difference) and the particle pairs joined in only one run.
void ridge_checks(CheckList& checks, const RunMeasurement& A, const RunMeasurement& B) {
  const WrinkleMetrics& wa = A.wrinkles;
  const WrinkleMetrics& wb = B.wrinkles;
  checks.diff(Metric::ridge_count, static_cast<double>(wa.ridges.size()),
              static_cast<double>(wb.ridges.size()));
  checks.diff(Metric::total_ridge_length, total_ridge_length_nm(wa), total_ridge_length_nm(wb));
  checks.diff(Metric::mean_ridge_fwhm, mean_ridge_fwhm_nm(wa), mean_ridge_fwhm_nm(wb));
  double worst = 0;
  for (std::size_t k = 0;
       k < std::min(wa.ridges_per_particle.size(), wb.ridges_per_particle.size()); ++k)
    worst = std::max(worst, std::abs(static_cast<double>(wa.ridges_per_particle[k] -
                                                         wb.ridges_per_particle[k])));
  checks.add(Metric::ridges_per_particle, kNaN, kNaN, worst,
             "largest difference over the particles");
  std::set<std::array<int, 2>> sa(wa.joined_pairs.begin(), wa.joined_pairs.end()),
      sb(wb.joined_pairs.begin(), wb.joined_pairs.end());
  std::vector<std::array<int, 2>> only;
  std::set_symmetric_difference(sa.begin(), sa.end(), sb.begin(), sb.end(),
                                std::back_inserter(only));
  std::string note;
  for (const auto& q : only) note += fmt::format("({},{}) ", q[0], q[1]);
  checks.add(Metric::joined_particle_pairs, static_cast<double>(sa.size()),
             static_cast<double>(sb.size()), static_cast<double>(only.size()),
             note.empty() ? "" : "joined in only one run: " + note);
}

/// With nuclei: the largest differences of the tip offsets mu, nu, xi (nm) and whether the
/// nuclei's wrinkles are joined in both runs alike.
void nucleus_checks(CheckList& checks, const WrinkleMetrics& wa, const WrinkleMetrics& wb) {
  double mu = 0, nu = 0, xi = 0;
  for (std::size_t k = 0; k < std::min(wa.nuclei.size(), wb.nuclei.size()); ++k) {
    mu = std::max(mu, std::abs(wa.nuclei[k].mu_nm - wb.nuclei[k].mu_nm));
    nu = std::max(nu, std::abs(wa.nuclei[k].nu_nm - wb.nuclei[k].nu_nm));
    xi = std::max(xi, std::abs(wa.nuclei[k].xi_nm - wb.nuclei[k].xi_nm));
  }
  if (wa.nuclei.empty()) return;
  checks.add(Metric::nuclei_mu, kNaN, kNaN, mu, "largest difference over the nuclei");
  checks.add(Metric::nuclei_nu, kNaN, kNaN, nu, "largest difference over the nuclei");
  checks.add(Metric::nuclei_xi, kNaN, kNaN, xi, "largest difference over the nuclei");
  checks.add(Metric::nuclei_joined, wa.nuclei_joined, wb.nuclei_joined,
             wa.nuclei_joined == wb.nuclei_joined ? 0 : 1);
}

/// Open sheets in both runs: the largest edge-contraction difference over the four edges and
/// the centroid drift difference, nm.
void edge_checks(CheckList& checks, const RunMeasurement& A, const RunMeasurement& B) {
  if (!(A.edges.applicable && B.edges.applicable)) return;
  double worst = 0;
  for (std::size_t k = 0; k < 4; ++k)
    worst = std::max(worst, std::abs(A.edges.contraction_nm[k] - B.edges.contraction_nm[k]));
  checks.add(Metric::edge_contraction, kNaN, kNaN, worst, "largest difference over the four edges");
  checks.add(Metric::centroid_drift, kNaN, kNaN,
             std::hypot(A.edges.centroid_drift_x_nm - B.edges.centroid_drift_x_nm,
                        A.edges.centroid_drift_y_nm - B.edges.centroid_drift_y_nm));
}

/// Both runs with per-atom stress: the RMSE of the stress trace over the cells valid in both,
/// GPa.
void stress_check(CheckList& checks, const RunMeasurement& A, const RunMeasurement& B) {
  if (!(A.field.has_stress && B.field.has_stress)) return;
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < A.field.trace_GPa.size(); ++k) {
    const double x = A.field.trace_GPa[k], y = B.field.trace_GPa[k];
    if (std::isnan(x) || std::isnan(y)) continue;
    sum += (x - y) * (x - y);
    ++n;
  }
  checks.add(Metric::stress_trace_rmse, kNaN, kNaN,
             n ? std::sqrt(sum / static_cast<double>(n)) : kNaN);
}

}  // namespace

PairScores score_pair(const RunMeasurement& A, const RunMeasurement& B, const Tolerances& t) {
  PairScores p;
  p.reference = A.label;
  p.other = B.label;
  p.field = score_fields(A.field, B.field);
  CheckList checks{t, p.checks};
  height_checks(checks, p.field);
  profile_checks(checks, A, B, p.profiles);
  sheet_level_checks(checks, A, B);
  const std::size_t first_wrinkle_feature = p.checks.size();
  ridge_checks(checks, A, B);
  nucleus_checks(checks, A.wrinkles, B.wrinkles);
  if (const std::string why = wrinkle_features_not_meaningful(A, B); !why.empty())
    checks.unscore_since(first_wrinkle_feature, why);
  edge_checks(checks, A, B);
  stress_check(checks, A, B);
  for (const Check& c : p.checks)
    if (!c.pass) {
      p.pass = false;
      p.failures.push_back(fmt::format("{} vs {}: {} = {:.6g} {} {:.6g}{}", B.label, A.label,
                                       c.name, c.value, c.kind == "min" ? "<" : ">", c.tolerance,
                                       c.note.empty() ? "" : " (" + c.note + ")"));
    }
  return p;
}

}  // namespace delam::compare
