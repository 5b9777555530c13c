#include "cli/export_lammps.hpp"

#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <variant>

#include "core/diagnostics.hpp"
#include "io/case_file.hpp"
#include "io/lammps_export.hpp"
#include "io/packing_file.hpp"
#include "process/simulation.hpp"

namespace tamp::cli {

namespace {

// The stages that build the bed: what the deck cannot run, and tamp runs first.
bool builds_the_bed(const io::Stage& s) {
  return std::holds_alternative<io::FillStage>(s.spec) ||
         std::holds_alternative<io::SettleStage>(s.spec);
}

} // namespace

void export_lammps(const ExportRequest& r) {
  io::Model model = io::load_case(r.case_path, r.overrides);
  std::string deck;
  std::size_t first = 0;
  if (r.contact_test) {
    deck = io::lammps_contact_test_deck(model, r.case_path, r.overrides, r.table);
  } else {
    if (model.powder.packing.empty()) {
      while (first < model.stages.size() && builds_the_bed(model.stages[first])) ++first;
      if (first == 0)
        throw RunError("export-lammps: the die case has neither a powder.packing_file nor fill "
                       "and settle stages to make its bed");
      io::check_lammps_stages(model, first); // refused before the fill is run
      // The fill and settle, in tamp: their run, with the bed it leaves as a packing file.
      io::Model fill = model;
      fill.stages.resize(first);
      fill.output.packing = true;
      const std::filesystem::path deck_path(r.deck);
      process::RunOptions options;
      options.out_dir = (deck_path.parent_path() / (deck_path.stem().string() + "_fill")).string();
      options.force = true;
      options.progress = false;
      options.threads = r.threads;
      const process::RunSummary s = process::run_case(fill, options);
      model.powder.packing_file =
          std::filesystem::absolute(std::filesystem::path(s.out_dir) / "packing.data").string();
      Diagnostics diag;
      model.powder.packing = io::read_packing(model.powder.packing_file, diag);
      if (!diag.ok()) throw InputError(diag);
      fmt::print(
          "tamp export-lammps: {} stage(s) run in tamp to make the bed: {} particles in {}\n",
          first, model.powder.packing.size(), model.powder.packing_file);
    }
    deck = io::lammps_die_deck(model, r.case_path, r.overrides, r.table, first);
  }
  std::ofstream out(r.deck);
  if (!out || !(out << deck)) throw RunError(fmt::format("cannot write '{}'", r.deck));
  fmt::print("tamp export-lammps: the {} of {} as a LAMMPS deck in {}\n",
             r.contact_test ? "[contact_test]" : "die case", r.case_path, r.deck);
}

} // namespace tamp::cli
