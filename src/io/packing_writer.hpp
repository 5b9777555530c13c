#pragma once
// The bed as a packing file: a LAMMPS data file (atom_style sphere: "id type diameter density x y
// z", SI units) that tamp reads back as powder.packing_file and LAMMPS reads with read_data, so
// that one fill serves many presses, in tamp or in LAMMPS (tamp export-lammps).
#include <string>

#include "engine/particle_store.hpp"

namespace tamp::io {

// Writes every particle as an atom of type 1 with the given material density [kg/m^3]. The box
// holds the particles and the region lo..hi (the die, so that a LAMMPS run of the packing keeps
// every atom that stays in the die), a diameter wider on each side. Spheres of one material only
// (the reader gives every atom the powder's material). Throws RunError when it cannot be written.
void write_packing(const std::string& path, const engine::ParticleStore& particles, double density,
                   const Vec3& lo, const Vec3& hi);

} // namespace tamp::io
