#include "delam/coarse/force_field.hpp"

#include <algorithm>

#include "delam/coarse/lattice_kernel.hpp"

namespace delam::coarse {

void SoA::fill(double v) {
  std::fill(x.begin(), x.end(), v);
  std::fill(y.begin(), y.end(), v);
  std::fill(z.begin(), z.end(), v);
}

SoA to_soa(std::span<const Vec3> v) {
  SoA s;
  s.resize(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    s.x[i] = v[i].x;
    s.y[i] = v[i].y;
    s.z[i] = v[i].z;
  }
  return s;
}

void from_soa(const SoA& s, std::span<Vec3> v) {
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = {s.x[i], s.y[i], s.z[i]};
}

namespace {

// Below this size thread start-up costs more than it saves.
constexpr std::size_t kMinParticlesPerThread = 10000;

/// evaluate_reference() behind the interface (index lists, any topology).
class ReferenceForceField final : public ForceField {
 public:
  explicit ReferenceForceField(const System& sys) : sys_(sys) {}
  Energies compute(const SoA& x, SoA& f) override {
    x_.resize(x.size());
    f_.resize(x.size());
    from_soa(x, x_);
    EvalOptions opt;
    opt.damping = false;
    const Energies e = evaluate_reference(sys_, x_, f_, opt).energy;
    f.resize(x.size());
    for (std::size_t i = 0; i < f_.size(); ++i) {
      f.x[i] = f_[i].x;
      f.y[i] = f_[i].y;
      f.z[i] = f_[i].z;
    }
    return e;
  }
  int threads() const override { return 1; }

 private:
  const System& sys_;
  std::vector<Vec3> x_, f_;
};

}  // namespace

std::unique_ptr<ForceField> make_force_field(const System& sys, int threads) {
  if (!sys.lattice) return std::make_unique<ReferenceForceField>(sys);
  const int usable =
      static_cast<int>(std::max<std::size_t>(1, sys.state.x.size() / kMinParticlesPerThread));
  return std::make_unique<LatticeForces>(*sys.lattice, sys.model,
                                         std::min(std::max(1, threads), usable));
}

}  // namespace delam::coarse
