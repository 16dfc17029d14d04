// The HDF5 groups and CSV tables of a measurement, shared by `delam measure` and `delam compare`
// (measure.h5 / compare.h5 runs/<label>, ridges.csv, particles.csv, nuclei.csv, profiles.csv,
// stress_slices.csv).
#include "measure_files.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

namespace delam::compare::detail {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<std::uint8_t> valid_mask(const Field& h) {
  std::vector<std::uint8_t> v(h.size());
  for (std::size_t k = 0; k < h.size(); ++k) v[k] = std::isnan(h[k]) ? 0 : 1;
  return v;
}

void write_profile(io::h5::Node& parent, const Profile& p) {
  io::h5::Node g = parent.create_group(p.line.name);
  const std::uint64_t n = p.s_nm.size();
  g.write("s_nm", std::span<const double>(p.s_nm), {n});
  g.write("x_nm", std::span<const double>(p.x_nm), {n});
  g.write("y_nm", std::span<const double>(p.y_nm), {n});
  g.write("h_A", std::span<const double>(p.h_A), {n});
  g.write("trace_GPa", std::span<const double>(p.trace_GPa), {n});
  g.attr("center_nm_x", p.line.cx / 10);
  g.attr("center_nm_y", p.line.cy / 10);
  g.attr("direction_x", p.line.ux);
  g.attr("direction_y", p.line.uy);
}

}  // namespace

void write_grid(io::h5::Node& root, const Grid& g) {
  io::h5::Node grid = root.create_group("grid");
  std::vector<double> xs, ys;
  for (int i = 0; i < g.nx; ++i) xs.push_back(g.x(i));
  for (int j = 0; j < g.ny; ++j) ys.push_back(g.y(j));
  grid.write("x_A", std::span<const double>(xs), {xs.size()});
  grid.write("y_A", std::span<const double>(ys), {ys.size()});
  grid.attr("x0_A", g.x0);
  grid.attr("y0_A", g.y0);
  grid.attr("dx_A", g.dx);
  grid.attr("dy_A", g.dy);
  grid.attr("nx", static_cast<std::int64_t>(g.nx));
  grid.attr("ny", static_cast<std::int64_t>(g.ny));
  grid.attr("periodic", static_cast<std::int64_t>(g.periodic));
}

