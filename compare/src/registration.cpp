#include "delam/compare/registration.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "delam/common/error.hpp"

namespace delam::compare {

namespace {

struct Objective {
  const HeightField& ref;
  const HeightField& mov;
  std::vector<std::size_t> cells;  ///< reference cells used
  std::size_t min_common = 0;

  /// Mean squared difference, and the number of common cells.
  double operator()(double tx, double ty, double theta_deg, std::size_t* common = nullptr) const {
    const double th = theta_deg * M_PI / 180, c = std::cos(th), s = std::sin(th);
    const Grid& g = ref.grid;
    double sum = 0;
    std::size_t n = 0;
    for (std::size_t k : cells) {
      const int i = static_cast<int>(k % static_cast<std::size_t>(g.nx)),
                j = static_cast<int>(k / static_cast<std::size_t>(g.nx));
      // T^-1 p = R^T (p - t)
      const double px = g.x(i) - tx, py = g.y(j) - ty;
      const double qx = c * px + s * py, qy = -s * px + c * py;
      auto v = bilinear(mov.grid, mov.h, qx, qy);
      if (!v) continue;
      const double d = ref.h[k] - *v;
      sum += d * d;
      ++n;
    }
    if (common) *common = n;
    if (n < min_common) return 1e300;
    return sum / static_cast<double>(n);
  }
};

}  // namespace

void check_registration_options(const Grid& grid, const RegistrationOptions& o) {
  // What the grid can produce: a shift beyond the field's extent leaves no overlap at all (the
  // search needs 25 %), and rotations repeat after 180 degrees.
  const double extent_x = grid.dx * grid.nx, extent_y = grid.dy * grid.ny;
  const double max_useful_shift = std::max(extent_x, extent_y);
  if (!(o.max_shift_A >= 0) || o.max_shift_A > max_useful_shift)
    throw Error(fmt::format(
        "--max-shift = {} nm: beyond what the grid can produce (the reference field is {:.1f} x "
        "{:.1f} nm; a larger shift leaves no overlap): use at most {:.1f} nm",
        o.max_shift_A / 10, extent_x / 10, extent_y / 10, max_useful_shift / 10));
  if (!(o.max_rotation_deg >= 0) || o.max_rotation_deg > 180)
    throw Error(
        fmt::format("--max-rotation = {} degrees: rotations repeat after 180 degrees; use "
                    "at most 180",
                    o.max_rotation_deg));
}

RigidTransform register_fields(const HeightField& ref, const HeightField& mov,
                               const RegistrationOptions& o) {
  check_registration_options(ref.grid, o);
  Objective all{ref, mov, {}, 0};
  for (std::size_t k = 0; k < ref.h.size(); ++k)
    if (!std::isnan(ref.h[k])) all.cells.push_back(k);
  if (all.cells.empty()) throw Error("registration: the reference field is empty");
  all.min_common = all.cells.size() / 4;
  RigidTransform t;
  std::size_t common = 0;
  t.rms_before_A = std::sqrt(all(0, 0, 0, &common));

  // Coarse search on a subsample (<= 4000 cells).
  Objective sub = all;
  const std::size_t stride = std::max<std::size_t>(1, all.cells.size() / 4000);
  sub.cells.clear();
  for (std::size_t k = 0; k < all.cells.size(); k += stride) sub.cells.push_back(all.cells[k]);
  sub.min_common = sub.cells.size() / 4;
  // Coarse-to-fine grid search with a fixed budget per level: at most kPoints shift positions
  // per axis and kPoints angles, the steps halved around the best point until they reach one
  // cell and 0.5 degrees (the default ranges, 5 nm / 5 degrees on 5 A cells, are searched
  // exhaustively in the first level).
  constexpr int kPoints = 10;  // per side: 2 kPoints + 1 samples per axis
  const double cell = std::max(ref.grid.dx, ref.grid.dy);
  double shift_step = std::max(cell, o.max_shift_A / kPoints);
  double angle_step = std::max(0.5, o.max_rotation_deg / kPoints);
  const int ns = std::min(kPoints, static_cast<int>(std::floor(o.max_shift_A / shift_step)));
  const int na = std::min(kPoints, static_cast<int>(std::floor(o.max_rotation_deg / angle_step)));
  double best = 1e300, bx = 0, by = 0, ba = 0;
  auto search = [&](double cx, double cy, double ca, int nsx, int nax) {
    for (int a = -nax; a <= nax; ++a)
      for (int j = -nsx; j <= nsx; ++j)
        for (int i = -nsx; i <= nsx; ++i) {
          const double x = cx + i * shift_step, y = cy + j * shift_step, th = ca + a * angle_step;
          if (std::abs(x) > o.max_shift_A + 1e-9 || std::abs(y) > o.max_shift_A + 1e-9 ||
              std::abs(th) > o.max_rotation_deg + 1e-9)
            continue;
          const double v = sub(x, y, th);
          if (v < best) {
            best = v;
            bx = x;
            by = y;
            ba = th;
          }
        }
  };
  search(0, 0, 0, ns, na);
  // At most log2(extent / cell) + log2(180 / 0.5) levels.
  for (int level = 0; level < 64 && (shift_step > cell || angle_step > 0.5); ++level) {
    shift_step = std::max(cell, shift_step / 2);
    angle_step = std::max(0.5, angle_step / 2);
    search(bx, by, ba, 2, 2);
  }
  if (best >= 1e300)
    throw Error("registration: the fields do not overlap (less than 25 % common area)");
  const double step = cell;

  // Nelder-Mead on (tx, ty, theta) with every common cell.
  using P = std::array<double, 3>;
  auto f = [&](const P& p) {
    if (std::abs(p[0]) > o.max_shift_A + step || std::abs(p[1]) > o.max_shift_A + step ||
        std::abs(p[2]) > o.max_rotation_deg + 0.5)
      return 1e300;
    return all(p[0], p[1], p[2]);
  };
  std::array<P, 4> simplex{P{bx, by, ba}, P{bx + 0.5 * step, by, ba}, P{bx, by + 0.5 * step, ba},
                           P{bx, by, ba + 0.25}};
  std::array<double, 4> val;
  for (int k = 0; k < 4; ++k)
    val[static_cast<std::size_t>(k)] = f(simplex[static_cast<std::size_t>(k)]);
  for (int it = 0; it < 400; ++it) {
    std::array<int, 4> order{0, 1, 2, 3};
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      return val[static_cast<std::size_t>(a)] < val[static_cast<std::size_t>(b)];
    });
    std::array<P, 4> s2;
    std::array<double, 4> v2;
    for (int k = 0; k < 4; ++k) {
      s2[static_cast<std::size_t>(k)] =
          simplex[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])];
      v2[static_cast<std::size_t>(k)] =
          val[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])];
    }
    simplex = s2;
    val = v2;
    double size = 0;
    for (int k = 1; k < 4; ++k)
      for (int d = 0; d < 3; ++d)
        size = std::max(size,
                        std::abs(simplex[static_cast<std::size_t>(k)][static_cast<std::size_t>(d)] -
                                 simplex[0][static_cast<std::size_t>(d)]));
    if (size < 1e-4) break;
    P c{0, 0, 0};
    for (int k = 0; k < 3; ++k)
      for (int d = 0; d < 3; ++d)
        c[static_cast<std::size_t>(d)] +=
            simplex[static_cast<std::size_t>(k)][static_cast<std::size_t>(d)] / 3;
    auto along = [&](double a) {
      P p;
      for (int d = 0; d < 3; ++d)
        p[static_cast<std::size_t>(d)] =
            c[static_cast<std::size_t>(d)] +
            a * (simplex[3][static_cast<std::size_t>(d)] - c[static_cast<std::size_t>(d)]);
      return p;
    };
    const P r = along(-1);
    const double fr = f(r);
    if (fr < val[0]) {
      const P e = along(-2);
      const double fe = f(e);
      if (fe < fr) {
        simplex[3] = e;
        val[3] = fe;
      } else {
        simplex[3] = r;
        val[3] = fr;
      }
    } else if (fr < val[2]) {
      simplex[3] = r;
      val[3] = fr;
    } else {
      const P k = along(fr < val[3] ? -0.5 : 0.5);
      const double fk = f(k);
      if (fk < std::min(fr, val[3])) {
        simplex[3] = k;
        val[3] = fk;
      } else {
        for (int m = 1; m < 4; ++m) {
          for (int d = 0; d < 3; ++d)
            simplex[static_cast<std::size_t>(m)][static_cast<std::size_t>(d)] =
                simplex[0][static_cast<std::size_t>(d)] +
                0.5 * (simplex[static_cast<std::size_t>(m)][static_cast<std::size_t>(d)] -
                       simplex[0][static_cast<std::size_t>(d)]);
          val[static_cast<std::size_t>(m)] = f(simplex[static_cast<std::size_t>(m)]);
        }
      }
    }
  }
  const auto k = static_cast<std::size_t>(std::min_element(val.begin(), val.end()) - val.begin());
  t.tx_A = simplex[k][0];
  t.ty_A = simplex[k][1];
  t.theta_deg = simplex[k][2];
  t.rms_after_A = std::sqrt(all(t.tx_A, t.ty_A, t.theta_deg, &t.common_cells));
  return t;
}

void apply_transform(SheetState& sh, const RigidTransform& t) {
  const double th = t.theta_deg * M_PI / 180, c = std::cos(th), s = std::sin(th);
  auto move = [&](Vec3& p) {
    const double x = c * p.x - s * p.y + t.tx_A, y = s * p.x + c * p.y + t.ty_A;
    p.x = x;
    p.y = y;
  };
  for (Vec3& p : sh.x) move(p);
  // A start state of the run lives in the run's frame and moves with it; the coarse and scalar
  // lattices are the scenario frame itself.
  if (sh.kind == SheetKind::atomistic)
    for (Vec3& p : sh.reference) move(p);
  sh.notes.push_back(fmt::format("registered: x' = R({:.4f} deg) x + ({:.3f}, {:.3f}) A",
                                 t.theta_deg, t.tx_A, t.ty_A));
}

}  // namespace delam::compare
