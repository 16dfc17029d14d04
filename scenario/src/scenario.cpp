#include "delam/scenario/scenario.hpp"

#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <utility>

#include "delam/common/error.hpp"
#include "delam/common/input_file.hpp"
#include "delam/scenario/lattice.hpp"
#include "delam/scenario/toml_reader.hpp"
#include "particle_field.hpp"

namespace delam::scenario {

std::uint64_t fnv1a64(std::string_view bytes) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::string_view builtin_two_particles_toml() {
  return R"(# Built-in default scenario: the paper's two-particle test case at reduced size.
schema = 1
name = "two-particles"
description = "40 x 40 nm monolayer, open edges, two 8 nm particles 15 nm apart"

[sheet]
size_nm = [40.0, 40.0]
layers = 1
boundary = "open"

[[particles]]
center_nm = [-7.5, 0.0]
diameter_nm = 8.0

[[particles]]
center_nm = [7.5, 0.0]
diameter_nm = 8.0
)";
}

double lj_carbons_per_particle(const Scenario& s) {
  const double d = s.atomistic.bond_length, a = s.coarse.lattice;
  const double rho = 4 / (3 * std::sqrt(3.0) * d * d);  // graphene atoms per A^2
  return s.sheet.layers * rho * (std::sqrt(3.0) / 2) * a * a;
}

LjAdhesion lj_adhesion_defaults(const Scenario& s) {
  const LjWallParams& lj = s.atomistic.lj;
  return {lj.epsilon * lj_carbons_per_particle(s), lj.sigma, lj.cutoff};
}

