#include "delam/io/h5md.hpp"

#include <fmt/format.h>
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>

#include "delam/common/error.hpp"
#include "delam/io/hdf5.hpp"

namespace delam::io {
namespace fs = std::filesystem;

namespace {

/// A time-dependent H5MD element: step int64[F], time float64[F], value float64[F][inner...].
struct Series {
  hid_t group = -1, step = -1, time = -1, value = -1;
  std::vector<hsize_t> inner;  ///< shape of one frame
  hsize_t frames = 0;
  std::int64_t last_step = 0;
  bool started = false;
  bool shared_clock = false;  ///< step and time are hard links to another element's (box/edges)

  void close() {
    for (hid_t* h : {&step, &time, &value})
      if (*h >= 0) {
        H5Dclose(*h);
        *h = -1;
      }
    if (group >= 0) H5Gclose(group);
    group = -1;
  }
};

hid_t extendible(hid_t loc, const char* name, hid_t type, const std::vector<hsize_t>& inner,
                 hsize_t chunk_frames) {
  std::vector<hsize_t> dims{0}, maxd{H5S_UNLIMITED}, chunk{chunk_frames};
  for (hsize_t d : inner) {
    dims.push_back(d);
    maxd.push_back(d);
    chunk.push_back(d);
  }
  hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), maxd.data());
  hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data());
  hid_t d = H5Dcreate2(loc, name, type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  H5Pclose(dcpl);
  H5Sclose(space);
  return d;
}

void set_string_attr(hid_t obj, const char* name, std::string_view value) {
  hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  H5Tset_cset(type, H5T_CSET_UTF8);
  hid_t space = H5Screate(H5S_SCALAR);
  const std::string v(value);
  const char* p = v.c_str();
  hid_t a = H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, type, &p);
  H5Aclose(a);
  H5Sclose(space);
  H5Tclose(type);
}

void append_rows(hid_t d, hid_t memtype, const std::vector<hsize_t>& inner, hsize_t index,
                 const void* data) {
  std::vector<hsize_t> dims{index + 1}, start{index}, count{1};
  for (hsize_t k : inner) {
    dims.push_back(k);
    start.push_back(0);
    count.push_back(k);
  }
  H5Dset_extent(d, dims.data());
  hid_t fspace = H5Dget_space(d);
  H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
  hid_t mspace = H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr);
  herr_t st = H5Dwrite(d, memtype, mspace, fspace, H5P_DEFAULT, data);
  H5Sclose(mspace);
  H5Sclose(fspace);
  if (st < 0) throw Error("H5MD: cannot append a frame");
}

}  // namespace

struct H5mdWriter::Impl {
  hid_t file = -1, particles = -1, box = -1, observables = -1;
  std::size_t n = 0;
  H5mdBox box_info;
  std::map<std::string, Series, std::less<>> series;  ///< by path relative to the file root

  /// The element `key` (created at first use). With `clock_of`, its step and time are hard links
  /// to that element's datasets (H5MD 1.1: box/edges "must" share the position's step and time,
  /// as hard links, when both are stored), and append() writes only its value.
  Series& element(const std::string& key, hid_t parent, const std::string& name,
                  const std::vector<hsize_t>& inner, const char* unit,
                  std::string_view time_unit = "ps", const Series* clock_of = nullptr) {
    auto it = series.find(key);
    if (it != series.end()) return it->second;
    Series s;
    s.inner = inner;
    s.group = H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (s.group < 0) throw Error(fmt::format("H5MD: cannot create element {}", key));
    hsize_t per_frame = 1;
    for (hsize_t d : inner) per_frame *= d;
    const hsize_t chunk = std::max<hsize_t>(
        1, std::min<hsize_t>(1024, (1u << 20) / 8 / std::max<hsize_t>(per_frame, 1)));
    if (clock_of) {
      if (H5Lcreate_hard(clock_of->group, "step", s.group, "step", H5P_DEFAULT, H5P_DEFAULT) < 0 ||
          H5Lcreate_hard(clock_of->group, "time", s.group, "time", H5P_DEFAULT, H5P_DEFAULT) < 0)
        throw Error(fmt::format("H5MD: cannot link the step and time of {}", key));
      s.step = H5Dopen2(s.group, "step", H5P_DEFAULT);
      s.time = H5Dopen2(s.group, "time", H5P_DEFAULT);
      s.shared_clock = true;
    } else {
      s.step = extendible(s.group, "step", H5T_STD_I64LE, {}, 1024);
      s.time = extendible(s.group, "time", H5T_IEEE_F64LE, {}, 1024);
    }
    s.value = extendible(s.group, "value", H5T_IEEE_F64LE, inner, chunk);
    if (s.step < 0 || s.time < 0 || s.value < 0)
      throw Error(fmt::format("H5MD: cannot create datasets of {}", key));
    if (!clock_of) set_string_attr(s.time, "unit", time_unit);
    if (unit && *unit) set_string_attr(s.value, "unit", unit);
    return series.emplace(key, s).first->second;
  }

