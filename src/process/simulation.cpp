#include "process/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fmt/os.h>
#include <omp.h>

#include "core/diagnostics.hpp"
#include "io/progress.hpp"
#include "io/timeseries_writer.hpp"
#include "io/vtk_writer.hpp"
#include "process/stage.hpp"
#include "process/summary_json.hpp"

namespace tamp::process {

namespace fs = std::filesystem;

engine::World build_world(const io::Model& model, analysis::DieWalls& die) {
  engine::EngineSettings settings;
  settings.dt = model.simulation.dt;
  settings.gravity = model.simulation.gravity;
  settings.skin = model.simulation.skin;
  engine::World world(settings, model.materials.size(), model.models, model.model_of_pair);
  const io::Die& d = model.die;

  engine::Wall lower;
  lower.name = "lower_punch";
  lower.shape = engine::WallShape::plane;
  lower.material = d.punch_material;
  lower.point = {0.0, 0.0, 0.0};
  lower.inward = {0.0, 0.0, 1.0};
  lower.disc_radius = d.radius;
  lower.set_motion({}, 0.0);

  engine::Wall cylinder;
  cylinder.name = "die";
  cylinder.shape = engine::WallShape::cylinder_inner;
  cylinder.material = d.wall_material;
  cylinder.radius = d.radius;
  cylinder.set_motion({}, 0.0);

  engine::Wall upper;
  upper.name = "upper_punch";
  upper.shape = engine::WallShape::plane;
  upper.material = d.punch_material;
  upper.point = {0.0, 0.0, d.upper_punch_z.value_or(d.height)};
  upper.inward = {0.0, 0.0, -1.0};
  upper.disc_radius = d.radius;
  upper.set_motion({}, 0.0);

  die.lower = world.walls.size();
  world.add_wall(lower);
  die.die = world.walls.size();
  world.add_wall(cylinder);
  die.upper = world.walls.size();
  world.add_wall(upper);
  die.radius = d.radius;

  const double rho = model.materials[model.powder.material].elastic.density;
  for (const auto& p : model.powder.packing)
    world.add_particle(p.id, p.x, 0.5 * p.diameter, rho, model.powder.material);
  return world;
}

namespace {

void check_containment(const engine::World& w, const analysis::DieWalls& die) {
  const auto& p = w.particles;
  const double lower = w.walls[die.lower].point.z, upper = w.walls[die.upper].point.z;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double rho = std::hypot(p.x[i].x, p.x[i].y);
    const bool escaped = rho > die.radius + p.radius[i] || p.x[i].z < lower - p.radius[i] ||
                         p.x[i].z > upper + p.radius[i] || !std::isfinite(p.x[i].z);
    if (escaped)
      throw RunError(fmt::format(
          "particle {} left the die at t = {:.6g} s (x = {:.4g}, {:.4g}, {:.4g} m; die radius "
          "{:.4g} m, "
          "punches at {:.4g} and {:.4g} m). Likely causes: a time step too large for the contact "
          "stiffness, or a punch moving so fast that particles pass through it",
          p.id[i], w.time(), p.x[i].x, p.x[i].y, p.x[i].z, die.radius, lower, upper));
  }
}

void prepare_output_dir(const std::string& dir, bool force) {
  if (fs::exists(dir) && !fs::is_empty(dir)) {
    if (!force)
      throw RunError(
          fmt::format("output directory '{}' already exists and is not empty: use --force "
                      "to overwrite it, or choose another with --output",
                      dir));
    for (const auto& entry : fs::directory_iterator(dir)) fs::remove_all(entry.path());
  }
  fs::create_directories(dir);
}

} // namespace

RunSummary run_case(const io::Model& model, const RunOptions& options) {
  const int threads = options.threads > 0 ? options.threads : model.simulation.threads;
  if (threads > 0) omp_set_num_threads(threads);
  RunSummary summary;
  summary.out_dir = options.out_dir.empty() ? model.output.dir : options.out_dir;
  prepare_output_dir(summary.out_dir, options.force);
  const fs::path out(summary.out_dir);

  analysis::DieWalls die;
  engine::World world = build_world(model, die);
  Rng rng(model.simulation.seed);
  StageContext ctx{world, model, die, rng, 0.0, summary.warnings};

  io::TimeseriesWriter series((out / "timeseries.csv").string());
  io::PvdSeries pvd((out / "particles.pvd").string());
  int snapshot_index = 0;
  auto snapshot = [&]() {
    const std::string name = fmt::format("particles_{:04}.vtp", snapshot_index++);
    io::write_particles_vtp((out / name).string(), world.particles);
    pvd.add(world.time(), name);
  };

  double solid = 0.0;
  io::Progress progress(options.progress);
  const auto t0 = std::chrono::steady_clock::now();
  double next_row = 0.0, next_snapshot = model.output.snapshot_every;
  double min_gap = std::numeric_limits<double>::infinity();
  analysis::Measurements last;
  auto row = [&](const std::string& stage) {
    last = analysis::measure(world, die, solid);
    series.write(last, stage);
    summary.max_relative_density = std::max(summary.max_relative_density, last.relative_density);
    check_containment(world, die);
  };

  for (std::size_t s = 0; s < model.stages.size(); ++s) {
    const io::Stage& spec = model.stages[s];
    auto stage = make_stage(spec);
    ctx.stage_start = world.time();
    progress.start_stage(spec.name, s + 1, model.stages.size());
    stage->begin(ctx);
    solid = analysis::solid_volume(world.particles);
    world.ensure_forces();
    const std::int64_t steps_before = world.steps();
    if (s == 0) {
      row(spec.name);
      next_row = world.time() + model.output.every;
    }
    const engine::Wall& upper = world.walls[die.upper];
    const engine::Wall& lower = world.walls[die.lower];
    while (!stage->done(ctx)) {
      world.step();
      const double pressure = upper.force.z / die.punch_area();
      if (pressure > summary.peak_pressure)
        summary.peak_pressure = pressure, summary.peak_force = upper.force.z;
      if (upper.contacts > 0) min_gap = std::min(min_gap, upper.point.z - lower.point.z);
      if (world.time() >= next_row - 1e-6 * world.dt()) {
        row(spec.name);
        while (next_row <= world.time() + 1e-6 * world.dt()) next_row += model.output.every;
      }
      if (model.output.snapshot_every > 0 && world.time() >= next_snapshot - 1e-6 * world.dt()) {
        snapshot();
        while (next_snapshot <= world.time() + 1e-6 * world.dt())
          next_snapshot += model.output.snapshot_every;
      }
      progress.update(world.time(), stage->progress(ctx));
    }
    row(spec.name);
    snapshot();
    progress.end_stage(world.time());
    summary.stages.push_back({spec.name, stage->ended_by(), ctx.stage_start, world.time(),
                              world.steps() - steps_before});
  }
  summary.wall_clock = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  summary.particles = world.particles.size();
  for (const double m : world.particles.mass) summary.total_mass += m;
  summary.steps = world.steps();
  summary.particle_steps_per_second =
      summary.wall_clock > 0 ? static_cast<double>(summary.particles) *
                                   static_cast<double>(summary.steps) / summary.wall_clock
                             : 0.0;
  summary.final_relative_density = last.relative_density;
  summary.final_bed_height = last.bed_height;
  if (std::isfinite(min_gap)) {
    summary.min_bed_height = min_gap;
    summary.axial_elastic_recovery = (last.bed_height - min_gap) / min_gap;
  }
  write_summary((out / "summary.json").string(), model, summary);
  return summary;
}

} // namespace tamp::process
