// Internal to delam_compare: the HDF5 groups, CSV tables, figures and report lines of a
// measurement, shared by run_measure (report.cpp) and run_compare (compare_runs.cpp).
#pragma once

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "delam/compare/grid.hpp"
#include "delam/compare/report.hpp"
#include "delam/io/hdf5.hpp"

namespace delam::compare::detail {

/// A JSON number, null for NaN/inf.
inline nlohmann::json num(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

/// One progress line to log (nullptr: quiet), flushed.
inline void log_line(std::ostream* log, const std::string& s) {
  if (log) {
    *log << s << '\n';
    log->flush();
  }
}

/// The figures of a measure.h5 / compare.h5 (plots.py `mode`: "measure" or "compare") into
/// dir; throws with plots.py's last line when it fails.
void make_plots(const std::string& mode, const std::filesystem::path& h5,
                const std::filesystem::path& dir, std::ostream* log);

/// One run's summary lines for the report: the height field and the wrinkle metrics.
void print_summary(std::ostream& out, const MeasuredRun& r);

/// The grid group of a measure/compare file: origin, spacing (A), nx, ny, periodic.
void write_grid(io::h5::Node& root, const Grid& g);
/// One run's group `name` under parent: its height field, masks, ridges, particles, nuclei,
/// profiles, stress and metrics.json text.
void write_run(io::h5::Node& parent, const std::string& name, const MeasuredRun& r);
/// A CSV number: %.10g, empty for NaN/inf.
std::string csv_num(double v);
/// The CSV tables, one row per ridge / particle / nucleus / profile sample / stress-slice
/// sample of every run (lengths nm, heights A, stress GPa).
std::string ridges_csv(const std::vector<const MeasuredRun*>& runs);
std::string particles_csv(const std::vector<const MeasuredRun*>& runs);
std::string nuclei_csv(const std::vector<const MeasuredRun*>& runs);
std::string profiles_csv(const std::vector<const MeasuredRun*>& runs);
std::string stress_csv(const std::vector<const MeasuredRun*>& runs);

}  // namespace delam::compare::detail
