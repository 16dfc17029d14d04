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

/// Files of the continuation written into a coarse run directory, relative to it.
struct ContinueFiles {
  static constexpr const char* input = "continue.lmp";
  static constexpr const char* start_data = "start.data";
  static constexpr const char* model = "model.lmp";
  static constexpr const char* state = "continue.dump";
};

/// Continue a finished run in LAMMPS with exactly its system: start.data (the run's start
/// state: the edge group, nucleus groups and fix spring/self anchors are defined from it, as in
/// the run), model.lmp, continue.dump (the final positions, image flags and velocities, %.17g,
/// timestep = final.step) read over it with read_dump, and continue.lmp, whose `run 0` prints
/// "delam-continue step N bond .. improper .. wall .. indent .. adhesion .. edge .. nuclei ..
/// potential .. kinetic .. max_force .." (eV; max |F| of the potential terms in eV/A: fix
/// viscous's -gamma v taken back out) and then runs ${steps} more steps (-var steps N).
/// final.data alone would define groups and anchors from the final positions.
void write_continuation(const scenario::Scenario& s, const System& start, const System& final_state,
                        const std::filesystem::path& dir, const std::string& dir_name);

/// The model.lmp text alone (for tests that drive LAMMPS with their own run commands).
std::string format_model_lmp(const scenario::Scenario& s, const System& sys);

}  // namespace delam::coarse
