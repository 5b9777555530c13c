#include "process/simulation.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fmt/format.h>
#include <fmt/os.h>
#include <fstream>
#include <memory>
#include <omp.h>
#include <optional>
#include <sstream>

#include "core/diagnostics.hpp"
#include "io/class_statistics_writer.hpp"
#include "io/contact_network_writer.hpp"
#include "io/density_profile_writer.hpp"
#include "io/packing_writer.hpp"
#include "io/progress.hpp"
#include "io/timeseries_reader.hpp"
#include "io/timeseries_writer.hpp"
#include "io/vtk_writer.hpp"
#include "process/stage.hpp"
#include "process/summary_json.hpp"

namespace tamp::process {

namespace fs = std::filesystem;

namespace {
volatile std::sig_atomic_t g_stop_signal = 0;
constexpr std::uint64_t kCheckpointMagic = 0x54504b4350414d54ULL; // "TAMPCKPT"
// 4: wall axes, stage results; 5: test stages; 6: contacts by material pair; 7: contact
// histories in slots of the laws' width; 8: the strength tests' detector arming on the force
constexpr std::uint32_t kCheckpointVersion = 8;
} // namespace

void request_stop(int signal) noexcept {
  g_stop_signal = signal;
}

engine::World build_world(const io::Model& model, analysis::DieWalls& die) {
  engine::EngineSettings settings;
  settings.dt = model.simulation.dt;
  settings.gravity = model.simulation.gravity;
  settings.mass_scale = model.simulation.mass_scaling;
  settings.velocity_cap = model.simulation.velocity_cap;
  settings.skin = model.simulation.skin;
  if (model.die.periodic_box)
    settings.periodic = {-0.5 * model.die.width_x, -0.5 * model.die.width_y, model.die.width_x,
                         model.die.width_y};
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
  cylinder.top = d.height;
  cylinder.active = !d.periodic_box; // kept (inactive) so that every case has the same walls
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
  die.top = d.height;
  if (d.periodic_box) die.box_area = d.area();
  // The platens of a diametral test: infinite planes facing each other across x, out of the way
  // (inactive) until the test places them against the ejected compact.
  for (const auto& stage : model.stages)
    if (const auto* test = std::get_if<io::DiametralStage>(&stage.spec)) {
      for (int side = 0; side < 2; ++side) {
        engine::Wall platen;
        platen.name = side == 0 ? "platen_minus_x" : "platen_plus_x";
        platen.shape = engine::WallShape::plane;
        platen.material = test->platen_material;
        const double sign = side == 0 ? -1.0 : 1.0;
        platen.point = {sign * 2.0 * d.radius, 0.0, d.height};
        platen.inward = {-sign, 0.0, 0.0};
        platen.axis = {1.0, 0.0, 0.0};
        platen.active = false;
        platen.set_motion({}, 0.0);
        die.platens[side] = world.walls.size();
        world.add_wall(platen);
      }
      break;
    }

  const double rho = model.materials[model.powder.material].elastic.density;
  for (const auto& p : model.powder.packing)
    world.add_particle(p.id, p.x, 0.5 * p.diameter, rho, model.powder.material);
  return world;
}

namespace {

// Slots of the particles outside the die (or with a non-finite position).
std::vector<std::size_t> escaped_particles(const engine::World& w, const analysis::DieWalls& die) {
  const auto& p = w.particles;
  const double lower = w.walls[die.lower].point.z, upper = w.walls[die.upper].point.z;
  std::vector<std::size_t> out;
  if (die.box_area > 0.0) { // a periodic box: only the punches bound it
    for (std::size_t i = 0; i < p.size(); ++i) {
      const bool inside = std::isfinite(p.x[i].x) && std::isfinite(p.x[i].y) &&
                          p.x[i].z >= lower - p.radius[i] && p.x[i].z <= upper + p.radius[i];
      if (!inside) out.push_back(i);
    }
    return out;
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double rho = std::hypot(p.x[i].x, p.x[i].y);
    // Inside the die, or above it on the lower punch, or anywhere on it once the die wall is taken
    // away: a compact free to spring back and to be crushed in a test, with its debris rolling on
    // the punch face (within ten die radii), but not falling off it.
    const bool confined = w.walls[die.die].active && p.x[i].z <= die.top;
    const double reach = confined ? die.radius + p.radius[i] : 10.0 * die.radius;
    const bool inside =
        rho <= reach && p.x[i].z >= lower - p.radius[i] && p.x[i].z <= upper + p.radius[i];
    if (!inside) out.push_back(i); // NaN positions compare false: caught here too
  }
  return out;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// One run of a case: the world, the current stage, and every output cursor. All of it goes into a
// checkpoint, so that a resumed run writes exactly what an uninterrupted one would have.
class Runner {
public:
  Runner(const io::Model& model, const RunOptions& options)
      : model_(model), options_(options), world_(build_world(model, die_)),
        rng_(model.simulation.seed), ctx_{world_, model_, die_, rng_, 0.0, summary_.warnings},
        progress_(options.progress) {
    summary_.out_dir = options.out_dir.empty() ? model.output.dir : options.out_dir;
    out_ = fs::path(summary_.out_dir);
    for (const auto& w : model.warnings) summary_.warnings.push_back(w);
    pvd_.set_path((out_ / "particles.pvd").string());
    contacts_pvd_.set_path((out_ / "contacts.pvd").string());
    summary_.threads_most = omp_get_max_threads();
    summary_.threads_adapted =
        model.simulation.adapt_threads && !options.fixed_threads && summary_.threads_most > 1;
    if (summary_.threads_adapted) world_.choose_threads(summary_.threads_most);
  }

  RunSummary run() {
    if (options_.resume)
      resume();
    else
      start_fresh();
    g_stop_signal = 0;
    last_checkpoint_wall_ = std::chrono::steady_clock::now();
    session_start_ = last_checkpoint_wall_;
    try {
      run_stages();
    } catch (const RunError&) {
      // Keep what led to the failure for inspection: a snapshot and a checkpoint.
      world_.finish_step();
      io::write_particles_vtp((out_ / "particles_failed.vtp").string(), world_.particles);
      write_checkpoint(out_ / "checkpoint_failed.bin");
      throw;
    }
    finish();
    return summary_;
  }

private:
  void start_fresh() {
    if (fs::exists(out_) && !fs::is_empty(out_)) {
      if (!options_.force)
        throw RunError(fmt::format("output directory '{}' already exists and is not empty: use "
                                   "--force to overwrite it, --resume to continue it, or choose "
                                   "another with --output",
                                   out_.string()));
      for (const auto& entry : fs::directory_iterator(out_)) fs::remove_all(entry.path());
    }
    fs::create_directories(out_);
    series_.emplace((out_ / "timeseries.csv").string(), 0);
    stage_index_ = 0;
    begin_stage();
  }

  void resume() {
    const fs::path file = out_ / "checkpoint.bin";
    if (!fs::exists(file))
      throw RunError(fmt::format("--resume: no checkpoint in '{}' (is it the output directory of "
                                 "this case?)",
                                 out_.string()));
    const std::string raw = slurp(file);
    if (raw.size() < 8) throw RunError(file.string() + ": the checkpoint is truncated or damaged");
    const std::string payload = raw.substr(0, raw.size() - 8);
    std::uint64_t stored = 0;
    std::memcpy(&stored, raw.data() + payload.size(), 8);
    if (fnv1a(payload.data(), payload.size()) != stored)
      throw RunError(file.string() + ": the checkpoint is damaged (checksum mismatch)");
    BinaryReader in(payload, file.string());
    if (in.get<std::uint64_t>() != kCheckpointMagic ||
        in.get<std::uint32_t>() != kCheckpointVersion)
      throw RunError(file.string() + ": not a tamp checkpoint of this version");
    if (in.get<std::uint64_t>() != model_.source_hash)
      throw RunError(fmt::format("{}: the case file {} changed since the checkpoint was written; "
                                 "resume with the case as it was, or start anew with --force",
                                 file.string(), model_.source));
    world_.load(in);
    std::vector<std::uint64_t> rng_state;
    in.get_vector(rng_state);
    rng_.set_state(rng_state);
    in.get(stage_index_);
    in.get(ctx_.stage_start);
    in.get(stage_steps_before_);
    stage_ = make_stage(model_.stages[stage_index_]);
    stage_->load(in);
    in.get(next_row_), in.get(next_snapshot_), in.get(snapshot_index_), in.get(min_gap_);
    in.get(solid_), in.get(last_);
    const auto series_bytes = in.get<std::uint64_t>();
    const auto pvd_count = in.get<std::uint64_t>();
    for (std::uint64_t k = 0; k < pvd_count; ++k) {
      const double t = in.get<double>();
      pvd_.add_entry(t, in.get_string());
      // The contact network is written with every particle snapshot, under the same number.
      if (model_.output.contact_network)
        contacts_pvd_.add_entry(t, contacts_file(pvd_.entries().back().second));
    }
    in.get(summary_.peak_pressure), in.get(summary_.peak_force),
        in.get(summary_.max_relative_density);
    ctx_.peak_pressure = summary_.peak_pressure;
    in.get(wall_clock_before_);
    in.get(summary_.lost_particles);
    const bool released = in.get<bool>();
    const double released_height = in.get<double>();
    if (released) summary_.released_bed_height = released_height;
    in.get(ctx_.loaded_compact_radius);
    in.get(punch_work_);
    ctx_.min_bed_height = min_gap_;
    const auto n_stages = in.get<std::uint64_t>();
    summary_.stages.clear();
    for (std::uint64_t k = 0; k < n_stages; ++k) {
      StageRecord r;
      r.name = in.get_string();
      r.ended_by = in.get_string();
      in.get(r.start), in.get(r.end), in.get(r.steps);
      const auto n_results = in.get<std::uint64_t>();
      for (std::uint64_t j = 0; j < n_results; ++j) {
        StageResult res;
        res.name = in.get_string();
        in.get(res.value);
        r.results.push_back(res);
      }
      r.classes.resize(in.get<std::uint64_t>());
      for (auto& c : r.classes) {
        in.get(c.diameter), in.get(c.material);
        c.particles = in.get<std::uint64_t>();
        in.get(c.coordination), in.get(c.wall_coordination), in.get(c.mean_normal_force);
        in.get(c.max_normal_force);
      }
      in.get_vector(r.axial), in.get_vector(r.radial);
      r.pairs.resize(in.get<std::uint64_t>());
      for (auto& c : r.pairs) {
        in.get(c.a), in.get(c.b), in.get(c.wall);
        c.contacts = in.get<std::uint64_t>();
        in.get(c.mean_normal_force), in.get(c.max_normal_force);
      }
      summary_.stages.push_back(r);
    }
    const auto n_warnings = in.get<std::uint64_t>();
    summary_.warnings.clear();
    for (std::uint64_t k = 0; k < n_warnings; ++k) summary_.warnings.push_back(in.get_string());
    if (!in.at_end()) throw RunError(file.string() + ": the checkpoint has trailing data");
    // Rows written after the checkpoint would be written again: cut the series back.
    series_.emplace((out_ / "timeseries.csv").string(), series_bytes);
    last_checkpoint_time_ = world_.time();
    progress_.start_stage(model_.stages[stage_index_].name, stage_index_ + 1, model_.stages.size());
  }

  void write_checkpoint(const fs::path& file) {
    world_.finish_step();
    BinaryWriter out;
    out.put(kCheckpointMagic);
    out.put(kCheckpointVersion);
    out.put(model_.source_hash);
    world_.save(out);
    out.put_vector(rng_.state());
    out.put(stage_index_);
    out.put(ctx_.stage_start);
    out.put(stage_steps_before_);
    stage_->save(out);
    out.put(next_row_), out.put(next_snapshot_), out.put(snapshot_index_), out.put(min_gap_);
    out.put(solid_), out.put(last_);
    out.put<std::uint64_t>(series_->bytes());
    out.put<std::uint64_t>(pvd_.entries().size());
    for (const auto& [t, f] : pvd_.entries()) {
      out.put(t);
      out.put_string(f);
    }
    out.put(summary_.peak_pressure), out.put(summary_.peak_force),
        out.put(summary_.max_relative_density);
    out.put(wall_clock_before_ + session_seconds());
    out.put(summary_.lost_particles);
    out.put(summary_.released_bed_height.has_value());
    out.put(summary_.released_bed_height.value_or(0.0));
    out.put(ctx_.loaded_compact_radius);
    out.put(punch_work_);
    out.put<std::uint64_t>(summary_.stages.size());
    for (const auto& r : summary_.stages) {
      out.put_string(r.name);
      out.put_string(r.ended_by);
      out.put(r.start), out.put(r.end), out.put(r.steps);
      out.put<std::uint64_t>(r.results.size());
      for (const auto& res : r.results) {
        out.put_string(res.name);
        out.put(res.value);
      }
      out.put<std::uint64_t>(r.classes.size());
      for (const auto& c : r.classes) {
        out.put(c.diameter), out.put(c.material);
        out.put<std::uint64_t>(c.particles);
        out.put(c.coordination), out.put(c.wall_coordination), out.put(c.mean_normal_force);
        out.put(c.max_normal_force);
      }
      out.put_vector(r.axial), out.put_vector(r.radial);
      out.put<std::uint64_t>(r.pairs.size());
      for (const auto& c : r.pairs) {
        out.put(c.a), out.put(c.b), out.put(c.wall);
        out.put<std::uint64_t>(c.contacts);
        out.put(c.mean_normal_force), out.put(c.max_normal_force);
      }
    }
    out.put<std::uint64_t>(summary_.warnings.size());
    for (const auto& w : summary_.warnings) out.put_string(w);
    const std::uint64_t sum = fnv1a(out.data().data(), out.data().size());
    // Written beside the old one and renamed over it: a crash while writing leaves the previous
    // checkpoint intact.
    const fs::path tmp = file.string() + ".tmp";
    {
      std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
      f.write(out.data().data(), static_cast<std::streamsize>(out.data().size()));
      f.write(reinterpret_cast<const char*>(&sum), sizeof(sum));
      f.flush();
      if (!f) throw RunError(fmt::format("cannot write the checkpoint '{}'", tmp.string()));
    }
    fs::rename(tmp, file);
  }

  double session_seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - session_start_).count();
  }