void write_run(io::h5::Node& parent, const std::string& name, const MeasuredRun& r) {
  const RunMeasurement& m = r.m;
  const WrinkleMetrics& w = m.wrinkles;
  const SheetState& sh = r.run.sheet;
  const scenario::Scenario& s = r.run.scenario;
  const Grid& g = m.field.grid;
  const std::vector<std::uint64_t> shape{static_cast<std::uint64_t>(g.ny),
                                         static_cast<std::uint64_t>(g.nx)};
  io::h5::Node run = parent.create_group(name);
  run.attr("label", sh.label);
  run.attr("model", sh.model);
  run.attr("source", sh.source);
  run.attr("step", static_cast<std::int64_t>(sh.step));
  run.attr("coordinates", sh.coordinates);
  run.attr("triangulation", r.triangulation);
  run.attr("z_conformed_A", m.field.z_conformed_A);
  run.attr("z_conformed_method", r.conformed.method);
  run.attr("threshold_A", w.threshold_A);
  run.attr("sheet_attached", static_cast<std::int64_t>(r.conformed.attached));
  run.attr("lowest_point_A", r.conformed.lowest_A);
  run.write("height_A", std::span<const double>(m.field.h), shape);
  run.attr("unit", std::string_view("angstrom"), "height_A");
  run.attr("description", std::string_view("h = z - z_conformed; NaN outside the sheet"),
           "height_A");
  const auto valid = valid_mask(m.field.h);
  run.write("valid", std::span<const std::uint8_t>(valid), shape);
  run.write("delaminated", std::span<const std::uint8_t>(w.delaminated), shape);
  run.write("caps", std::span<const std::uint8_t>(w.caps), shape);
  run.write("skeleton", std::span<const std::int32_t>(w.skeleton), shape);
  run.attr("description",
           std::string_view("ridge index + 1 on skeleton cells, -1 on junctions, 0 elsewhere"),
           "skeleton");
  run.write("nucleus_region", std::span<const std::int32_t>(w.nucleus_region), shape);
  if (m.field.has_stress) {
    run.write("stress_trace_GPa", std::span<const double>(m.field.trace_GPa), shape);
    run.write("sigma_zz_GPa", std::span<const double>(m.field.szz_GPa), shape);
    run.attr("atom_volume_A3", sh.atom_volume_A3);
    run.attr("atom_volume", sh.atom_volume_note);
  }
  {
    io::h5::Node rg = run.create_group("ridges");
    const std::size_t R = w.ridges.size();
    std::vector<double> length, hmax, hmean, fwhm, angle, start, end;
    std::vector<std::int32_t> ends, offsets{0}, ci, cj;
    for (const Ridge& q : w.ridges) {
      length.push_back(q.length_nm);
      hmax.push_back(q.max_height_A);
      hmean.push_back(q.mean_height_A);
      fwhm.push_back(q.fwhm_nm);
      angle.push_back(q.angle_deg);
      start.insert(start.end(), {q.start_A[0] / 10, q.start_A[1] / 10});
      end.insert(end.end(), {q.end_A[0] / 10, q.end_A[1] / 10});
      ends.insert(ends.end(), {q.particle[0], q.particle[1]});
      for (const auto& c : q.cells) {
        ci.push_back(c[0]);
        cj.push_back(c[1]);
      }
      offsets.push_back(static_cast<std::int32_t>(ci.size()));
    }
    rg.write("length_nm", std::span<const double>(length), {R});
    rg.write("max_height_A", std::span<const double>(hmax), {R});
    rg.write("mean_height_A", std::span<const double>(hmean), {R});
    rg.write("fwhm_nm", std::span<const double>(fwhm), {R});
    rg.write("angle_deg", std::span<const double>(angle), {R});
    rg.write("start_nm", std::span<const double>(start), {R, 2});
    rg.write("end_nm", std::span<const double>(end), {R, 2});
    rg.write("particle_at_ends", std::span<const std::int32_t>(ends), {R, 2});
    rg.write("cells_i", std::span<const std::int32_t>(ci), {ci.size()});
    rg.write("cells_j", std::span<const std::int32_t>(cj), {cj.size()});
    rg.write("cells_offset", std::span<const std::int32_t>(offsets), {offsets.size()});
  }
  {
    io::h5::Node pg = run.create_group("particles");
    const std::size_t P = s.particles.size();
    std::vector<double> centers, diameters;
    for (const auto& p : s.particles) {
      centers.insert(centers.end(), {p.center_nm.x, p.center_nm.y});
      diameters.push_back(p.diameter_nm);
    }
    std::vector<std::int32_t> rpp(w.ridges_per_particle.begin(), w.ridges_per_particle.end()),
        pairs;
    for (const auto& q : w.joined_pairs) pairs.insert(pairs.end(), {q[0], q[1]});
    pg.write("center_nm", std::span<const double>(centers), {P, 2});
    pg.write("diameter_nm", std::span<const double>(diameters), {P});
    pg.write("ridges", std::span<const std::int32_t>(rpp), {P});
    pg.write("joined_pairs", std::span<const std::int32_t>(pairs), {w.joined_pairs.size(), 2});
  }
  {
    io::h5::Node ng = run.create_group("nuclei");
    const std::size_t K = w.nuclei.size();
    std::vector<double> mu, nu, nus, xi, base, tip;
    std::vector<std::int32_t> grown;
    for (const NucleusResult& n : w.nuclei) {
      mu.push_back(n.mu_nm);
      nu.push_back(n.nu_nm);
      nus.push_back(n.nu_signed_nm);
      xi.push_back(n.xi_nm);
      base.insert(base.end(), {n.base_x_A / 10, n.base_y_A / 10});
      tip.insert(tip.end(), {n.tip_x_A / 10, n.tip_y_A / 10});
      grown.push_back(n.grown ? 1 : 0);
    }
    ng.write("mu_nm", std::span<const double>(mu), {K});
    ng.write("nu_nm", std::span<const double>(nu), {K});
    ng.write("nu_signed_nm", std::span<const double>(nus), {K});
    ng.write("xi_nm", std::span<const double>(xi), {K});
    ng.write("base_nm", std::span<const double>(base), {K, 2});
    ng.write("tip_nm", std::span<const double>(tip), {K, 2});
    ng.write("grown", std::span<const std::int32_t>(grown), {K});
    ng.attr("joined", static_cast<std::int64_t>(w.nuclei_joined));
  }
  {
    io::h5::Node pr = run.create_group("profiles");
    for (const Profile& p : m.profiles) write_profile(pr, p);
  }
  if (m.stress.available && m.stress.ridge >= 0) {
    io::h5::Node sl = run.create_group("stress_slices");
    write_profile(sl, m.stress.along);
    write_profile(sl, m.stress.across);
  }
  run.write_string("metrics_json", metrics_json_text(r));
}

// ---------------------------------------------------------------------------------------------
// CSV

std::string csv_num(double v) { return std::isfinite(v) ? fmt::format("{:.10g}", v) : ""; }

