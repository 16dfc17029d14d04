#include "delam/coarse/trajectory.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>

#include "delam/common/error.hpp"
#include "delam/common/version.hpp"
#include "delam/io/h5md.hpp"

namespace delam::coarse {
namespace fs = std::filesystem;

namespace {

// The term table's energies, then the potential, max |F| and max displacement.
constexpr int kObservableCount = static_cast<int>(kTerms.size()) + 3;

std::string observable_name(int k) {
  const int terms = static_cast<int>(kTerms.size());
  if (k < terms) return std::string(kTerms[static_cast<std::size_t>(k)].observable);
  return k == terms ? "energy_potential" : k == terms + 1 ? "max_force" : "max_displacement";
}

void observables_of(const ChunkStatus& st, double out[kObservableCount]) {
  const Energies& e = st.energy;
  int k = 0;
  for (const TermInfo& t : kTerms) out[k++] = e.*t.energy;
  out[k++] = e.potential();
  out[k++] = st.max_force;
  out[k++] = st.max_displacement;
}

// Exactly the unit strings of docs/h5md.md.
const char* unit_of(int k) {
  const int terms = static_cast<int>(kTerms.size());
  return k <= terms ? "eV" : k == terms + 1 ? "eV angstrom-1" : "angstrom";
}

// A record frame as TrajectoryRecorder::record writes it: the header (step, time), then the body
// (observables, positions). Each returns false when the stream ran out before the part was read.
bool read_frame_header(std::istream& in, std::int64_t& step, double& time) {
  return static_cast<bool>(in.read(reinterpret_cast<char*>(&step), sizeof step) &&
                           in.read(reinterpret_cast<char*>(&time), sizeof time));
}

bool read_frame_body(std::istream& in, std::size_t n, double obs[kObservableCount], Vec3* x) {
  return static_cast<bool>(
      in.read(reinterpret_cast<char*>(obs), kObservableCount * sizeof(double)) &&
      in.read(reinterpret_cast<char*>(x), static_cast<std::streamsize>(n * sizeof(Vec3))));
}

}  // namespace

std::int64_t record_frame_bytes(std::size_t particles) {
  return static_cast<std::int64_t>(sizeof(std::int64_t) + sizeof(double) +
                                   kObservableCount * sizeof(double) + particles * sizeof(Vec3));
}

RecordFrame read_record_frame(const fs::path& file, std::size_t particles, double timestep_ps,
                              std::int64_t index) {
  std::error_code ec;
  const auto size = fs::file_size(file, ec);
  if (ec)
    throw Error(
        fmt::format("{}: cannot read the trajectory record: {}", file.string(), ec.message()));
  const std::int64_t frame_bytes = record_frame_bytes(particles);
  RecordFrame out;
  out.frames = static_cast<std::int64_t>(size) / frame_bytes;
  if (out.frames == 0)
    throw Error(fmt::format("{}: no complete frame ({} bytes; one frame of {} particles is {})",
                            file.string(), size, particles, frame_bytes));
  out.index = index < 0 ? out.frames + index : index;
  if (out.index < 0 || out.index >= out.frames)
    throw Error(fmt::format("{}: frame {} not there ({} complete frames: 0..{}, or -1..-{})",
                            file.string(), index, out.frames, out.frames - 1, out.frames));
  std::ifstream in(file, std::ios::binary);
  double obs[kObservableCount];
  out.positions.resize(particles);
  std::int64_t last = 0;
  for (std::int64_t k = 0; k <= out.index; ++k) {
    in.seekg(static_cast<std::streamoff>(k * frame_bytes));
    const bool read = read_frame_header(in, out.step, out.time_ps);
    const double expected = static_cast<double>(out.step) * timestep_ps;
    if (!read || out.step < last ||
        !(std::abs(out.time_ps - expected) <= 1e-12 * std::max(1.0, std::abs(expected))))
      throw Error(fmt::format(
          "{}: frame {} (step {}, t {} ps) does not fit a record of {} particles at dt = {} ps: "
          "not this run's record, or another layout",
          file.string(), k, out.step, out.time_ps, particles, timestep_ps));
    last = out.step;
  }
  if (!read_frame_body(in, particles, obs, out.positions.data()))
    throw Error(fmt::format("{}: frame {} could not be read", file.string(), out.index));
  const int terms = static_cast<int>(kTerms.size());
  out.potential_eV = obs[terms];
  out.max_force_eV_per_A = obs[terms + 1];
  out.max_displacement_A = obs[terms + 2];
  for (const Vec3& p : out.positions)
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw Error(fmt::format("{}: frame {} (step {}) has a non-finite position", file.string(),
                              out.index, out.step));
  return out;
}

TrajectoryRecorder::TrajectoryRecorder(fs::path file, std::size_t particles,
                                       std::int64_t keep_bytes)
    : file_(std::move(file)), n_(particles) {
  std::error_code ec;
  if (keep_bytes > 0) {
    // The checkpoint says how much of the record it covers: that much must be there, in whole
    // frames (step, time, observables, positions), or the trajectory before it is lost.
    const std::int64_t frame_bytes = record_frame_bytes(particles);
    const auto size = fs::exists(file_, ec) ? static_cast<std::int64_t>(fs::file_size(file_, ec))
                                            : std::int64_t{-1};
    if (size < 0)
      throw Error(fmt::format("{}: trajectory record missing; the checkpoint needs {} bytes of it",
                              file_.string(), keep_bytes));
    if (size < keep_bytes || keep_bytes % frame_bytes != 0)
      throw Error(fmt::format(
          "{}: truncated or corrupted trajectory record: {} bytes, the checkpoint needs {} ({} x "
          "{}-byte frame); cannot resume",
          file_.string(), size, keep_bytes, keep_bytes / frame_bytes, frame_bytes));
  }
  if (fs::exists(file_, ec)) fs::resize_file(file_, static_cast<std::uintmax_t>(keep_bytes), ec);
  out_ = std::fopen(file_.c_str(), keep_bytes > 0 ? "ab" : "wb");
  if (!out_)
    throw Error(fmt::format("{}: cannot write the trajectory record: {}", file_.string(),
                            std::strerror(errno)));
}

TrajectoryRecorder::~TrajectoryRecorder() {
  if (out_) std::fclose(out_);
}

void TrajectoryRecorder::record(const System& sys, const ChunkStatus& st) {
  const double time = static_cast<double>(sys.step) * sys.model.timestep;
  double obs[kObservableCount];
  observables_of(st, obs);
  bool ok = std::fwrite(&sys.step, sizeof sys.step, 1, out_) == 1 &&
            std::fwrite(&time, sizeof time, 1, out_) == 1 &&
            std::fwrite(obs, sizeof obs, 1, out_) == 1 &&
            std::fwrite(sys.state.x.data(), sizeof(Vec3), n_, out_) == n_;
  if (!ok)
    throw Error(
        fmt::format("{}: trajectory write failed: {}", file_.string(), std::strerror(errno)));
  last_step_ = sys.step;
}

std::int64_t TrajectoryRecorder::sync() {
  if (std::fflush(out_) != 0 || ::fsync(::fileno(out_)) != 0)
    throw Error(
        fmt::format("{}: trajectory flush failed: {}", file_.string(), std::strerror(errno)));
  return static_cast<std::int64_t>(std::ftell(out_));
}

void write_run_h5md(const fs::path& h5md, const fs::path& record, const System& sys,
                    const scenario::Scenario& s, const std::vector<Vec3>& final_force,
                    const std::vector<Virial>& final_stress, const ChunkStatus& final_status) {
  io::H5mdHeader header;
  header.creator_version = std::string(version());
  header.ids = sys.ids;
  header.box.periodic_xy = sys.model.box.periodic_xy;
  header.box.lx = sys.model.box.lx();
  header.box.ly = sys.model.box.ly();
  header.scenario_toml = s.text;
  header.model = "coarse";
  header.extra = {{"scenario_name", s.name},
                  {"scenario_fnv1a64", fmt::format("{:016x}", s.source_hash)}};
  io::H5mdWriter writer(h5md, header);
  const std::size_t n = sys.state.x.size();
  std::vector<Vec3> x(n);
  std::ifstream in(record, std::ios::binary);
  auto frame = [&](std::int64_t step, double time, const double* obs, const Vec3* pos) {
    writer.append_position(step, time, pos);
    for (int k = 0; k < kObservableCount; ++k)
      writer.append_observable(observable_name(k), step, time, obs[k], unit_of(k));
  };
  std::int64_t step = -1;
  double time = 0, obs[kObservableCount];
  while (in.peek() != std::char_traits<char>::eof()) {
    if (!read_frame_header(in, step, time) || !read_frame_body(in, n, obs, x.data()))
      throw Error(fmt::format("{}: truncated trajectory record", record.string()));
    if (step == sys.step)
      break;  // the final state is written below, with its velocities and stress
    frame(step, time, obs, x.data());
  }
  const double t_end = static_cast<double>(sys.step) * sys.model.timestep;
  observables_of(final_status, obs);
  frame(sys.step, t_end, obs, sys.state.x.data());
  // No velocity/force elements: MDAnalysis' H5MDReader expects them at every position frame;
  // the final velocities are in final.data, the final forces in final.dump.
  (void)final_force;
  writer.write_stress(sys.step, t_end, final_stress.data());
  writer.close();
}

}  // namespace delam::coarse