  void begin_stage() {
    world_.finish_step(); // a stage starts from a closed step (its begin() may read velocities)
    const io::Stage& spec = model_.stages[stage_index_];
    stage_ = make_stage(spec);
    ctx_.stage_start = world_.time();
    progress_.start_stage(spec.name, stage_index_ + 1, model_.stages.size());
    stage_->begin(ctx_);
    solid_ = analysis::solid_volume(world_.particles);
    world_.ensure_forces();
    world_.probe_threads(); // the new stage's work per step may favour another count
    stage_steps_before_ = world_.steps();
    row(); // every stage's start is a row, as its end is
    if (stage_index_ == 0) {
      next_row_ = world_.time() + model_.output.every;
      next_snapshot_ = model_.output.snapshot_every;
    }
  }

  void row() {
    world_.finish_step(); // the measurements read the full step's velocities and pair forces
    last_ = analysis::measure(world_, die_, solid_);
    last_.kinetic_to_punch_work = punch_work_ > 0.0 ? last_.kinetic_energy / punch_work_ : 0.0;
    series_->write(last_, model_.stages[stage_index_].name);
    summary_.max_relative_density = std::max(summary_.max_relative_density, last_.relative_density);
    check_containment();
  }

  // A particle outside the die is an error, unless the case allows lost particles: then it is
  // removed and reported, never silently.
  void check_containment() {
    const auto escaped = escaped_particles(world_, die_);
    if (escaped.empty()) return;
    const auto& p = world_.particles;
    const engine::Wall& lower = world_.walls[die_.lower];
    const engine::Wall& upper = world_.walls[die_.upper];
    if (!model_.simulation.allow_lost_particles) {
      const std::size_t i = escaped.front();
      throw RunError(fmt::format(
          "particle {} left the die at t = {:.6g} s (x = {:.4g}, {:.4g}, {:.4g} m; die radius "
          "{:.4g} m, punches at {:.4g} and {:.4g} m){}. Likely causes: a time step too large for "
          "the contact stiffness, or a punch moving so fast that particles pass through it. "
          "(simulation.allow_lost_particles = true removes such particles instead.)",
          p.id[i], world_.time(), p.x[i].x, p.x[i].y, p.x[i].z, die_.radius, lower.point.z,
          upper.point.z,
          escaped.size() > 1 ? fmt::format(", and {} more", escaped.size() - 1) : ""));
    }
    const auto ids = world_.remove_particles(escaped);
    std::string list;
    for (std::size_t k = 0; k < ids.size() && k < 10; ++k)
      list += fmt::format("{}{}", k ? ", " : "", ids[k]);
    summary_.warnings.push_back(fmt::format("{} particle(s) left the die at t = {:.6g} s and were "
                                            "removed (allow_lost_particles): ids {}{}",
                                            ids.size(), world_.time(), list,
                                            ids.size() > 10 ? ", ..." : ""));
    summary_.lost_particles += ids.size();
    solid_ = analysis::solid_volume(world_.particles);
    world_.ensure_forces();
  }

