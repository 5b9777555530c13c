#pragma once
// Initial particles from a plain text file: one particle per line, "id type diameter density x y z"
// (SI units), the Atoms section of a LAMMPS/LIGGGHTS data file as shared/peers/dump2pack.py writes
// it. Lines before "Atoms" (a data-file header) are skipped when an "Atoms" line is present.
#include <string>
#include <vector>

#include "core/diagnostics.hpp"
#include "io/model.hpp"

namespace tamp::io {

std::vector<PackedParticle> read_packing(const std::string& path, Diagnostics& diag);

} // namespace tamp::io
