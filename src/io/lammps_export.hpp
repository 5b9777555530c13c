#pragma once
// `tamp export-lammps`: LAMMPS input decks for a tamp case, run with pair_style tamp
// (lammps/, docs/lammps.md), so the same case runs in both engines.
#include <string>

#include "io/model.hpp"

namespace tamp::io {

// The [contact_test] of the case as a two-atom LAMMPS deck: atom 1 held still, atom 2 driven
// along x through the same overlap path, step for step, at the same time step; each step's
// overlap [m], normal force [N] (on atom 2, repulsive positive) and tangential force magnitude
// [N] go to `table` as CSV. `case_path` is the case file pair_style tamp reads.
// Throws RunError for what the deck cannot express (a sphere-wall test, a collision).
std::string lammps_contact_test_deck(const Model& model, const std::string& case_path,
                                     const std::string& table);

// The die case as a LAMMPS deck: its packing (powder.packing_file, itself a LAMMPS data file) read
// as it is, the die's cylinder and both punch faces as fix tamp/wall, gravity, velocity Verlet
// (nve/sphere) at the case's time step, and each press stage at a constant speed to its target
// position, its punch starting just above the bed (start_gap) as tamp starts it. Each step's time
// [s], upper punch position [m] and force of the bed on it [N] go to `table` as CSV.
// Throws RunError for what the deck cannot express yet (another stage, a servo or a profile, a
// periodic box, mass scaling).
std::string lammps_die_deck(const Model& model, const std::string& case_path,
                            const std::string& table);

} // namespace tamp::io