  void append(Series& s, std::int64_t step, double time, const double* values,
              const std::string& key) {
    if (s.started && step < s.last_step)
      throw Error(fmt::format("H5MD: {} frames must have non-decreasing steps ({} after {})", key,
                              step, s.last_step));
    if (!s.shared_clock) {
      append_rows(s.step, H5T_NATIVE_INT64, {}, s.frames, &step);
      append_rows(s.time, H5T_NATIVE_DOUBLE, {}, s.frames, &time);
    }
    append_rows(s.value, H5T_NATIVE_DOUBLE, s.inner, s.frames, values);
    ++s.frames;
    s.last_step = step;
    s.started = true;
  }

  void close_all() {
    for (auto& [k, s] : series) s.close();
    series.clear();
    for (hid_t* g : {&observables, &box, &particles})
      if (*g >= 0) {
        H5Gclose(*g);
        *g = -1;
      }
    if (file >= 0) {
      H5Fclose(file);
      file = -1;
    }
  }
};

H5mdWriter::H5mdWriter(fs::path path, const H5mdHeader& h)
    : impl_(std::make_unique<Impl>()), path_(std::move(path)) {
  if (h.ids.empty())
    throw Error(fmt::format("{}: H5MD file needs at least one particle", path_.string()));
  temp_ = path_;
  temp_ += fmt::format(".tmp-{}", ::getpid());
  h5::quiet_hdf5_errors();
  Impl& m = *impl_;
  m.n = h.ids.size();
  m.box_info = h.box;
  m.file = H5Fcreate(temp_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (m.file < 0) throw Error(fmt::format("{}: cannot create H5MD file", path_.string()));
  try {
    write_header(h);
  } catch (...) {
    m.close_all();
    std::error_code ec;
    fs::remove(temp_, ec);
    throw;
  }
}

void H5mdWriter::write_header(const H5mdHeader& h) {
  Impl& m = *impl_;
  {
    h5::Node root(H5Gopen2(m.file, "/", H5P_DEFAULT), temp_.string(), "/");
    h5::Node meta = root.create_group("h5md");
    meta.attr("version", std::vector<std::int64_t>{1, 1});
    h5::Node author = meta.create_group("author");
    author.attr("name", h.author);
    h5::Node creator = meta.create_group("creator");
    creator.attr("name", std::string_view("delam"));
    creator.attr("version", h.creator_version);

    h5::Node params = root.create_group("parameters/delam");
    params.attr("format", std::string_view("delam-h5md"));
    params.attr("format_version", static_cast<std::int64_t>(kH5mdFormatVersion));
    params.attr("model", h.model);
    params.attr("scenario", h.scenario_toml);
    for (const auto& [k, v] : h.extra) params.attr(k, v);

    h5::Node sheet = root.create_group("particles/sheet");
    sheet.write("id", std::span<const std::int64_t>(h.ids), {h.ids.size()});
    h5::Node box = sheet.create_group("box");
    box.attr("dimension", static_cast<std::int64_t>(3));
    if (h.box.periodic_xy) {
      if (!(h.box.lx > 0 && h.box.ly > 0 && h.box.lz_vacuum > 0))
        throw Error(
            fmt::format("{}: periodic H5MD box needs positive lx, ly, lz_vacuum", path_.string()));
      box.attr("boundary", std::vector<std::string>{"periodic", "periodic", "periodic"});
      box.attr("delam_boundary", std::vector<std::string>{"periodic", "periodic", "none"});
    } else {
      box.attr("boundary", std::vector<std::string>{"none", "none", "none"});
      box.attr("delam_boundary", std::vector<std::string>{"none", "none", "none"});
    }
  }
  m.particles = H5Gopen2(m.file, "/particles/sheet", H5P_DEFAULT);
  m.box = H5Gopen2(m.particles, "box", H5P_DEFAULT);
}

H5mdWriter::~H5mdWriter() {
  if (impl_ && impl_->file >= 0) {
    impl_->close_all();
    std::error_code ec;
    fs::remove(temp_, ec);
  }
}

std::size_t H5mdWriter::particles() const { return impl_->n; }

void H5mdWriter::append_position(std::int64_t step, double time_ps, const Vec3* x) {
  Impl& m = *impl_;
  if (m.file < 0) throw Error(fmt::format("{}: H5MD writer is closed", path_.string()));
  const hsize_t n = m.n;
  Series& s = m.element("position", m.particles, "position", {n, 3}, "angstrom");
  static_assert(sizeof(Vec3) == 3 * sizeof(double));
  m.append(s, step, time_ps, &x[0].x, "position");
  if (m.box_info.periodic_xy) {
    // The box matrix (rows = edge vectors): H5MD allows a D-vector or a DxD matrix, and
    // MDAnalysis' H5MDReader understands only the matrix.
    Series& e = m.element("box/edges", m.box, "edges", {3, 3}, "angstrom", "ps", &s);
    const double edges[9] = {m.box_info.lx, 0, 0, 0, m.box_info.ly, 0, 0, 0, m.box_info.lz_vacuum};
    m.append(e, step, time_ps, edges, "box/edges");
  }
}

void H5mdWriter::append_velocity(std::int64_t step, double time_ps, const Vec3* v) {
  Impl& m = *impl_;
  // MDAnalysis' H5MDReader knows "Angstrom ps-1" (not the lower-case spelling).
  Series& s = m.element("velocity", m.particles, "velocity", {m.n, 3}, "Angstrom ps-1");
  m.append(s, step, time_ps, &v[0].x, "velocity");
}

void H5mdWriter::append_force(std::int64_t step, double time_ps, const Vec3* f) {
  Impl& m = *impl_;
  // MDAnalysis' H5MDReader refuses to open a file whose force unit it does not know (it has no
  // eV), even with convert_units=False; so forces are stored in kJ mol-1 Angstrom-1.
  Series& s = m.element("force", m.particles, "force", {m.n, 3}, "kJ mol-1 Angstrom-1");
  std::vector<double> converted(3 * m.n);
  for (std::size_t i = 0; i < m.n; ++i) {
    converted[3 * i] = f[i].x * kEvToKjPerMol;
    converted[3 * i + 1] = f[i].y * kEvToKjPerMol;
    converted[3 * i + 2] = f[i].z * kEvToKjPerMol;
  }
  m.append(s, step, time_ps, converted.data(), "force");
}

void H5mdWriter::append_observable(std::string_view name, std::int64_t step, double time_ps,
                                   double value, std::string_view unit) {
  Impl& m = *impl_;
  if (name.empty() || name.find('/') != std::string_view::npos)
    throw Error(fmt::format("H5MD: bad observable name \"{}\"", name));
  if (m.observables < 0) {
    m.observables = H5Gcreate2(m.file, "observables", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (m.observables < 0) throw Error("H5MD: cannot create /observables");
  }
  const std::string key = "observables/" + std::string(name);
  const std::string u(unit);
  Series& s = m.element(key, m.observables, std::string(name), {}, u.c_str());
  m.append(s, step, time_ps, &value, key);
}

void H5mdWriter::write_stress(std::int64_t step, double time_ps, const std::array<double, 6>* st) {
  Impl& m = *impl_;
  Series& s = m.element("stress", m.particles, "stress", {m.n, 6}, "bar angstrom3");
  static_assert(sizeof(std::array<double, 6>) == 6 * sizeof(double));
  m.append(s, step, time_ps, st[0].data(), "stress");
}

void H5mdWriter::close() {
  Impl& m = *impl_;
  if (m.file < 0) throw Error(fmt::format("{}: H5MD writer closed twice", path_.string()));
  if (m.series.find("position") == m.series.end())
    throw Error(fmt::format("{}: H5MD file has no position frame", path_.string()));
  const bool flushed = H5Fflush(m.file, H5F_SCOPE_GLOBAL) >= 0;
  m.close_all();
  std::error_code ec;
  if (flushed) fs::rename(temp_, path_, ec);
  if (!flushed || ec) {
    fs::remove(temp_, ec);
    throw Error(fmt::format("{}: H5MD file could not be written completely", path_.string()));
  }
}

// ---------------------------------------------------------------------------------------------

namespace {

/// Read frame `index` of a [F][inner...] float64 dataset.
std::vector<double> read_frame_rows(const h5::Node& g, const std::string& name, hsize_t index,
                                    std::vector<hsize_t>* shape) {
  hid_t d = H5Dopen2(g.id(), name.c_str(), H5P_DEFAULT);
  if (d < 0)
    throw InputError(g.file(), 0, fmt::format("HDF5 dataset {} is missing", g.child_path(name)));
  try {
    h5::require_stored(d, g.file(), g.child_path(name));
  } catch (...) {
    H5Dclose(d);
    throw;
  }
  hid_t fspace = H5Dget_space(d);
  const int rank = H5Sget_simple_extent_ndims(fspace);
  std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 0)));
  if (rank > 0) H5Sget_simple_extent_dims(fspace, dims.data(), nullptr);
  if (rank < 1 || index >= dims[0]) {
    H5Sclose(fspace);
    H5Dclose(d);
    throw InputError(g.file(), 0, fmt::format("{} has no frame {}", g.child_path(name), index));
  }
  std::vector<hsize_t> start(dims.size(), 0), count = dims;
  start[0] = index;
  count[0] = 1;
  H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
  hid_t mspace = H5Screate_simple(static_cast<int>(count.size()), count.data(), nullptr);
  hsize_t total = 1;
  for (std::size_t k = 1; k < count.size(); ++k) total *= count[k];
  std::vector<double> out(total);
  herr_t st = H5Dread(d, H5T_NATIVE_DOUBLE, mspace, fspace, H5P_DEFAULT, out.data());
  H5Sclose(mspace);
  H5Sclose(fspace);
  H5Dclose(d);
  if (st < 0)
    throw InputError(g.file(), 0,
                     fmt::format("cannot read frame {} of {}", index, g.child_path(name)));
  if (shape) shape->assign(dims.begin(), dims.end());
  return out;
}

}  // namespace