  static std::string contacts_file(const std::string& particles_file) {
    return "contacts" + particles_file.substr(particles_file.find('_'));
  }

  void snapshot() {
    world_.finish_step();
    const std::string name = fmt::format("particles_{:04}.vtp", snapshot_index_++);
    io::write_particles_vtp((out_ / name).string(), world_.particles);
    pvd_.add(world_.time(), name);
    if (model_.output.contact_network) {
      io::write_contact_network_vtp((out_ / contacts_file(name)).string(), world_);
      contacts_pvd_.add(world_.time(), contacts_file(name));
    }
  }

  void run_stages() {
    const auto& sim = model_.simulation;
    const double tol = 1e-6 * world_.dt();
    while (stage_index_ < model_.stages.size()) {
      const engine::Wall& upper = world_.walls[die_.upper];
      const engine::Wall& lower = world_.walls[die_.lower];
      while (!stage_->done(ctx_)) {
        // The step's closing half kick waits for the next step's pass over the particles
        // (World::advance()); rows, snapshots, checkpoints and the next stage close it first.
        // The speed check therefore sees the step before's velocities: a runaway is reported
        // one step later.
        world_.advance();
        world_.check_stability(sim.max_overlap, sim.max_speed);
        // The work of the punches on the bed (force of the bed on each punch against its motion;
        // a punch moving away from a compressed bed takes energy back).
        punch_work_ -= world_.dt() * (upper.force.z * upper.speed + lower.force.z * lower.speed);
        const double pressure = upper.force.z / die_.punch_area();
        if (pressure > summary_.peak_pressure) {
          summary_.peak_pressure = pressure, summary_.peak_force = upper.force.z;
          ctx_.peak_pressure = pressure;
        }
        if (upper.contacts > 0) {
          min_gap_ = std::min(min_gap_, upper.point.z - lower.point.z);
          ctx_.min_bed_height = min_gap_;
        }
        if (world_.time() >= next_row_ - tol) {
          row();
          while (next_row_ <= world_.time() + tol) next_row_ += model_.output.every;
        }
        if (model_.output.snapshot_every > 0 && world_.time() >= next_snapshot_ - tol) {
          snapshot();
          while (next_snapshot_ <= world_.time() + tol)
            next_snapshot_ += model_.output.snapshot_every;
        }
        progress_.update(world_.time(), stage_->progress(ctx_));
        maybe_checkpoint();
      }
      row();
      snapshot();
      progress_.end_stage(world_.time());
      const io::Stage& spec = model_.stages[stage_index_];
      summary_.stages.push_back({spec.name, stage_->ended_by(), ctx_.stage_start, world_.time(),
                                 world_.steps() - stage_steps_before_, stage_->results(ctx_),
                                 analysis::class_statistics(world_),
                                 analysis::pair_statistics(world_)});
      density_profiles(summary_.stages.back());
      if (spec.name == "release") summary_.released_bed_height = last_.bed_height;
      if (spec.name == "press" || spec.name == "hold")
        ctx_.loaded_compact_radius = analysis::compact_radius(world_.particles);
      if (++stage_index_ < model_.stages.size()) begin_stage();
    }
  }

