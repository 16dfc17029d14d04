// Internal to delam_compare: the HDF5 groups and CSV tables of a measurement, written by
// run_measure and run_compare (report.cpp).
#pragma once

#include <string>
#include <vector>

#include "delam/compare/grid.hpp"
#include "delam/compare/report.hpp"
#include "delam/io/hdf5.hpp"

namespace delam::compare::detail {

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