namespace {

Vec2 read_vec2(TomlTable& t, std::string_view key) {
  auto v = t.numbers(key, 2);
  return {v[0], v[1]};
}

void positive(TomlTable& t, std::string_view key, double v) {
  if (!(v > 0)) t.fail(key, "must be positive");
}

void read_sheet(TomlTable t, Scenario& s) {
  s.sheet.size_nm = read_vec2(t, "size_nm");
  if (!(s.sheet.size_nm.x > 0 && s.sheet.size_nm.y > 0))
    t.fail("size_nm", "sizes must be positive");
  std::int64_t layers = t.integer("layers", 1);
  if (layers < 1 || layers > 1000) t.fail("layers", "must be an integer from 1 to 1000");
  s.sheet.layers = static_cast<int>(layers);
  s.sheet.boundary = static_cast<Boundary>(t.choice("boundary", {"open", "periodic"}, 0));
  t.finish();
}

void read_coarse(TomlTable& t, CoarseParams& c) {
  auto pos = [&](std::string_view key, double& field) {
    field = t.number(key, field);
    positive(t, key, field);
  };
  auto nonneg = [&](std::string_view key, double& field) {
    field = t.number(key, field);
    if (field < 0) t.fail(key, "must not be negative");
  };
  pos("coarsening", c.coarsening);
  if (!(c.coarsening >= 1.0 / 64 && c.coarsening <= 64))
    t.fail("coarsening", "must be from 1/64 to 64 (the lattice spacing is coarsening x lattice)");
  pos("lattice", c.lattice);
  pos("mass", c.mass);
  pos("k_stretch", c.k_stretch);
  nonneg("k_bend", c.k_bend);
  c.bending_kernel = static_cast<BendingKernel>(t.choice("bending_kernel", {"lammps", "exact"}, 0));
  c.adhesion = static_cast<AdhesionKind>(t.choice("adhesion", {"constant", "lj"}, 0));
  if (c.adhesion == AdhesionKind::lj) {
    if (t.has("adhesion_force"))
      t.fail("adhesion_force", "applies to adhesion = \"constant\" only (adhesion = \"lj\")");
    // NaN: not given; resolved from [atomistic.lj] once that table is read.
    for (auto [key, field] : {std::pair{"adhesion_lj_epsilon", &c.adhesion_lj_epsilon},
                              std::pair{"adhesion_lj_sigma", &c.adhesion_lj_sigma},
                              std::pair{"adhesion_lj_cutoff", &c.adhesion_lj_cutoff}}) {
      *field = t.number(key, std::numeric_limits<double>::quiet_NaN());
      if (!std::isnan(*field)) positive(t, key, *field);
    }
    if (!std::isnan(c.adhesion_lj_sigma) && !std::isnan(c.adhesion_lj_cutoff) &&
        c.adhesion_lj_cutoff <= std::pow(2.0, 1.0 / 6.0) * c.adhesion_lj_sigma)
      t.fail("adhesion_lj_cutoff", "must exceed the LJ minimum 2^(1/6) adhesion_lj_sigma");
  } else {
    for (const char* key : {"adhesion_lj_epsilon", "adhesion_lj_sigma", "adhesion_lj_cutoff"})
      if (t.has(key)) t.fail(key, "applies to adhesion = \"lj\" only (adhesion = \"constant\")");
  }
  nonneg("adhesion_force", c.adhesion_force);
  if (c.adhesion == AdhesionKind::lj) c.adhesion_force = 0;  // switched off
  // The constant adhesion pulls the sheet down on its own; an approach stage only means
  // something for the lj wall, whose short range a sheet starting above the particles never feels.
  if (c.adhesion != AdhesionKind::lj && t.has("approach_force"))
    t.fail("approach_force", "applies to adhesion = \"lj\" only (adhesion = \"constant\")");
  nonneg("approach_force", c.approach_force);
  pos("wall_epsilon", c.wall_epsilon);
  pos("wall_cutoff", c.wall_cutoff);
  pos("indent_k", c.indent_k);
  nonneg("edge_spring_k", c.edge_spring_k);
  nonneg("edge_band_nm", c.edge_band_nm);
  nonneg("damping", c.damping);
  pos("timestep", c.timestep);
  nonneg("start_gap", c.start_gap);
  c.snapshot_interval = t.integer("snapshot_interval", c.snapshot_interval);
  if (c.snapshot_interval < 1) t.fail("snapshot_interval", "must be at least 1");
  pos("displacement_tolerance", c.displacement_tolerance);
  c.max_steps = t.integer("max_steps", c.max_steps);
  if (c.max_steps < 0) t.fail("max_steps", "must not be negative");
  pos("stress_area", c.stress_area);
  pos("layer_thickness", c.layer_thickness);
  t.finish();
}

void read_atomistic(TomlTable t, AtomisticParams& a) {
  a.model = static_cast<AtomisticModel>(t.choice("model", {"A", "B"}, 0));
  auto pos = [](TomlTable& tab, std::string_view key, double& field) {
    field = tab.number(key, field);
    positive(tab, key, field);
  };
  auto nonneg = [](TomlTable& tab, std::string_view key, double& field) {
    field = tab.number(key, field);
    if (field < 0) tab.fail(key, "must not be negative");
  };
  auto steps = [](TomlTable& tab, std::string_view key, std::int64_t& field, std::int64_t min) {
    field = tab.integer(key, field);
    if (field < min) tab.fail(key, fmt::format("must be an integer of at least {}", min));
  };
  pos(t, "bond_length", a.bond_length);
  if (a.bond_length < 1.0 || a.bond_length > 2.0)
    t.fail("bond_length", "must be between 1 and 2 A (graphene C-C distance)");
  a.particle_rotation_deg = t.number("particle_rotation_deg", a.particle_rotation_deg);

  const char* model_name = to_string(a.model);
  if (auto lj = t.table("lj")) {
    if (a.model != AtomisticModel::lj_wall)
      t.fail("lj", fmt::format("[atomistic.lj] applies to model \"A\" only (model = \"{}\")",
                               model_name));
    pos(*lj, "epsilon", a.lj.epsilon);
    pos(*lj, "sigma", a.lj.sigma);
    pos(*lj, "cutoff", a.lj.cutoff);
    if (a.lj.cutoff <= std::pow(2.0, 1.0 / 6.0) * a.lj.sigma)
      lj->fail("cutoff", "must exceed the LJ minimum 2^(1/6) sigma");
    lj->finish();
  }
  if (auto si = t.table("silicon")) {
    if (a.model != AtomisticModel::silicon)
      t.fail("silicon",
             fmt::format("[atomistic.silicon] applies to model \"B\" only (model = \"{}\")",
                         model_name));
    pos(*si, "lattice", a.silicon.lattice);
    pos(*si, "thickness_nm", a.silicon.thickness_nm);
    if (a.silicon.thickness_nm * kAngstromPerNm < a.silicon.lattice)
      si->fail("thickness_nm", "the slab must be at least one lattice constant thick");
    nonneg(*si, "margin_nm", a.silicon.margin_nm);
    pos(*si, "max_strain", a.silicon.max_strain);
    si->finish();
  }
  auto& p = a.protocol;
  p.contact_distance = a.model == AtomisticModel::lj_wall ? 2.0 * a.lj.sigma : 3.0;
  if (auto pr = t.table("protocol")) {
    nonneg(*pr, "minimize_energy_tolerance", p.minimize_energy_tolerance);
    nonneg(*pr, "minimize_force_tolerance", p.minimize_force_tolerance);
    steps(*pr, "minimize_max_iterations", p.minimize_max_iterations, 1);
    nonneg(*pr, "start_gap", p.start_gap);
    pos(*pr, "approach_velocity", p.approach_velocity);
    pos(*pr, "temperature", p.temperature);
    pos(*pr, "thermostat_tau", p.thermostat_tau);
    pos(*pr, "timestep", p.timestep);
    steps(*pr, "seed", p.seed, 1);
    if (p.seed > 900000000) pr->fail("seed", "must be below 900000000 (LAMMPS velocity seed)");
    nonneg(*pr, "press_force", p.press_force);
    pos(*pr, "contact_distance", p.contact_distance);
    pos(*pr, "contact_fraction", p.contact_fraction);
    if (p.contact_fraction > 1) pr->fail("contact_fraction", "must be at most 1");
    pos(*pr, "particle_clearance", p.particle_clearance);
    if (p.particle_clearance < 1)
      pr->fail("particle_clearance", "must be at least 1 (in particle radii)");
    steps(*pr, "check_interval", p.check_interval, 1);
    steps(*pr, "contact_max_steps", p.contact_max_steps, 0);
    nonneg(*pr, "damping", p.damping);
    steps(*pr, "motion_interval", p.motion_interval, 1);
    pos(*pr, "motion_tolerance", p.motion_tolerance);
    steps(*pr, "relax_max_steps", p.relax_max_steps, 0);
    steps(*pr, "dump_interval", p.dump_interval, 1);
    if (p.damping == 0 && p.relax_max_steps > 0)
      pr->fail("damping", "stage (iv) needs viscous damping (or set relax_max_steps = 0)");
    pr->finish();
  }
  t.finish();
}

void read_scalar(TomlTable t, ScalarParams& c) {
  auto pos = [&](std::string_view key, double& field) {
    field = t.number(key, field);
    positive(t, key, field);
  };
  auto nonneg = [&](std::string_view key, double& field) {
    field = t.number(key, field);
    if (field < 0) t.fail(key, "must not be negative");
  };
  pos("lattice_nm", c.lattice_nm);
  nonneg("bending", c.bending);
  nonneg("tension", c.tension);
  if (c.bending == 0 && c.tension == 0)
    t.fail("tension", "bending and tension cannot both be zero (the sheet would have no rigidity)");
  nonneg("adhesion_k", c.adhesion_k);
  pos("contact_kappa", c.contact_kappa);
  nonneg("z_star_nm", c.z_star_nm);
  nonneg("pressure", c.pressure);
  c.max_iterations = t.integer("max_iterations", c.max_iterations);
  if (c.max_iterations < 1 || c.max_iterations > 1000000)
    t.fail("max_iterations", "must be an integer from 1 to 1000000");
  t.finish();
}

/// Particle centre rotated about the sheet centre by `deg` degrees, nm.
Vec2 rotated(const Vec2& c, double deg) {
  const double th = deg * std::numbers::pi / 180.0, cs = std::cos(th), sn = std::sin(th);
  return {cs * c.x - sn * c.y, sn * c.x + cs * c.y};
}

/// In-plane distance between two points, minimum image across periodic seams.
double distance(const Vec2& a, const Vec2& b, const SheetLattice& lat) {
  double dx = (a.x - b.x) * kAngstromPerNm, dy = (a.y - b.y) * kAngstromPerNm;
  if (lat.periodic) {
    dx -= lat.size_x() * std::round(dx / lat.size_x());
    dy -= lat.size_y() * std::round(dy / lat.size_y());
  }
  return std::hypot(dx, dy) / 10.0;
}

void check_particle(TomlTable& t, const Particle& p, const SheetLattice& lat) {
  double hx = lat.size_x() / 20.0, hy = lat.size_y() / 20.0;  // half sizes, nm
  double r = p.diameter_nm / 2;
  bool inside = lat.periodic
                    ? (std::abs(p.center_nm.x) <= hx && std::abs(p.center_nm.y) <= hy)
                    : (std::abs(p.center_nm.x) + r <= hx && std::abs(p.center_nm.y) + r <= hy);
  if (!inside)
    t.fail("center_nm", fmt::format("particle (diameter {} nm) is off the {:.2f} x {:.2f} nm sheet",
                                    p.diameter_nm, 2 * hx, 2 * hy));
}

/// A sphere must fit on the sheet: on a periodic sheet one wider than the box would overlap its
/// own images (open sheets also check the footprint against the edges, check_particle).
void check_diameter(TomlTable& t, std::string_view key, double diameter_nm,
                    const SheetLattice& lat) {
  const double lx = lat.size_x() / 10, ly = lat.size_y() / 10;
  if (diameter_nm >= std::min(lx, ly))
    t.fail(key, fmt::format("a particle {} nm across does not fit on the {:.2f} x {:.2f} nm sheet "
                            "({})",
                            diameter_nm, lx, ly,
                            lat.periodic ? "on a periodic sheet it would overlap its own images"
                                         : "its footprint would cross the edges"));
}

/// The coarse lattice the sheet and coarse.lattice define, counted in floating point before any
/// integer is formed: refused beyond kMaxCoarseParticles, naming the key that sets it, the count
/// and the memory it would take.
void check_lattice_size(const Scenario& s, TomlTable& sheet, std::optional<TomlTable>& coarse) {
  const double limit = static_cast<double>(kMaxCoarseParticles);
  // Why a lattice of spacing `a` is too large ("" when it is not). Each side alone must fit too:
  // a 1e9 x 1e-3 nm strip has few particles but a row count beyond int (coarse_lattice would
  // overflow before its 4 x 4 check).
  auto too_large = [&](double a) -> std::string {
    const double rows = a * std::sqrt(3.0) / 2;
    const Vec2 size = s.sheet.size_A();
    const double count = (size.x / a) * (size.y / rows);
    const double longest = std::max(size.x / a, size.y / rows);
    if (!(longest <= limit))
      return fmt::format(
          "the coarse lattice (a = {} A) would have {:.3g} particles along one "
          "side, more than the limit of {} particles",
          a, longest, kMaxCoarseParticles);
    if (!(count <= limit))
      return fmt::format(
          "the coarse lattice (a = {} A) would have {:.3g} particles (~{} at ~{} bytes each), "
          "more than the limit of {} particles (~{})",
          a, count, format_bytes(count * kCoarseBytesPerParticle), kCoarseBytesPerParticle,
          kMaxCoarseParticles, format_bytes(limit * kCoarseBytesPerParticle));
    return {};
  };
  const double c = s.coarse.coarsening;
  const std::string why = too_large(c * s.coarse.lattice);
  if (why.empty()) return;
  // Name the key that was written when the default spacing would have been fine.
  if (coarse && coarse->has("coarsening") && too_large(s.coarse.lattice).empty())
    coarse->fail("coarsening", why);
  if (coarse && coarse->has("lattice") && too_large(c * CoarseParams{}.lattice).empty())
    coarse->fail("lattice", why);
  sheet.fail("size_nm", why);
}

void check_nucleus(TomlTable& t, const Nucleus& n, const SheetLattice& lat) {
  double dx = n.to_nm.x - n.from_nm.x, dy = n.to_nm.y - n.from_nm.y;
  double len = std::hypot(dx, dy);
  if (!(len > 0)) t.fail("to_nm", "nucleus has zero length (to_nm equals from_nm)");
  double hx = lat.size_x() / 20.0, hy = lat.size_y() / 20.0;
  double px = -dy / len * n.width_nm / 2, py = dx / len * n.width_nm / 2;
  for (int e = 0; e < 2; ++e)
    for (double sgn : {-1.0, 1.0}) {
      const Vec2& end = e == 0 ? n.from_nm : n.to_nm;
      double cx = end.x + sgn * px, cy = end.y + sgn * py;
      if (std::abs(cx) > hx || std::abs(cy) > hy)
        t.fail(e == 0 ? "from_nm" : "to_nm",
               fmt::format(
                   "nucleus corner ({:.3f}, {:.3f}) nm is outside the {:.2f} x {:.2f} nm sheet", cx,
                   cy, 2 * hx, 2 * hy));
    }
}

}  // namespace

