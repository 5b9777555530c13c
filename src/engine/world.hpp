#pragma once
// The state of a simulation and its time step: particles, walls, contacts, laws.
// The process stages drive the walls and read measurements; they never touch the force loop.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "contact/contact_model.hpp"
#include "core/binary_stream.hpp"
#include "engine/contact_store.hpp"
#include "engine/largest_drifts.hpp"
#include "engine/neighbour_search.hpp"
#include "engine/particle_ownership.hpp"
#include "engine/particle_store.hpp"
#include "engine/position_radius_rows.hpp"
#include "engine/rigid_bodies.hpp"
#include "engine/stage_clock.hpp"
#include "engine/thread_count_choice.hpp"
#include "engine/two_skin_search.hpp"
#include "engine/wall.hpp"
#include "engine/wall_contacts.hpp"
#include "powder/clump.hpp"

namespace tamp::engine {

// Below this many items a loop runs serially: forking threads costs more than it saves.
inline constexpr std::size_t kParallelMin = 512;

struct EngineSettings {
  double dt = 0.0;   // [s]
  Vec3 gravity;      // [m/s^2]
  double skin = 0.0; // Verlet skin [m]
  // Quasi-static acceleration (seed 004): particle masses and inertias are this many times the
  // real ones; gravity still pulls on the real mass.
  double mass_scale = 1.0;
  double velocity_cap = 0.0; // > 0: no particle moves faster than this [m/s] (a numerical device)
  PeriodicXY periodic = {};  // a periodic box in x and y instead of the die's wall
};

class World {
public:
  World(EngineSettings settings, std::size_t n_materials, std::vector<contact::ContactModel> models,
        std::vector<int> model_of_pair);

  ParticleStore particles;
  std::vector<Wall> walls;

  void add_wall(Wall w);
  // `density` is the material's; the particle gets density x mass_scale.
  void add_particle(std::int64_t id, const Vec3& x, double radius, double density,
                    std::uint16_t material);
  // A rigid clump of spheres with its centre of mass at x, turned by q from its principal frame;
  // `density` is the material's (the body gets density x mass_scale). Its members are particles
  // (with the body's id) that never touch each other.
  void add_clump(std::int64_t id, const Vec3& x, const Quaternion& q,
                 const powder::ClumpSpec& clump, double density, std::uint16_t material);
  const RigidBodies& bodies() const noexcept { return bodies_; }
  // Removes particles (by slot) with their contacts, and any clump with all its members; returns
  // their ids. Only for cases that allow lost particles explicitly and for the fill's strike-off:
  // tamp never deletes a particle on its own.
  std::vector<std::int64_t> remove_particles(const std::vector<std::size_t>& slots);

  // One velocity-Verlet step (translation and rotation): advance() and finish_step().
  void step();
  // The step up to its forces; its closing half kick of the velocities waits for the next
  // advance(), which does it in the same pass over the particles as its own opening half kick
  // (the same bits as step() after step()). Until finish_step() the velocities are the
  // half-step ones and capped_particles() and check_stability()'s speed are the step before's:
  // call finish_step() before reading velocities, writing outputs or a checkpoint, or changing
  // the particles (the World's own mutators and pair_forces()/save() see to it or refuse).
  // Steps with attached particles or clumps close at once.
  void advance();
  // Closes the last step (its half kick of the velocities) if advance() left it open.
  void finish_step();
  bool step_open() const noexcept { return kick_pending_; }
  // Attaches particles (slots) to wall w: from now on they move with it, without spin, whatever
  // the forces on them; attached_force(w) is the force the rest of the bed exerts on them (walls
  // and gravity left out: what a test measures as the specimen's). A wall holding attached
  // particles is usually made inactive.
  void attach(const std::vector<std::size_t>& slots, std::size_t w);
  Vec3 attached_force(std::size_t w) const;
  // Evaluates all forces for the current positions (and commits the contact history).
  void compute_forces();
  // Forces for the current state without advancing, if they are not already known (after
  // particles were added); measurements of walls need them.
  void ensure_forces() {
    if (!forces_valid_) compute_forces();
  }

