#pragma once
// The trajectory of a coarse run: frames recorded to an append-only file while the run goes
// (so a killed run can be resumed: the record is cut back to its last checkpoint), and turned
// into H5MD 1.1 (docs/h5md.md) when the run is complete.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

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

/// Write the H5MD file of a finished run: every recorded frame (positions and observables), then
/// the final state with its per-particle stress as the last frame.
void write_run_h5md(const std::filesystem::path& h5md, const std::filesystem::path& record,
                    const System& sys, const scenario::Scenario& s,
                    const std::vector<Vec3>& final_force, const std::vector<Virial>& final_stress,
                    const ChunkStatus& final_status);

}  // namespace delam::coarse
