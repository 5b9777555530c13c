#pragma once
// `tamp bench --case FILE`: a case's stages timed one by one, without outputs, so the cost of a
// law, a size distribution or a bed size can be compared per particle-step and per contact-step.
#include <string>
#include <vector>

#include "engine/stage_clock.hpp"

namespace tamp::cli {

struct StageTiming {
  std::string name;
  long steps = 0;
  long rebuilds = 0;      // neighbour-list builds
  long cell_searches = 0; // of them, those that searched the cells (engine/two_skin_search.hpp)
  double seconds = 0.0;
  double particle_steps_per_second = 0.0;
  double mean_contacts = 0.0; // touching particle pairs plus wall contacts, per step
  double ns_per_contact_step = 0.0;
  // The pair stage alone per particle-pair contact and step (engine/stage_clock.hpp).
  double pair_ns_per_contact_step = 0.0;
  // Without the candidates' scan: the touching pairs' own work per contact-step.
  double touching_ns_per_contact_step = 0.0;
  engine::StageSeconds stage_seconds; // where the stage's time went
};

struct CaseBenchResult {
  std::size_t particles = 0;
  std::vector<StageTiming> stages;
  std::size_t peak_bytes = 0; // peak resident memory of the process
};

CaseBenchResult run_case_benchmark(const std::string& case_file,
                                   const std::vector<std::string>& overrides, int threads);

} // namespace tamp::cli