  void maybe_checkpoint() {
    const auto& o = model_.output;
    bool due = false;
    if (o.checkpoint_every > 0 && world_.time() >= next_checkpoint_time()) due = true;
    const auto now = std::chrono::steady_clock::now();
    if (o.checkpoint_wall_interval > 0 &&
        std::chrono::duration<double>(now - last_checkpoint_wall_).count() >=
            o.checkpoint_wall_interval)
      due = true;
    const int signal = g_stop_signal;
    if (!due && signal == 0) return;
    write_checkpoint(out_ / "checkpoint.bin");
    last_checkpoint_wall_ = now;
    last_checkpoint_time_ = world_.time();
    if (signal != 0)
      throw Stopped(fmt::format("stopped by signal {} at t = {:.6g} s; the checkpoint is written: "
                                "continue with 'tamp run {} --resume --output {}'",
                                signal, world_.time(), model_.source, out_.string()),
                    signal);
  }

  double next_checkpoint_time() const {
    const double every = model_.output.checkpoint_every;
    return (std::floor(last_checkpoint_time_ / every + 1e-9) + 1.0) * every;
  }

  void finish() {
    world_.finish_step();
    summary_.wall_clock = wall_clock_before_ + session_seconds();
    summary_.particles = world_.particles.size();
    summary_.clumps = world_.bodies().size();
    summary_.total_mass = 0.0;
    for (std::size_t i = 0; i < world_.particles.size(); ++i)
      summary_.total_mass += world_.particles.mass[i] * world_.particles.share[i];
    summary_.total_mass /= model_.simulation.mass_scaling; // the real mass
    // Particles per size class in the die at the end (a fill to a height strikes off part of the
    // supply): a class is its diameter and material, and a particle's radius is exactly half
    // its class's diameter.
    summary_.class_counts.assign(model_.powder.classes.size(), 0);
    const auto& p = world_.particles;
    // A clump counts once, by its first member, whose diameter is the class's times the
    // template's first sphere's.
    const auto& clump = model_.powder.clump_shape.diameters;
    for (std::size_t i = 0; i < p.size(); ++i)
      for (std::size_t k = 0; k < model_.powder.classes.size(); ++k)
        if (p.member[i] == 0 &&
            2.0 * p.radius[i] ==
                model_.powder.classes[k].diameter * (p.body[i] >= 0 ? clump[0] : 1.0) &&
            p.material[i] == model_.powder.classes[k].material) {
          ++summary_.class_counts[k];
          break;
        }
    summary_.steps = world_.steps();
    if (const auto& choice = world_.thread_choice()) {
      for (std::size_t k = 0; k < choice->candidates().size(); ++k)
        summary_.steps_on_threads.emplace_back(choice->candidates()[k], choice->steps_on()[k]);
    }
    summary_.particle_steps_per_second =
        summary_.wall_clock > 0 ? static_cast<double>(summary_.particles) *
                                      static_cast<double>(summary_.steps) / summary_.wall_clock
                                : 0.0;
    summary_.final_relative_density = last_.relative_density;
    summary_.final_bed_height = last_.bed_height;
    if (std::isfinite(min_gap_)) {
      summary_.min_bed_height = min_gap_;
      summary_.axial_elastic_recovery =
          (summary_.released_bed_height.value_or(last_.bed_height) - min_gap_) / min_gap_;
    }
    fit_compaction_equations();
    write_summary((out_ / "summary.json").string(), model_, summary_);
    if (model_.output.packing) {
      const double r = model_.die.radius, h = model_.die.height;
      io::write_packing((out_ / "packing.data").string(), world_.particles,
                        model_.materials[model_.powder.material].elastic.density, {-r, -r, 0.0},
                        {r, r, h});
    }
    std::vector<io::StageClasses> classes;
    for (const auto& st : summary_.stages) classes.push_back({st.name, st.end, st.classes});
    std::vector<std::string> names;
    for (const auto& m : model_.materials) names.push_back(m.name);
    io::write_class_statistics((out_ / "size_classes.csv").string(), classes, names);
    std::vector<io::StageProfiles> profiles;
    for (const auto& st : summary_.stages)
      profiles.push_back({st.name, st.end, st.axial, st.radial});
    io::write_density_profiles((out_ / "density_profiles.csv").string(), profiles);
    // A finished run needs no checkpoint; a stale one would resume into a finished run.
    fs::remove(out_ / "checkpoint.bin");
  }

