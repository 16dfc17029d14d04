// What issue 14's bench programs (implicit_feasibility.cpp, preconditioner_costs.cpp) share: the
// force field's Jacobian by coloured central differences, and a kept factorization as the
// preconditioner of Eigen's ConjugateGradient.
#pragma once

#include <Eigen/Core>
#include <Eigen/Sparse>
#include <algorithm>
#include <cstddef>
#include <functional>
#include <initializer_list>
#include <vector>

#include "delam/coarse/force_field.hpp"
#include "delam/coarse/model.hpp"

namespace delam::bench {

/// Particles in one colour share no term: perturbing all of them at once leaves each force
/// row depending on at most one of them (greedy distance-2 colouring of the term graph).
struct Colouring {
  std::vector<std::vector<int>> partners;  ///< per particle: itself and every term partner
  std::vector<std::vector<int>> members;   ///< per colour
};

inline Colouring colour_terms(const coarse::Topology& topo, std::size_t n) {
  Colouring c;
  c.partners.assign(n, {});
  for (std::size_t i = 0; i < n; ++i) c.partners[i].push_back(static_cast<int>(i));
  auto link = [&](std::initializer_list<int> m) {
    for (int a : m)
      for (int b : m)
        if (a != b) c.partners[static_cast<std::size_t>(a)].push_back(b);
  };
  for (const coarse::Bond& b : topo.bonds) link({b.i, b.j});
  for (const coarse::Quad& q : topo.quads) link({q.i, q.j, q.k, q.l});
  for (auto& d : c.partners) {
    std::sort(d.begin(), d.end());
    d.erase(std::unique(d.begin(), d.end()), d.end());
  }
  std::vector<int> colour(n, -1);
  for (std::size_t p = 0; p < n; ++p) {
    std::vector<char> used;
    for (int i : c.partners[p])
      for (int q : c.partners[static_cast<std::size_t>(i)]) {
        const int k = colour[static_cast<std::size_t>(q)];
        if (k < 0) continue;
        if (static_cast<std::size_t>(k) >= used.size())
          used.resize(static_cast<std::size_t>(k) + 1, 0);
        used[static_cast<std::size_t>(k)] = 1;
      }
    std::size_t k = 0;
    while (k < used.size() && used[k]) ++k;
    colour[p] = static_cast<int>(k);
    if (k >= c.members.size()) c.members.resize(k + 1);
    c.members[k].push_back(static_cast<int>(p));
  }
  return c;
}

/// Coordinate k of 3N (particle k / 3, axis k % 3) of a structure-of-arrays state (A).
inline double& coord(coarse::SoA& s, std::size_t k) {
  const std::size_t i = k / 3;
  return k % 3 == 0 ? s.x[i] : k % 3 == 1 ? s.y[i] : s.z[i];
}

/// J = dF/dx at x0 (eV/A^2, 3N x 3N, row = force coordinate, column = displaced coordinate) by
/// central differences of step fd (A): 6 x colours calls of forces(x, f), exact to O(fd^2).
inline Eigen::SparseMatrix<double> fd_jacobian(
    const Colouring& col, const coarse::SoA& x0, double fd,
    const std::function<void(const coarse::SoA&, coarse::SoA&)>& forces) {
  const std::size_t n = x0.size();
  const auto dim = static_cast<Eigen::Index>(3 * n);
  std::vector<Eigen::Triplet<double>> triplets;
  coarse::SoA xp = x0, fp, fm;
  fp.resize(n), fm.resize(n);
  for (const auto& group : col.members)
    for (std::size_t d = 0; d < 3; ++d) {
      for (int p : group) coord(xp, 3 * static_cast<std::size_t>(p) + d) += fd;
      forces(xp, fp);
      for (int p : group) coord(xp, 3 * static_cast<std::size_t>(p) + d) -= 2 * fd;
      forces(xp, fm);
      for (int p : group) coord(xp, 3 * static_cast<std::size_t>(p) + d) += fd;
      for (int p : group)
        for (int i : col.partners[static_cast<std::size_t>(p)])
          for (std::size_t a = 0; a < 3; ++a) {
            const std::size_t row = 3 * static_cast<std::size_t>(i) + a;
            triplets.emplace_back(static_cast<Eigen::Index>(row),
                                  static_cast<Eigen::Index>(3 * p + d),
                                  (coord(fp, row) - coord(fm, row)) * (0.5 / fd));
          }
    }
  Eigen::SparseMatrix<double> j(dim, dim);
  j.setFromTriplets(triplets.begin(), triplets.end());
  return j;
}

/// A factorization kept elsewhere (complete or incomplete) as the preconditioner of Eigen's
/// ConjugateGradient: apply(b) returns P^-1 b, vectors of 3N.
struct KeptPreconditioner {
  std::function<Eigen::VectorXd(const Eigen::VectorXd&)> apply;
  KeptPreconditioner() = default;
  template <typename M>
  explicit KeptPreconditioner(const M&) {}
  template <typename M>
  KeptPreconditioner& analyzePattern(const M&) {
    return *this;
  }
  template <typename M>
  KeptPreconditioner& factorize(const M&) {
    return *this;
  }
  template <typename M>
  KeptPreconditioner& compute(const M&) {
    return *this;
  }
  template <typename Rhs>
  Eigen::VectorXd solve(const Rhs& b) const {
    return apply(Eigen::VectorXd(b));
  }
  Eigen::ComputationInfo info() const { return Eigen::Success; }
};

}  // namespace delam::bench
