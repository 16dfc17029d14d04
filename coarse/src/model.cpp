#include "delam/coarse/model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "delam/coarse/constants.hpp"
#include "delam/common/units.hpp"

namespace delam::coarse {

double start_height(const scenario::Scenario& s) {
  double tallest = 0;
  for (const auto& p : s.particles) tallest = std::max(tallest, 2 * p.radius_A());
  if (s.particles.empty()) tallest = s.coarse.wall_cutoff;
  return tallest + s.coarse.start_gap;
}

Model build_model(const scenario::Scenario& s, const scenario::SheetLattice& lat,
                  std::span<const Vec3> x) {
  const auto& c = s.coarse;  // only the lengths and kinds, which no coarsening scales
  const Constants k = derive_constants(s);
  Model m;
  m.bond = {k.k_s, k.lattice};
  m.improper = {k.k_b, std::numbers::pi, c.bending_kernel};
  m.wall = {k.wall_epsilon, k.wall_cutoff};
  for (const auto& p : s.particles) {
    const double r = p.radius_A();
    const scenario::Vec2 centre = p.center_A();
    m.indenters.push_back({{centre.x, centre.y, r}, r, k.indent_k});
  }
  m.adhesion.kind = c.adhesion;
  m.adhesion.constant.force_z = -k.adhesion_force;
  if (c.adhesion == scenario::AdhesionKind::lj)
    m.adhesion.lj = LjWall126::make(k.lj_epsilon, k.lj_sigma, k.lj_cutoff);
  m.damping = k.damping;
  m.mass = k.mass;
  m.timestep = k.timestep;
  m.stress_volume = k.stress_volume;

  const double zlo = 0, zhi = start_height(s) + 10;
  if (lat.periodic) {
    m.box = {{-lat.size_x() / 2, -lat.size_y() / 2, zlo},
             {lat.size_x() / 2, lat.size_y() / 2, zhi},
             true};
  } else {
    const double pad = lat.a;
    m.box = {{lat.xmin() - pad, lat.ymin() - pad, zlo},
             {lat.xmax() + pad, lat.ymax() + pad, zhi},
             false};
    const double band = c.edge_band_nm * scenario::kAngstromPerNm;
    m.inner_xlo = lat.xmin() + band;
    m.inner_xhi = lat.xmax() - band;
    m.inner_ylo = lat.ymin() + band;
    m.inner_yhi = lat.ymax() - band;
    m.edge.k = k.edge_spring_k;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const bool inside = x[i].x >= m.inner_xlo && x[i].x <= m.inner_xhi && x[i].y >= m.inner_ylo &&
                          x[i].y <= m.inner_yhi;
      if (!inside && k.edge_spring_k > 0) {
        m.edge.members.push_back(static_cast<int>(i));
        m.edge.anchors.push_back(x[i]);
      }
    }
  }

  for (std::size_t q = 0; q < s.nuclei.size(); ++q) {
    const scenario::Nucleus& nu = s.nuclei[q];
    ConstantForce f;
    f.force = {0, 0, k.nucleus_force[q]};
    const scenario::NucleusFrame fr = nu.frame_A();
    const double x0 = fr.x0, y0 = fr.y0, ux = fr.ux, uy = fr.uy;
    const double length = fr.length, half_width = fr.half_width;
    // Same arithmetic as the deck's atom-style variables, so membership agrees bit for bit.
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double along = (x[i].x - x0) * ux + (x[i].y - y0) * uy;
      const double across = -(x[i].x - x0) * uy + (x[i].y - y0) * ux;
      if (along >= 0 && along <= length && std::abs(across) <= half_width)
        f.members.push_back(static_cast<int>(i));
    }
    m.nuclei.push_back(std::move(f));
  }
  return m;
}

System build_flat_sheet(const scenario::Scenario& s) {
  const scenario::SheetLattice lat = scenario::coarse_lattice(s);
  System sys;
  sys.lattice = lat;
  sys.topology = build_sheet_topology(lat);
  sys.state.resize(static_cast<std::size_t>(lat.count()));
  const double z0 = start_height(s);
  for (int j = 0; j < lat.ny; ++j)
    for (int i = 0; i < lat.nx; ++i) sys.state.x[lat.index(i, j)] = lat.position(i, j, z0);
  sys.ids.resize(sys.state.x.size());
  for (std::size_t i = 0; i < sys.ids.size(); ++i) sys.ids[i] = static_cast<std::int64_t>(i) + 1;
  sys.model = build_model(s, lat, sys.state.x);
  return sys;
}

Evaluation evaluate_reference(const System& sys, std::span<Vec3> f, const EvalOptions& opt) {
  return evaluate_reference(sys, sys.state.x, f, opt);
}

Evaluation evaluate_reference(const System& sys, std::span<const Vec3> x, std::span<Vec3> f,
                              const EvalOptions& opt) {
  const Model& m = sys.model;
  const std::size_t n = x.size();
  std::fill(f.begin(), f.end(), Vec3{});
  Evaluation ev;
  if (opt.virial) ev.virial.assign(n, Virial{});
  if (opt.per_atom_energy) ev.pe.assign(n, 0.0);
  const Accumulators acc{f, ev.virial, ev.pe};
  ev.energy.bond = compute_bonds(m.bond, sys.topology.bonds, m.box, x, acc);
  ev.energy.improper = compute_impropers(m.improper, sys.topology.quads, m.box, x, acc);
  ev.energy.adhesion = compute_adhesion(m.adhesion, x, f);
  ev.energy.wall = compute_wall(m.wall, x, f);
  ev.energy.indent = compute_indenters(m.indenters, m.box, x, f);
  ev.energy.edge_springs = compute_edge_springs(m.edge, x, f);
  for (const auto& nu : m.nuclei) ev.energy.nuclei += compute_constant_force(nu, x, f);
  if (opt.damping && m.damping > 0)  // fix viscous: F = -gamma v
    for (std::size_t i = 0; i < n; ++i) f[i] -= m.damping * sys.state.v[i];
  return ev;
}

double kinetic_energy(const System& sys) {
  double sum = 0;
  for (const Vec3& v : sys.state.v) sum += dot(v, v);
  return 0.5 * metal::mvv2e * sys.model.mass * sum;
}

std::vector<Virial> stress_per_atom(const System& sys, std::span<const Virial> virial) {
  std::vector<Virial> s(virial.size());
  const double mv = metal::mvv2e * sys.model.mass;
  for (std::size_t i = 0; i < virial.size(); ++i) {
    const Vec3& v = sys.state.v[i];
    const Virial ke{mv * v.x * v.x, mv * v.y * v.y, mv * v.z * v.z,
                    mv * v.x * v.y, mv * v.x * v.z, mv * v.y * v.z};
    for (int c = 0; c < 6; ++c) s[i][c] = -(ke[c] + virial[i][c]) * metal::nktv2p;
  }
  return s;
}

double stress_to_GPa(const Model& model, double s_bar_A3) {
  return s_bar_A3 * metal::bar_to_GPa / model.stress_volume;
}

}  // namespace delam::coarse