  // The bed's relative density by height and by radius (in the die) at a stage's end.
  void density_profiles(StageRecord& r) const {
    const auto& p = world_.particles;
    if (p.size() == 0) return;
    const double floor = world_.walls[die_.lower].point.z, top = analysis::bed_top(p);
    if (!(top > floor)) return;
    const auto& a = model_.analysis;
    r.axial = analysis::axial_profile(p, floor, top, die_.punch_area(), a.profile_slices);
    if (die_.box_area == 0.0)
      r.radial = analysis::radial_profile(p, die_.radius, floor, top, a.profile_rings);
  }

  // Heckel and Kawakita over the loading curve, read back from the time series (the whole run's,
  // a resumed one included).
  void fit_compaction_equations() {
    const io::LoadingCurve curve = io::read_loading_curve((out_ / "timeseries.csv").string());
    if (curve.points.empty()) return;
    const auto& a = model_.analysis;
    summary_.pressed = true;
    summary_.heckel =
        analysis::fit_heckel(curve.points, a.heckel_from, a.heckel_to, summary_.heckel_error);
    summary_.kawakita = analysis::fit_kawakita(curve.points, curve.initial_height, a.kawakita_from,
                                               a.kawakita_to, summary_.kawakita_error);
  }

  const io::Model& model_;
  RunOptions options_;
  RunSummary summary_;
  fs::path out_;
  analysis::DieWalls die_;
  engine::World world_;
  Rng rng_;
  StageContext ctx_;
  io::Progress progress_;
  std::optional<io::TimeseriesWriter> series_;
  io::PvdSeries pvd_, contacts_pvd_;
  std::unique_ptr<Stage> stage_;
  std::size_t stage_index_ = 0;
  std::int64_t stage_steps_before_ = 0;
  double next_row_ = 0.0, next_snapshot_ = 0.0, solid_ = 0.0;
  double min_gap_ = std::numeric_limits<double>::infinity();
  double punch_work_ = 0.0; // work done on the bed by the punches so far [J]
  int snapshot_index_ = 0;
  analysis::Measurements last_;
  double wall_clock_before_ = 0.0, last_checkpoint_time_ = 0.0;
  std::chrono::steady_clock::time_point session_start_, last_checkpoint_wall_;
};

} // namespace

RunSummary run_case(const io::Model& model, const RunOptions& options) {
  const int threads = options.threads > 0 ? options.threads : model.simulation.threads;
  // The count the run leaves behind is the one it was given (a chosen count is the run's own).
  struct RestoreThreads {
    int count = omp_get_max_threads();
    ~RestoreThreads() { omp_set_num_threads(count); }
  } restore;
  if (threads > 0) omp_set_num_threads(threads);
  Runner runner(model, options);
  return runner.run();
}

} // namespace tamp::process
