#pragma once
// The files of an atomistic run directory: data file, potentials, LAMMPS deck, setup description.
#include <filesystem>
#include <string>

#include "delam/atomistic/setup.hpp"

namespace delam::atomistic {

/// File names inside an atomistic run directory.
struct RunFiles {
  static constexpr const char* input = "in.atomistic.lmp";  ///< the protocol; run this
  static constexpr const char* system = "system.lmp";  ///< units, styles, data, groups, computes
  static constexpr const char* substrate = "substrate.lmp";  ///< model A wall / model B bookkeeping
  static constexpr const char* start_data = "start.data";
  static constexpr const char* setup = "setup.json";
  static constexpr const char* airebo = "CH.airebo";
  static constexpr const char* tersoff = "SiC_CSi.tersoff";
  static constexpr const char* log = "log.lammps";
  static constexpr const char* trajectory = "traj.dump";
  static constexpr const char* final_dump = "final.dump";
  static constexpr const char* final_data = "final.data";
  static constexpr const char* summary = "summary.json";
  static constexpr const char* slurm = "job.slurm";
};

/// "scenario NAME (FILE, fnv1a64 HASH)", for file headers.
std::string scenario_origin(const scenario::Scenario& s);

/// The command that runs the deck, as written into every header.
std::string run_command(const std::string& dir_name);

/// Write the data file (atom_style atomic; types 1 = C, 2 = Si; box of AtomisticSetup) in large
/// formatted chunks, atomically. The title line carries scenario, delam version and the run
/// command. Streamed rather than io::format_lammps_data, which needs an io::LammpsData copy and
/// the whole text in memory: for the paper's 4 M-atom model B that is ~0.5 GB more (72-byte
/// DataAtom records plus ~0.2 GB of text). Coordinates use fmt's shortest round-trip form.
void write_data_file(const std::filesystem::path& file, const AtomisticSetup& setup,
                     const std::string& title);

/// Refuse an AIREBO potential file that cannot be what LAMMPS' pair airebo reads: not a readable
/// regular file of at most kMaxPotentialFileBytes, empty, or whose first non-comment token is not
/// a number (its first parameter). Throws delam::InputError naming the file (and line). LAMMPS
/// checks the rest when it reads it.
void check_airebo_file(const std::filesystem::path& file);

/// The Tersoff file of model B: the entries of `stock` (Debian's SiC.tersoff, Tersoff 1989) with
/// the C-C-C entry's A = B = 0, so that tersoff adds nothing to C-C (AIREBO's job) but keeps C
/// neighbours in the C-Si bond order under hybrid/overlay. Throws delam::InputError naming the
/// file if it cannot be read or lacks one of the eight C/Si entries.
std::string derived_tersoff_file(const std::filesystem::path& stock);

/// system.lmp, substrate.lmp and in.atomistic.lmp for the setup (see the comments they carry).
/// `dir_name`: the run directory as the user will see it (for the run command in the headers).
std::string format_system_lmp(const scenario::Scenario& s, const AtomisticSetup& setup,
                              const std::string& dir_name = "DIR");
std::string format_substrate_lmp(const scenario::Scenario& s, const AtomisticSetup& setup,
                                 const std::string& dir_name = "DIR");
std::string format_protocol_lmp(const scenario::Scenario& s, const AtomisticSetup& setup,
                                const std::string& dir_name);

/// setup.json: format "delam-atomistic-setup" version 1 (frame, lattice, box, spheres, counts,
/// protocol criteria), for the comparison layer and for people.
std::string format_setup_json(const scenario::Scenario& s, const AtomisticSetup& setup);

}  // namespace delam::atomistic