  double time() const noexcept { return time_; }
  double dt() const noexcept { return settings_.dt; }
  std::int64_t steps() const noexcept { return steps_; }
  std::int64_t rebuilds() const noexcept { return rebuilds_; }
  // Of the builds, those that searched the cells (the others filtered the outer list:
  // engine/two_skin_search.hpp).
  std::int64_t cell_searches() const noexcept {
    return static_cast<std::int64_t>(search_.searches());
  }
  const EngineSettings& settings() const noexcept { return settings_; }
  const ContactStore& contacts() const noexcept { return contacts_; }
  // The force on j and the normal force of every candidate pair (zero for the open ones) in the
  // current state, for the outputs: each touching pair's law evaluated at the present positions,
  // velocities and histories, on a copy of its history and with dt = 0 (no history advances, and
  // nothing of the world changes). The stepping does not store them: that was 2-15 % of a dense
  // die's run (engine/contact_store.hpp). They differ from the forces of the last step only by
  // the half kick of the velocities since (the damping) and round-off. Costs about one step's
  // pair evaluation; the same on every path and thread count.
  struct PairForces {
    std::vector<Vec3> force_on_j; // the force on i is its negative
    std::vector<double> normal_force;
  };
  PairForces pair_forces() const;
  const WallContacts& wall_contacts(std::size_t w) const { return wall_contacts_[w]; }
  std::size_t touching_pairs() const noexcept { return touching_pairs_; }
  const contact::ContactModel& model(std::uint16_t a, std::uint16_t b) const {
    return models_[static_cast<std::size_t>(model_of_pair_[a * n_materials_ + b])];
  }
  std::size_t wall_index(const std::string& name) const;

  // Runs only the scalar reference loops (every pair through the law's own function, every
  // particle against every wall), for tests that the fast paths give the same bits.
  void use_reference_paths(bool on) noexcept {
    reference_only_ = on;
    wall_reach_valid_ = false;
  }

  // Times the stages of compute_forces from now on (engine/stage_clock.hpp), from zero.
  void time_stages(bool on) noexcept {
    time_stages_ = on;
    stage_seconds_ = {};
    pair_ticks_ = scan_ticks_ = 0.0;
  }
  StageSeconds stage_seconds() const noexcept {
    StageSeconds s = stage_seconds_;
    s.candidate_scan = pair_ticks_ > 0.0 ? s.pairs * scan_ticks_ / pair_ticks_ : 0.0;
    return s;
  }

  // Steps on as many of `most` threads as its own timings find fastest (engine/
  // thread_count_choice.hpp), from the next step on; `most` <= 1 steps on the threads set by
  // OpenMP, as before. The same bits on any count.
  void choose_threads(int most, ThreadChoiceSettings settings = {}) {
    if (most > 1)
      thread_choice_.emplace(most, settings);
    else
      thread_choice_.reset();
  }
  // Probes the thread counts again at the next step (a new stage).
  void probe_threads() {
    if (thread_choice_) thread_choice_->probe_now();
  }
  const std::optional<ThreadCountChoice>& thread_choice() const noexcept { return thread_choice_; }

  std::size_t capped_particles() const noexcept { return capped_; }
  double kinetic_energy() const;

  // Throws RunError naming the particle or contact, the law, the time and a likely cause if the
  // last step made a particle faster than max_speed [m/s] (or NaN) or an overlap deeper than
  // max_overlap x R*.
  void check_stability(double max_overlap, double max_speed) const;

