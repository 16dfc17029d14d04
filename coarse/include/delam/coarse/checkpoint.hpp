#pragma once
// Checkpoints of coarse runs: everything needed to continue bit for bit after a kill (even
// kill -9). Binary, little-endian, versioned: magic "DELAMCKP", format version, a checksum.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "delam/common/vec3.hpp"

namespace delam::coarse {

struct Checkpoint {
  static constexpr std::uint32_t kVersion = 1;
  std::uint64_t scenario_hash = 0;    ///< the scenario file's fnv1a64: resume refuses another
  std::string integrator;             ///< "damped", "fast" or "fire"
  std::string phase;                  ///< integrator-specific stage ("damped", "minimize", ...)
  std::int64_t step = 0;              ///< LAMMPS-style timestep counter
  std::int64_t chunks = 0;            ///< criterion chunks done
  double last_max_displacement = 0;   ///< A
  double elapsed_seconds = 0;         ///< wall time spent before this checkpoint
  std::vector<double> scalars;        ///< integrator state (e.g. FIRE dt, alpha, counters)
  std::vector<Vec3> x, v;             ///< positions (A, unwrapped), velocities (A/ps)
  std::int64_t trajectory_bytes = 0;  ///< length of the run's trajectory record at this point
};

/// Write atomically (temporary name, fsync, rename): a kill leaves the previous checkpoint whole.
void write_checkpoint(const std::filesystem::path& file, const Checkpoint& c);
/// Read and verify (magic, version, sizes, checksum); throws delam::InputError naming the file.
Checkpoint read_checkpoint(const std::filesystem::path& file);
/// Refuses (delam::InputError naming `file`) a checkpoint that cannot continue this run: of
/// another scenario (scenario_hash), another integrator ("damped", "fast", "fire") or another
/// particle count.
void check_checkpoint_matches(const Checkpoint& c, const std::filesystem::path& file,
                              std::uint64_t scenario_hash, std::string_view integrator,
                              std::size_t particles);

}  // namespace delam::coarse
