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

/// The manifest without what differs between two runs of one study besides their results'
/// timing: wall times, start and finish times, pids, hosts and the invocations list.
nlohmann::json without_timings(nlohmann::json manifest);

}  // namespace delam::study