const char* to_string(AtomisticModel model) { return model == AtomisticModel::lj_wall ? "A" : "B"; }

Scenario parse_scenario(std::string_view text, const std::string& origin) {
  TomlDocument doc(text, origin);
  TomlTable root = doc.root();
  Scenario s;
  s.source = origin;
  s.source_hash = fnv1a64(text);
  s.text = std::string(text);

  s.schema = static_cast<int>(root.integer("schema"));
  if (s.schema != kSchemaVersion)
    root.fail("schema", fmt::format("unsupported scenario schema (this delam reads schema {})",
                                    kSchemaVersion));
  s.name = root.string("name");
  if (s.name.empty()) root.fail("name", "must not be empty");
  for (char c : s.name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.'))
      root.fail("name", "use only letters, digits, '-', '_' and '.' (it names files)");
  s.description = root.string("description", "");

  auto sheet = root.table("sheet");
  if (!sheet) throw InputError(origin, 0, "sheet: required table [sheet] is missing");
  read_sheet(*sheet, s);
  std::optional<TomlTable> coarse = root.table("coarse");
  if (coarse) read_coarse(*coarse, s.coarse);
  if (auto scalar = root.table("scalar")) read_scalar(*scalar, s.scalar);
  std::optional<TomlTable> atomistic = root.table("atomistic");
  if (atomistic) {
    read_atomistic(*atomistic, s.atomistic);
  } else {
    s.atomistic.protocol.contact_distance = 2.0 * s.atomistic.lj.sigma;
  }

  check_lattice_size(s, *sheet, coarse);
  if (s.coarse.adhesion == AdhesionKind::lj) {
    // Omitted lj keys take model A's wall, resolved here so every model reads the same values.
    const LjAdhesion d = lj_adhesion_defaults(s);
    CoarseParams& c = s.coarse;
    if (std::isnan(c.adhesion_lj_epsilon)) c.adhesion_lj_epsilon = d.epsilon;
    if (std::isnan(c.adhesion_lj_sigma)) c.adhesion_lj_sigma = d.sigma;
    if (std::isnan(c.adhesion_lj_cutoff)) c.adhesion_lj_cutoff = d.cutoff;
    if (c.adhesion_lj_cutoff <= std::pow(2.0, 1.0 / 6.0) * c.adhesion_lj_sigma) {
      const auto coarse_table = root.table("coarse");
      throw InputError(
          origin, coarse_table ? coarse_table->line() : 0,
          fmt::format("coarse.adhesion = \"lj\": cutoff {} A must exceed the LJ "
                      "minimum 2^(1/6) sigma = {:.6g} A",
                      c.adhesion_lj_cutoff, std::pow(2.0, 1.0 / 6.0) * c.adhesion_lj_sigma));
    }
  }

  SheetLattice lat = coarse_lattice(s);
  if (lat.nx < 4 || lat.ny < 4)
    sheet->fail("size_nm", fmt::format("sheet is too small for the {} A lattice (needs at least "
                                       "4 x 4 particles, got {} x {})",
                                       lat.a, lat.nx, lat.ny));
  if (!lat.periodic) {
    double band = s.coarse.edge_band_nm * kAngstromPerNm;
    if (2 * band >= lat.xmax() - lat.xmin() || 2 * band >= lat.ymax() - lat.ymin()) {
      const std::string why = fmt::format(
          "the edge band leaves no interior on the {:.2f} x {:.2f} "
          "nm sheet",
          lat.size_x() / 10, lat.size_y() / 10);
      // Cite the key that was written: edge_band_nm in [coarse], else the sheet size that is too
      // small for the default band.
      if (coarse && coarse->has("edge_band_nm")) coarse->fail("edge_band_nm", why);
      sheet->fail("size_nm", fmt::format("with the default coarse.edge_band_nm = {} nm {}",
                                         s.coarse.edge_band_nm, why));
    }
  }

  std::vector<TomlTable> particle_tables = root.tables("particles");
  if (particle_tables.size() > static_cast<std::size_t>(kMaxListedParticles))
    particle_tables[kMaxListedParticles].fail_table(fmt::format(
        "{} [[particles]] tables: more than the {} a scenario may list (use [particle_field])",
        particle_tables.size(), kMaxListedParticles));
  for (TomlTable& t : particle_tables) {
    Particle p;
    p.center_nm = read_vec2(t, "center_nm");
    p.diameter_nm = t.number("diameter_nm");
    positive(t, "diameter_nm", p.diameter_nm);
    check_diameter(t, "diameter_nm", p.diameter_nm, lat);
    t.finish();
    check_particle(t, p, lat);
    // One layout for every model: the rotation moves the particle, not one model's view of it.
    p.listed_center_nm = p.center_nm;
    const double rotation = s.atomistic.particle_rotation_deg;
    if (rotation != 0) {
      p.center_nm = rotated(p.center_nm, rotation);
      if (lat.periodic) {
        const double lx = lat.size_x() / 10.0, ly = lat.size_y() / 10.0;  // nm
        p.center_nm.x -= lx * std::floor(p.center_nm.x / lx + 0.5);
        p.center_nm.y -= ly * std::floor(p.center_nm.y / ly + 0.5);
      } else {
        const double r = p.diameter_nm / 2;
        if (std::abs(p.center_nm.x) + r > lat.size_x() / 20.0 ||
            std::abs(p.center_nm.y) + r > lat.size_y() / 20.0)
          t.fail("center_nm",
                 fmt::format("rotated by atomistic.particle_rotation_deg = {} the particle "
                             "(diameter {} nm) is off the sheet (at {:.3f}, {:.3f} nm)",
                             rotation, p.diameter_nm, p.center_nm.x, p.center_nm.y));
      }
    }
    s.particles.push_back(p);
  }
  for (std::size_t i = 0; i < s.particles.size(); ++i)
    for (std::size_t j = 0; j < i; ++j) {
      double d = distance(s.particles[i].center_nm, s.particles[j].center_nm, lat);
      if (d < (s.particles[i].diameter_nm + s.particles[j].diameter_nm) / 2)
        particle_tables[i].fail(
            "center_nm", fmt::format("overlaps particles[{}] (centres {:.3f} nm apart)", j, d));
    }

  if (auto field = root.table("particle_field")) {
    ParticleField f;
    f.density_per_um2 = field->number("density_per_um2");
    positive(*field, "density_per_um2", f.density_per_um2);
    f.diameter_nm = field->number("diameter_nm");
    positive(*field, "diameter_nm", f.diameter_nm);
    check_diameter(*field, "diameter_nm", f.diameter_nm, lat);
    std::int64_t seed = field->integer("seed", 1);
    if (seed < 0) field->fail("seed", "must not be negative");
    f.seed = static_cast<std::uint64_t>(seed);
    f.min_separation_nm = field->number("min_separation_nm", f.diameter_nm);
    if (f.min_separation_nm < f.diameter_nm)
      field->fail("min_separation_nm", "must be at least diameter_nm (particles may not overlap)");
    f.margin_nm = field->number("margin_nm", 0.0);
    if (f.margin_nm < 0) field->fail("margin_nm", "must not be negative");
    field->finish();
    s.particle_field = f;
    place_particle_field(*field, f, lat, s.particles);
  }

  for (TomlTable& t : root.tables("nuclei")) {
    Nucleus n;
    n.from_nm = read_vec2(t, "from_nm");
    n.to_nm = read_vec2(t, "to_nm");
    n.width_nm = t.number("width_nm");
    positive(t, "width_nm", n.width_nm);
    n.force = t.number("force", n.force);
    t.finish();
    check_nucleus(t, n, lat);
    s.nuclei.push_back(n);
  }
  root.finish();
  return s;
}

Scenario read_scenario(const std::filesystem::path& file) {
  return parse_scenario(read_input_file(file, "scenario file", kMaxScenarioBytes), file.string());
}

}  // namespace delam::scenario
