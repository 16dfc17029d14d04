#pragma once
// Coarse-grained systems to and from LAMMPS files, and the exported LAMMPS deck of the model.
#include <filesystem>
#include <string>

#include "delam/coarse/model.hpp"
#include "delam/io/lammps_data.hpp"

namespace delam::coarse {

/// The system as a LAMMPS data file (atom_style molecular, one bond and one improper type):
/// periodic sheets are wrapped into the box with image flags, open sheets get a box that holds
/// every particle. Velocities are written when any is non-zero.
io::LammpsData to_lammps_data(const System& sys, const std::string& title);

/// A system from a data file read under a scenario's model: positions, velocities and topology
/// from the file (particles in id order), every parameter from the scenario. Groups and spring
/// anchors come from the file's positions, as LAMMPS sets them after read_data.
/// Throws delam::InputError (naming `file`) if the file cannot carry the model.
System system_from_data(const scenario::Scenario& s, const io::LammpsData& data,
                        const std::string& file);

/// Files written by export_lammps_deck, relative to its directory.
struct DeckFiles {
  static constexpr const char* data = "sheet.data";
  static constexpr const char* model = "model.lmp";
  static constexpr const char* input = "in.coarse.lmp";
};

/// The coarse model as a LAMMPS deck (the paper's own implementation): sheet.data, model.lmp
/// (units, styles, groups, fixes, computes; reads ${data}) and in.coarse.lmp (the damped protocol
/// with the paper's stop criterion; writes traj.dump, final.data, log.lammps). Runs unmodified
/// with `lmp -in in.coarse.lmp` or `mpirun -np N lmp -in in.coarse.lmp` from the directory.
/// `dir_name` is the directory as the user will see it (for the run command in the headers).
void write_lammps_deck(const scenario::Scenario& s, const System& sys,
                       const std::filesystem::path& dir, const std::string& dir_name);

/// The model.lmp text alone (for tests that drive LAMMPS with their own run commands).
std::string format_model_lmp(const scenario::Scenario& s, const System& sys);

}  // namespace delam::coarse