  // Everything needed to continue the run bit for bit (engine/world_checkpoint.cpp). load()
  // expects a world built from the same case (same walls and laws).
  void save(BinaryWriter& out) const;
  void load(BinaryReader& in);

private:
  void advance_on_set_threads(); // advance() on omp_get_max_threads()
  void rebuild_neighbours();
  void reorder_particles();
  // Re-numbers particles: slot k takes the particle of old slot order[k]; slots not listed are
  // removed.
  void apply_order(const std::vector<std::uint32_t>& order);
  // The two largest displacements since the last build, over every particle.
  LargestDrifts drifts_since_build() const;
  // Gravity per unit of a particle's (scaled) mass, so that m g is its real weight: the one
  // expression of every weight (the force sums' start, the particles' pass that presets it, the
  // clumps, the layer's force), which must agree to the bit.
  Vec3 gravity_per_mass() const noexcept {
    return (1.0 / settings_.mass_scale) * settings_.gravity;
  }
  void compute_pair_forces();
  // The batched path of compute_pair_forces and gather_forces (engine/pair_batch.hpp), for a bed
  // whose particle pairs all have one law. `forces_preset`: the forces are the weights already
  // and the torques zero (forces_preset_).
  // `walls`: the walls' forces too, in the same region (find_batched_wall_models(); the entries
  // updated).
  // `rows_written`: the rows of position and radius are current (World::rows_written_).
  void compute_pair_forces_batched(bool forces_preset, bool walls, bool rows_written);
  // The one law of every particle pair, or -1: set at each neighbour-list build.
  void find_uniform_pair_model();
  int uniform_pair_model_ = -1;
  // The batched path adds each pair's force to its particles as it goes, where a particle's pairs
  // all fall to one thread (the batches are split into `threads` contiguous ranges); the
  // others ("shared") are summed afterwards from the stored pair forces in the same pair order, so
  // the bits do not depend on the thread count. Recomputed when the list or the thread count
  // changes (shared_threads_ = 0: not computed).
  void mark_shared_particles(int threads, std::size_t batches);
  std::vector<std::uint8_t> shared_;
  std::vector<std::uint32_t> shared_list_;
  std::vector<std::size_t> thread_first_batch_;      // thread t runs batches [t], .. [t + 1] - 1
  std::vector<std::size_t> batch_work_;              // estimated work of each batch
  std::vector<double> thread_share_;                 // of the work, per thread
  std::vector<double> thread_seconds_, thread_work_; // measured since the last split
  int shared_threads_ = 0;
  // The particles each thread sums and meets the walls for (engine/particle_ownership.hpp).
  ParticleOwnership owned_;
  // Whether every wall takes its batched path (batched_wall_model), their models then in
  // wall_models_: the walls run in the pair stage's parallel region, each thread on its own
  // particles' entries.
  bool find_batched_wall_models();
  std::vector<const contact::ContactModel*> wall_models_; // per wall
  // The wall forces without the entries' update, on the entries begin .. end - 1 of wall w;
  // returns the largest overlap ratio (engine/world_batched_walls.cpp).
  double wall_forces_of_entries(std::size_t w, const contact::ContactModel& model,
                                std::size_t begin, std::size_t end, const double* rows);
  // The walls' totals from their entries (force, normal force, stiffness, contacts).
  void sum_wall_forces();
  void compute_wall_forces();
  // A wall's fast path (engine/world_batched_walls.cpp): its model if every particle material
  // meets the wall with that one (a cohesive one too: its scan holds the bonded entries apart),
  // and the wall is active, else null (the scalar loop);
  // the wall's forces by batches, returning the largest overlap ratio.
  const contact::ContactModel* batched_wall_model(const Wall& wall) const;
  double compute_wall_forces_batched(std::size_t w, const contact::ContactModel& model);
  std::vector<std::uint8_t> material_present_; // per material: a particle has it (at the rebuild)
  // Each wall's entries (WallContacts): the particles that may touch it before the next
  // neighbour-list build (within one skin of it at that build), or every particle where a
  // contact may hold beyond any fixed reach (cohesive laws) and on the reference paths.
  void update_wall_entries();
  std::vector<Wall> wall_at_reach_; // the walls when the lists were made
  bool wall_reach_valid_ = false;
  bool reference_only_ = false;
  void gather_forces();