H5mdFrame read_h5md_frame(const fs::path& path, std::int64_t frame) {
  h5::Node root = h5::open_file(path);
  const std::string file = path.string();
  H5mdFrame out;
  out.file = file;
  if (!root.exists("h5md") || !root.has_attr("version", "h5md"))
    throw InputError(file, 0, "not an H5MD file (no /h5md version attribute)");
  const auto version = root.attr_ints("version", "h5md");
  if (version.size() != 2 || version[0] != 1)
    throw InputError(file, 0, "h5md.version", fmt::format("{}", fmt::join(version, ".")),
                     "unsupported H5MD version (delam reads 1.x)");
  if (!root.exists("parameters/delam"))
    throw InputError(file, 0, "not a delam H5MD file (no /parameters/delam)");
  h5::Node params = root.group("parameters/delam");
  const std::string format = params.attr_string("format");
  if (format != "delam-h5md")
    throw InputError(file, 0, "format", format, "expected \"delam-h5md\"");
  const auto fv = params.attr_ints("format_version");
  if (fv.size() != 1 || fv[0] != kH5mdFormatVersion)
    throw InputError(
        file, 0, "format_version", fv.empty() ? "?" : std::to_string(fv[0]),
        fmt::format("unsupported delam H5MD version (this delam reads {})", kH5mdFormatVersion));
  out.model = params.attr_string("model");
  out.scenario_toml = params.attr_string("scenario");
  if (root.has_attr("version", "h5md/creator"))
    out.creator_version = root.attr_string("version", "h5md/creator");

  h5::Node sheet = root.group("particles/sheet");
  out.ids = sheet.read_ints("id");
  const std::size_t n = out.ids.size();
  h5::Node pos = sheet.group("position");
  std::vector<std::uint64_t> sdims;
  const auto steps = pos.read_ints("step", &sdims);
  const auto times = pos.read_doubles("time");
  out.frames = static_cast<std::int64_t>(steps.size());
  if (out.frames == 0) throw InputError(file, 0, "H5MD file has no position frames");
  const std::int64_t index = frame < 0 ? out.frames + frame : frame;
  if (index < 0 || index >= out.frames)
    throw InputError(file, 0, "frame", std::to_string(frame),
                     fmt::format("the file has {} position frame(s) (0..{}, or -1 = last)",
                                 out.frames, out.frames - 1));
  out.frame = index;
  out.step = steps[static_cast<std::size_t>(index)];
  out.time_ps = times.size() == steps.size() ? times[static_cast<std::size_t>(index)] : 0.0;
  std::vector<hsize_t> shape;
  const auto xv = read_frame_rows(pos, "value", static_cast<hsize_t>(index), &shape);
  if (shape.size() != 3 || shape[1] != n || shape[2] != 3)
    throw InputError(
        file, 0,
        fmt::format("/particles/sheet/position/value has shape incompatible with {} ids", n));
  out.x.resize(n);
  for (std::size_t i = 0; i < n; ++i) out.x[i] = {xv[3 * i], xv[3 * i + 1], xv[3 * i + 2]};
  for (const Vec3& p : out.x)
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw InputError(file, 0, fmt::format("non-finite position in frame {}", index));

  const auto boundary = sheet.attr_strings("delam_boundary", "box");
  out.box.periodic_xy =
      boundary.size() == 3 && boundary[0] == "periodic" && boundary[1] == "periodic";
  if (out.box.periodic_xy) {
    h5::Node edges = sheet.group("box/edges");
    const auto ev = read_frame_rows(edges, "value", 0, nullptr);
    if (ev.size() == 3) {
      out.box.lx = ev[0];
      out.box.ly = ev[1];
      out.box.lz_vacuum = ev[2];
    } else if (ev.size() == 9) {
      if (ev[1] != 0 || ev[2] != 0 || ev[3] != 0 || ev[5] != 0 || ev[6] != 0 || ev[7] != 0)
        throw InputError(file, 0,
                         "/particles/sheet/box/edges: only rectangular boxes are supported");
      out.box.lx = ev[0];
      out.box.ly = ev[4];
      out.box.lz_vacuum = ev[8];
    } else {
      throw InputError(file, 0, "/particles/sheet/box/edges/value must be [F][3] or [F][3][3]");
    }
  }
  if (sheet.exists("stress")) {
    h5::Node st = sheet.group("stress");
    const auto ssteps = st.read_ints("step");
    std::optional<std::size_t> pick;
    for (std::size_t k = 0; k < ssteps.size(); ++k)
      if (ssteps[k] == out.step) pick = k;
    if (pick) {
      const auto sv = read_frame_rows(st, "value", *pick, &shape);
      if (shape.size() != 3 || shape[1] != n || shape[2] != 6)
        throw InputError(file, 0, "/particles/sheet/stress/value has the wrong shape");
      out.stress.resize(n);
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t c = 0; c < 6; ++c) out.stress[i][c] = sv[6 * i + c];
      out.stress_step = ssteps[*pick];
    }
  }
  return out;
}

}  // namespace delam::io
