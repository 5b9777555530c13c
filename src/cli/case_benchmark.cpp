#include "cli/case_benchmark.hpp"

#include <chrono>
#include <omp.h>

#include "analysis/measurements.hpp"
#include "cli/peak_memory.hpp"
#include "core/rng.hpp"
#include "io/case_file.hpp"
#include "process/simulation.hpp"
#include "process/stage.hpp"

namespace tamp::cli {

CaseBenchResult run_case_benchmark(const std::string& case_file,
                                   const std::vector<std::string>& overrides, int threads) {
  const io::Model model = io::load_case(case_file, overrides);
  omp_set_num_threads(threads > 0 ? threads : model.simulation.threads);
  analysis::DieWalls die;
  engine::World world = process::build_world(model, die);
  Rng rng(model.simulation.seed);
  std::vector<std::string> warnings;
  process::StageContext ctx{world, model, die, rng, 0.0, warnings};
  CaseBenchResult out;
  // The stages as run_case drives them (the same state they read: the smallest punch gap under
  // load, the peak pressure, the loaded compact's radius), without rows, snapshots or checks.
  for (const io::Stage& spec : model.stages) {
    auto stage = process::make_stage(spec);
    ctx.stage_start = world.time();
    stage->begin(ctx);
    world.ensure_forces();
    const engine::Wall& upper = world.walls[die.upper];
    const engine::Wall& lower = world.walls[die.lower];
    StageTiming t;
    t.name = spec.name;
    double contact_steps = 0.0, pair_contact_steps = 0.0;
    world.time_stages(true);
    const std::int64_t rebuilds_before = world.rebuilds();
    const std::int64_t searches_before = world.cell_searches();
    const auto t0 = std::chrono::steady_clock::now();
    while (!stage->done(ctx)) {
      world.advance(); // as run_stages() steps
      ++t.steps;
      double contacts = static_cast<double>(world.touching_pairs());
      pair_contact_steps += contacts;
      for (const auto& w : world.walls) contacts += static_cast<double>(w.contacts);
      contact_steps += contacts;
      const double pressure = upper.force.z / die.punch_area();
      ctx.peak_pressure = std::max(ctx.peak_pressure, pressure);
      if (upper.contacts > 0)
        ctx.min_bed_height = std::min(ctx.min_bed_height, upper.point.z - lower.point.z);
    }
    world.finish_step();
    t.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    t.rebuilds = static_cast<long>(world.rebuilds() - rebuilds_before);
    t.cell_searches = static_cast<long>(world.cell_searches() - searches_before);
    if (spec.name == "press" || spec.name == "hold")
      ctx.loaded_compact_radius = analysis::compact_radius(world.particles);
    const double particle_steps =
        static_cast<double>(world.particles.size()) * static_cast<double>(t.steps);
    t.particle_steps_per_second = t.seconds > 0.0 ? particle_steps / t.seconds : 0.0;
    t.mean_contacts = t.steps > 0 ? contact_steps / static_cast<double>(t.steps) : 0.0;
    t.ns_per_contact_step = contact_steps > 0.0 ? 1e9 * t.seconds / contact_steps : 0.0;
    t.stage_seconds = world.stage_seconds();
    t.pair_ns_per_contact_step =
        pair_contact_steps > 0.0 ? 1e9 * t.stage_seconds.pairs / pair_contact_steps : 0.0;
    t.touching_ns_per_contact_step =
        pair_contact_steps > 0.0
            ? 1e9 * (t.stage_seconds.pairs - t.stage_seconds.candidate_scan) / pair_contact_steps
            : 0.0;
    out.stages.push_back(t);
  }
  out.particles = world.particles.size();
  out.peak_bytes = peak_resident_bytes();
  return out;
}

} // namespace tamp::cli
