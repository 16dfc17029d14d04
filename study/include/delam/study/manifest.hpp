#pragma once
// DIR/manifest.json of a study (format "delam-study", version 1): written atomically after every
// change of a step's status, read by --resume, `delam report` and the Slurm collect task.
#include <filesystem>
#include <nlohmann/json.hpp>

namespace delam::study {

/// Read (capped at kMaxJsonBytes; a device or FIFO refused) and check format, version and shape
/// (check_study_manifest_shape); throws delam::InputError naming the file otherwise.
nlohmann::json read_study_manifest(const std::filesystem::path& file);
/// The keys every reader indexes have the expected JSON types (study object; cases and
/// comparisons arrays of objects with string names, ids, statuses; steps with strings), and every
/// path the manifest names stays inside the study directory (file's directory): case names and
/// comparison ids are single directory names, properties outputs and step logs/outputs are
/// confined (confined_path). Throws delam::InputError "FILE: KEY = VALUE: why".
void check_study_manifest_shape(const std::filesystem::path& file, const nlohmann::json& manifest);
/// Write atomically (temporary file + rename).
void write_study_manifest(const std::filesystem::path& file, const nlohmann::json& manifest);

/// An exclusive lock on DIR/manifest.lock for a read-merge-write of DIR/manifest.json by one of
/// several processes (Slurm array tasks on several nodes sharing the study directory). A POSIX
/// record lock (fcntl F_SETLKW): NFS clients forward it to the server (NLM / NFSv4 locks), where
/// flock(2) is local to one client on some mounts (local_lock=flock) and unsupported on others
/// (Lustre without -o flock), failing silently when its result is not checked. A lock that cannot
/// be taken is an error, never a silent unlocked write. POSIX locks belong to the process, so the
/// threads of one process must serialize their locks themselves (run_study holds its mutex).
class ManifestLock {
 public:
  explicit ManifestLock(const std::filesystem::path& study_dir);
  ~ManifestLock();
  ManifestLock(const ManifestLock&) = delete;
  ManifestLock& operator=(const ManifestLock&) = delete;

 private:
  int fd_ = -1;
};

/// The manifest without what differs between two runs of one study besides their results'
/// timing: wall times, start and finish times, pids, hosts and the invocations list.
nlohmann::json without_timings(nlohmann::json manifest);

}  // namespace delam::study