std::string ridges_csv(const std::vector<const MeasuredRun*>& runs) {
  std::string s =
      "run,ridge,length_nm,max_height_A,mean_height_A,fwhm_nm,angle_deg,start_x_nm,start_y_nm,end_"
      "x_nm,end_y_nm,"
      "particle_start,particle_end\n";
  for (const MeasuredRun* r : runs)
    for (std::size_t k = 0; k < r->m.wrinkles.ridges.size(); ++k) {
      const Ridge& q = r->m.wrinkles.ridges[k];
      s += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{}\n", r->m.label, k,
                       csv_num(q.length_nm), csv_num(q.max_height_A), csv_num(q.mean_height_A),
                       csv_num(q.fwhm_nm), csv_num(q.angle_deg), csv_num(q.start_A[0] / 10),
                       csv_num(q.start_A[1] / 10), csv_num(q.end_A[0] / 10),
                       csv_num(q.end_A[1] / 10), q.particle[0], q.particle[1]);
    }
  return s;
}

std::string particles_csv(const std::vector<const MeasuredRun*>& runs) {
  std::string s = "run,particle,x_nm,y_nm,diameter_nm,ridges,joined_with\n";
  for (const MeasuredRun* r : runs) {
    const auto& P = r->run.scenario.particles;
    for (std::size_t k = 0; k < P.size(); ++k) {
      std::vector<int> with;
      for (const auto& q : r->m.wrinkles.joined_pairs) {
        if (q[0] == static_cast<int>(k)) with.push_back(q[1]);
        if (q[1] == static_cast<int>(k)) with.push_back(q[0]);
      }
      s +=
          fmt::format("{},{},{},{},{},{},{}\n", r->m.label, k, P[k].center_nm.x, P[k].center_nm.y,
                      P[k].diameter_nm, r->m.wrinkles.ridges_per_particle[k], fmt::join(with, " "));
    }
  }
  return s;
}

std::string nuclei_csv(const std::vector<const MeasuredRun*>& runs) {
  std::string s =
      "run,nucleus,grown,mu_nm,nu_nm,nu_signed_nm,xi_nm,mu_over_nu,base_x_nm,base_y_nm,tip_x_nm,"
      "tip_y_nm,joined\n";
  for (const MeasuredRun* r : runs)
    for (std::size_t k = 0; k < r->m.wrinkles.nuclei.size(); ++k) {
      const NucleusResult& n = r->m.wrinkles.nuclei[k];
      s += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{}\n", r->m.label, k, n.grown ? 1 : 0,
                       csv_num(n.mu_nm), csv_num(n.nu_nm), csv_num(n.nu_signed_nm),
                       csv_num(n.xi_nm), csv_num(n.nu_nm > 0 ? n.mu_nm / n.nu_nm : kNaN),
                       csv_num(n.base_x_A / 10), csv_num(n.base_y_A / 10), csv_num(n.tip_x_A / 10),
                       csv_num(n.tip_y_A / 10), r->m.wrinkles.nuclei_joined ? 1 : 0);
    }
  return s;
}

/// Profiles side by side: one row per sample, one h (and trace) column per run.
std::string profiles_csv(const std::vector<const MeasuredRun*>& runs) {
  std::string s = "profile,s_nm,x_nm,y_nm";
  for (const MeasuredRun* r : runs) s += fmt::format(",h_A:{0},trace_GPa:{0}", r->m.label);
  s += "\n";
  const auto& ref = runs.front()->m.profiles;
  for (std::size_t p = 0; p < ref.size(); ++p)
    for (std::size_t k = 0; k < ref[p].s_nm.size(); ++k) {
      s += fmt::format("{},{},{},{}", ref[p].line.name, csv_num(ref[p].s_nm[k]),
                       csv_num(ref[p].x_nm[k]), csv_num(ref[p].y_nm[k]));
      for (const MeasuredRun* r : runs) {
        const auto& q = r->m.profiles[p];
        s += fmt::format(",{},{}", csv_num(q.h_A[k]), csv_num(q.trace_GPa[k]));
      }
      s += "\n";
    }
  return s;
}

std::string stress_csv(const std::vector<const MeasuredRun*>& runs) {
  std::string s = "run,slice,s_nm,x_nm,y_nm,h_A,trace_GPa\n";
  for (const MeasuredRun* r : runs) {
    if (!r->m.stress.available || r->m.stress.ridge < 0) continue;
    for (const Profile* p : {&r->m.stress.along, &r->m.stress.across})
      for (std::size_t k = 0; k < p->s_nm.size(); ++k)
        s += fmt::format("{},{},{},{},{},{},{}\n", r->m.label, p->line.name, csv_num(p->s_nm[k]),
                         csv_num(p->x_nm[k]), csv_num(p->y_nm[k]), csv_num(p->h_A[k]),
                         csv_num(p->trace_GPa[k]));
  }
  return s;
}

}  // namespace delam::compare::detail
