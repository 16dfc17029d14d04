#pragma once
// DIR/manifest.json of a study (format "delam-study", version 1): written atomically after every
// change of a step's status, read by --resume, `delam report` and the Slurm collect task.
#include <filesystem>
#include <nlohmann/json.hpp>

namespace delam::study {

/// Read and check format and version; throws delam::InputError naming the file otherwise.
nlohmann::json read_study_manifest(const std::filesystem::path& file);
/// Write atomically (temporary file + rename).
void write_study_manifest(const std::filesystem::path& file, const nlohmann::json& manifest);

/// The manifest without what differs between two runs of one study besides their results'
/// timing: wall times, start and finish times, pids, hosts and the invocations list.
nlohmann::json without_timings(nlohmann::json manifest);

}  // namespace delam::study