  EngineSettings settings_;
  std::size_t n_materials_;
  std::vector<contact::ContactModel> models_;
  std::vector<int> model_of_pair_; // n_materials^2, symmetric
  std::size_t state_words_;        // doubles per history slot: the largest State of the laws
  ContactStore contacts_;
  TwoSkinSearch search_; // its outer list, cells and lists are kept for the next build
  std::vector<WallContacts> wall_contacts_;
  std::vector<Vec3> x_at_build_;
  std::vector<std::size_t> attached_slots_; // slots of the attached particles (none: no cost)
  void find_attached();
  RigidBodies bodies_;
  // The bodies' forces and torques from their members' (gravity at the centre of mass).
  void gather_body_forces();
  // Members follow their bodies: positions (when `positions`), velocities and spins.
  void place_members(bool positions);
  // After re-ordering or removal: the members' slots again, and bodies without members dropped.
  void reindex_bodies();
  bool forces_valid_ = false;
  bool rebuild_pending_ = true;
  // Since the last build (engine/largest_drifts.hpp): what the neighbour lists' and the walls'
  // lists are tested against. step()'s drift measures it as it moves the particles, where none
  // moves after it (no attached particles or clumps), and sets `drift_checked_` for the
  // compute_forces() it calls; otherwise compute_forces() measures it.
  LargestDrifts drifts_;
  bool drift_checked_ = false;
  // The forces are the weights m g and the torques zero, set by step()'s particles' pass for the
  // batched pair stage that follows it (which then skips its own pass that sets them); taken
  // and cleared by the compute_forces() that follows.
  bool forces_preset_ = false;
  // The step's particles' pass wrote the pair stage's rows of position and radius (taken by the
  // compute_forces() that follows it, unless it re-orders the particles).
  bool rows_written_ = false;
  // The particles' rows of position and radius for the batched stages' scans: written by the
  // step's particles' pass as it moves them (rows_written_), else copied by the batched pair stage
  // (in its parallel region) or by position_radius_rows(); current until the next
  // compute_forces() (the positions do not move within it). (Tried once before and found to cost
  // the pass what the copy cost; measured again with the walls in the pair region, 1-2 % at 200k
  // and on two threads: the copy had a barrier of its own.)
  PositionRadiusRows position_radius_;
  bool position_radius_current_ = false;
  const double* position_radius_rows();
  // Each particle's dt/2 / m and dt/2 / I for the kicks, computed once instead of at every half
  // kick (four divisions per particle were half the integration's time), and again when particles
  // are added, removed or re-ordered or a checkpoint is read (dt is fixed for the World's life).
  std::vector<double> kick_v_, kick_omega_;
  bool kicks_valid_ = false;
  // advance() left the step's closing half kick to the next. While it is set, the kick factors
  // are valid (advance() refreshes them after its forces; every mutator closes the step first).
  bool kick_pending_ = false;
  // Particle i's velocity and spin at the full step: as stored, or closed on copies while the
  // step is open, as finish_step() will close it (the kinetic energy, the speed failure).
  void full_step_velocities(std::size_t i, Vec3& v, Vec3& omega) const;
  void refresh_kicks();
  double time_ = 0.0;
  std::int64_t steps_ = 0;
  std::int64_t rebuilds_ = 0;
  std::size_t touching_pairs_ = 0;
  double max_overlap_ratio_ = 0.0; // of the last force evaluation
  bool cohesive_ = false;          // some law acts beyond contact (JKR): open pairs are checked
  double max_speed2_ = 0.0;        // of the last step
  std::size_t capped_ = 0;         // particles slowed to the velocity cap in the last step
  bool time_stages_ = false;
  std::optional<ThreadCountChoice> thread_choice_;
  StageSeconds stage_seconds_;
  // The batched pair stage's calls and, per thread on average, their scans of the candidates, in
  // stage_ticks(): the scan's share of the pair stage.
  double pair_ticks_ = 0.0, scan_ticks_ = 0.0;
};

} // namespace tamp::engine
