#pragma once
#include <cmath>

#include "delam/common/vec3.hpp"

namespace delam::coarse {

/// Simulation box: in-plane periodic (x, y) or open; z is never periodic. Lengths in A.
struct SimBox {
  Vec3 lo, hi;
  bool periodic_xy = false;

  double lx() const { return hi.x - lo.x; }
  double ly() const { return hi.y - lo.y; }

  /// a - b, reduced to the nearest periodic image in x and y when periodic.
  Vec3 delta(const Vec3& a, const Vec3& b) const {
    Vec3 d = a - b;
    if (periodic_xy) {
      const double Lx = lx(), Ly = ly();
      d.x -= Lx * std::nearbyint(d.x / Lx);
      d.y -= Ly * std::nearbyint(d.y / Ly);
    }
    return d;
  }

  /// Position wrapped into the periodic box (unchanged when open); image counts in `image`.
  Vec3 wrap(const Vec3& p, int* image = nullptr) const {
    if (!periodic_xy) return p;
    const double ix = std::floor((p.x - lo.x) / lx()), iy = std::floor((p.y - lo.y) / ly());
    Vec3 w{p.x - ix * lx(), p.y - iy * ly(), p.z};
    if (w.x >= hi.x) w.x = lo.x;  // rounding at the upper face
    if (w.y >= hi.y) w.y = lo.y;
    if (image) {
      image[0] = static_cast<int>(ix);
      image[1] = static_cast<int>(iy);
    }
    return w;
  }
};

}  // namespace delam::coarse
