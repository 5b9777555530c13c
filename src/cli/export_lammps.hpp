#pragma once
// `tamp export-lammps`: a case as a LAMMPS deck (io/lammps_export.hpp). A die case that fills its
// die first has its fill and settle stages run here, in tamp, and the deck starts from the bed they
// leave (written as a packing file next to the deck), so that any die case exports as it is.
#include <string>
#include <vector>

namespace tamp::cli {

struct ExportRequest {
  std::string case_path, deck, table;
  std::vector<std::string> overrides;
  bool contact_test = false;
  int threads = 0; // for the fill and settle run here
};

// Writes the deck (and, for a case that fills its die, DECK_STEM_fill/ with the run of its fill
// and settle stages and their packing.data). Throws RunError or InputError.
void export_lammps(const ExportRequest& request);

} // namespace tamp::cli
