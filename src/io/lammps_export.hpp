#pragma once
// `tamp export-lammps`: LAMMPS input decks for a tamp case, run with pair_style tamp
// (lammps/, docs/lammps.md), so the same case runs in both engines.
#include <string>
#include <vector>

#include "io/model.hpp"

namespace tamp::io {

// The [contact_test] of the case as a LAMMPS deck: two atoms (atom 1 held still, atom 2 driven
// along x), or for a sphere-wall test one atom driven along z against a fix tamp/wall plane,
// through the same overlap path, step for step, at the same time step; each step's overlap [m],
// normal force [N] (repulsive positive) and tangential force magnitude [N] go to `table` as CSV.
// `case_path` is the case file pair_style tamp reads, with the `overrides` (KEY=VALUE, as `tamp run
// --set`) the model was loaded with. Throws RunError for what the deck cannot express (a
// collision).
std::string lammps_contact_test_deck(const Model& model, const std::string& case_path,
                                     const std::vector<std::string>& overrides,
                                     const std::string& table);

// The die case as a LAMMPS deck: its packing (powder.packing_file, itself a LAMMPS data file) read
// as it is, the die's cylinder and both punch faces as fix tamp/wall, gravity, velocity Verlet
// (nve/sphere) at the case's time step, and its process: press stages of the upper punch (at a
// speed or along a profile; to a position, a force or a pressure; with the servo approach),
// hold stages (position or pressure control), release, eject and relax stages, each ended by the
// conditions tamp's stage looks at before every step, the punch starting just above the bed
// (start_gap) as tamp starts it. Each step's time [s], stage, both punches' positions [m] and the
// forces of the bed on them [N] go to `table` as CSV (the columns of tamp's timeseries.csv).
// Throws RunError for what the deck cannot express (fill and settle, the strength tests, the lower
// punch's presses, a periodic box, mass scaling).
// Stages before `first_stage` are left out: they made the packing (cli/export_lammps.cpp runs a
// case's fill and settle in tamp).
std::string lammps_die_deck(const Model& model, const std::string& case_path,
                            const std::vector<std::string>& overrides, const std::string& table,
                            std::size_t first_stage = 0);

// Throws the RunError of lammps_die_deck for the first stage from `first_stage` on that the deck
// cannot run, before anything is run to make the packing.
void check_lammps_stages(const Model& model, std::size_t first_stage);

} // namespace tamp::io
