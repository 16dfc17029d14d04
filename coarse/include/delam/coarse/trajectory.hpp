#pragma once
// The trajectory of a coarse run: frames recorded to an append-only file while the run goes
// (so a killed run can be resumed: the record is cut back to its last checkpoint), and turned
// into H5MD 1.1 (docs/h5md.md) when the run is complete.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "delam/coarse/model.hpp"
#include "delam/coarse/protocol.hpp"

namespace delam::coarse {

/// Frame record: step (int64), time (ps), the observables (energies in eV, max |F|, max
/// displacement), then N positions (A, unwrapped). Native byte order; private to one run.
class TrajectoryRecorder {
 public:
  /// Opens `file` for appending, first cutting it to `keep_bytes` (a resumed run's checkpoint).
  TrajectoryRecorder(std::filesystem::path file, std::size_t particles, std::int64_t keep_bytes);
  ~TrajectoryRecorder();
  TrajectoryRecorder(const TrajectoryRecorder&) = delete;
  TrajectoryRecorder& operator=(const TrajectoryRecorder&) = delete;

  void record(const System& sys, const ChunkStatus& status);
  /// Flush to disk and return the record's length.
  std::int64_t sync();
  std::int64_t last_step() const { return last_step_; }
  const std::filesystem::path& file() const { return file_; }

 private:
  std::filesystem::path file_;
  std::size_t n_;
  std::FILE* out_ = nullptr;
  std::int64_t last_step_ = -1;
};

/// Bytes of one record frame of N particles: step, time, the observables, N positions.
std::int64_t record_frame_bytes(std::size_t particles);

/// One frame of a trajectory record, as TrajectoryRecorder::record wrote it.
struct RecordFrame {
  std::int64_t index = 0;   ///< 0 = the first frame
  std::int64_t frames = 0;  ///< complete frames in the record when it was read
  std::int64_t step = 0;
  double time_ps = 0;
  double potential_eV = 0, max_force_eV_per_A = 0, max_displacement_A = 0;
  std::vector<Vec3> positions;  ///< N, A, unwrapped
};

/// Frame `index` of the record `file` of a run of N particles with timestep dt (ps): 0 is the
/// first, -1 the last complete one (negative counts back from it). A last frame still being
/// written is not counted. Every frame up to the one read must have step >= 0, non-decreasing
/// steps and time = step x dt, so a record of another N or layout is refused (delam::Error).
RecordFrame read_record_frame(const std::filesystem::path& file, std::size_t particles,
                              double timestep_ps, std::int64_t index);

/// Write the H5MD file of a finished run: every recorded frame (positions and observables), then
/// the final state with its per-particle stress as the last frame.
void write_run_h5md(const std::filesystem::path& h5md, const std::filesystem::path& record,
                    const System& sys, const scenario::Scenario& s,
                    const std::vector<Vec3>& final_force, const std::vector<Virial>& final_stress,
                    const ChunkStatus& final_status);

}  // namespace delam::coarse
