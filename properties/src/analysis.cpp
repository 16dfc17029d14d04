#include "delam/properties/analysis.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "delam/coarse/terms/adhesion_lj.hpp"
#include "delam/common/error.hpp"

namespace delam::properties {

std::vector<StrainPoint> strain_stencil(double d) {
  return {{0, 0, 0}, {d, 0, 0},  {-d, 0, 0}, {0, d, 0},  {0, -d, 0},
          {d, d, 0}, {d, -d, 0}, {-d, d, 0}, {-d, -d, 0}};
}

ElasticConstants elastic_from_stencil(const std::vector<StrainPoint>& p, double d) {
  if (p.size() != 9) throw Error("elastic stencil: expected 9 strain states");
  const double w0 = p[0].energy_per_area;
  ElasticConstants c;
  c.sigma_xx = (p[1].energy_per_area - p[2].energy_per_area) / (2 * d);
  c.sigma_yy = (p[3].energy_per_area - p[4].energy_per_area) / (2 * d);
  c.c11 = (p[1].energy_per_area - 2 * w0 + p[2].energy_per_area) / (d * d) - c.sigma_xx;
  c.c22 = (p[3].energy_per_area - 2 * w0 + p[4].energy_per_area) / (d * d) - c.sigma_yy;
  c.c12 =
      (p[5].energy_per_area - p[6].energy_per_area - p[7].energy_per_area + p[8].energy_per_area) /
      (4 * d * d);
  return c;
}

BendingFit fit_bending(const std::vector<BendingPoint>& points) {
  const std::size_t n = points.size();
  if (n < 3) throw Error("bending fit: need at least 3 radii");
  Eigen::MatrixXd a(n, 2);
  Eigen::VectorXd w(n);
  std::size_t smallest = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double u = 1 / (2 * points[i].radius * points[i].radius);
    a(static_cast<Eigen::Index>(i), 0) = u;
    a(static_cast<Eigen::Index>(i), 1) = u * u;
    w(static_cast<Eigen::Index>(i)) = points[i].energy_per_area;
    if (points[i].radius < points[smallest].radius) smallest = i;
  }
  BendingFit f;
  const Eigen::Vector2d c = a.colPivHouseholderQr().solve(w);
  f.kappa = c(0);
  f.quartic = c(1);
  f.rms_residual = std::sqrt((a * c - w).squaredNorm() / static_cast<double>(n));
  const Eigen::VectorXd u = a.col(0);
  f.kappa_linear = u.dot(w) / u.dot(u);
  f.rms_residual_linear =
      std::sqrt((f.kappa_linear * u - w).squaredNorm() / static_cast<double>(n));
  const auto& ps = points[smallest];
  f.small_radius_deviation = (2 * ps.radius * ps.radius * ps.energy_per_area - f.kappa) / f.kappa;
  return f;
}

AdhesionAnalysis analyse_adhesion(const std::vector<AdhesionPoint>& c) {
  if (c.size() < 5) throw Error("adhesion curve: need at least 5 heights");
  AdhesionAnalysis a;
  std::size_t k = 0;
  for (std::size_t i = 1; i < c.size(); ++i)
    if (c[i].energy_per_area < c[k].energy_per_area) k = i;
  a.equilibrium_height = c[k].height;
  a.minimum = c[k].energy_per_area;
  if (k > 0 && k + 1 < c.size()) {
    // parabola through the three lowest samples
    const double x0 = c[k - 1].height, x1 = c[k].height, x2 = c[k + 1].height;
    const double y0 = c[k - 1].energy_per_area, y1 = c[k].energy_per_area,
                 y2 = c[k + 1].energy_per_area;
    const double d01 = (y1 - y0) / (x1 - x0), d12 = (y2 - y1) / (x2 - x1);
    const double curv = (d12 - d01) / (x2 - x0);
    if (curv > 0) {
      // vertex of y = y0 + d01 (x - x0) + curv (x - x0)(x - x1)
      const double vertex = 0.5 * (x0 + x1) - d01 / (2 * curv);
      a.equilibrium_height = vertex;
      a.minimum = y0 + d01 * (vertex - x0) + curv * (vertex - x0) * (vertex - x1);
    }
  }
  const auto& last = c.back();
  const auto& prev = c[c.size() - 2];
  a.tail_slope = (last.energy_per_area - prev.energy_per_area) / (last.height - prev.height);
  // flat at the far end: the tail changes the energy by less than 1e-6 of the well depth over
  // the whole scan (absolute zero is too strict for LAMMPS energy differences of large sums)
  a.finite = std::abs(a.tail_slope) * (last.height - c.front().height) <
             1e-6 * std::abs(last.energy_per_area - a.minimum);
  if (a.finite) {
    a.work = last.energy_per_area - a.minimum;
    const double target = last.energy_per_area - a.work / 10;
    a.range = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t i = k; i + 1 < c.size(); ++i)
      if (c[i].energy_per_area <= target && c[i + 1].energy_per_area > target) {
        const double t =
            (target - c[i].energy_per_area) / (c[i + 1].energy_per_area - c[i].energy_per_area);
        a.range = c[i].height + t * (c[i + 1].height - c[i].height) - a.equilibrium_height;
        break;
      }
  }
  return a;
}

double height_for_work(const std::vector<AdhesionPoint>& c, const AdhesionAnalysis& a,
                       double work) {
  const double target = a.minimum + work;
  for (std::size_t i = 0; i + 1 < c.size(); ++i)
    if (c[i].height >= a.equilibrium_height && c[i].energy_per_area <= target &&
        c[i + 1].energy_per_area > target) {
      const double t =
          (target - c[i].energy_per_area) / (c[i + 1].energy_per_area - c[i].energy_per_area);
      return c[i].height + t * (c[i + 1].height - c[i].height);
    }
  if (a.tail_slope <= 0) return std::numeric_limits<double>::infinity();
  return c.back().height + (target - c.back().energy_per_area) / a.tail_slope;
}

ElasticConstants triangular_spring_lattice(double k) {
  ElasticConstants c;
  c.c11 = c.c22 = 1.5 * std::sqrt(3.0) * k;
  c.c12 = 0.5 * std::sqrt(3.0) * k;
  return c;
}

double triangular_dihedral_kappa(double k_bend) { return std::sqrt(3.0) * k_bend; }

double lj126_wall(double z, double eps, double sigma, double rc) {
  // The coarse model's own 12-6 wall term (one formula for the CG, its deck and these curves).
  return coarse::evaluate(coarse::LjWall126::make(eps, sigma, rc), z).energy;
}

double lj126_wall_depth(double eps, double sigma, double rc) {
  const double s6 = std::pow(sigma / rc, 6);
  return eps * (1 - 4 * s6 + 4 * s6 * s6);
}

double delaminated_radius(double r, double e2d, double work) {
  return r * std::pow(4 * e2d / (3 * work), 0.25);
}

double elastocapillary_length(double kappa, double work) { return std::sqrt(kappa / work); }

}  // namespace delam::properties
