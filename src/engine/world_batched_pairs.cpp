// The fast path of the particle-pair forces, for a bed whose particle pairs all have one law:
// touching pairs gathered into batches, evaluated by the batched Hertz-Mindlin kernel or by the
// batched kinematics and the law's own function, and added to the particles as each thread goes.
// The results are the scalar path's (world.cpp), bit for bit.
#include <algorithm>
#include <array>
#include <chrono>
#include <cstddef>
#include <new>
#include <omp.h>
#include <type_traits>
#include <variant>

#include "contact/rolling/constant_torque.hpp"

#include "engine/avx512.hpp"
#include "engine/law_in_batch.hpp"
#include "engine/normal_batch.hpp"
#include "engine/pair_batch.hpp"
#include "engine/pair_particles_gather.hpp"
#include "engine/pair_selection.hpp"
#include "engine/parallel_region.hpp"
#include "engine/world.hpp"

namespace tamp::engine {

namespace {
// The rows of position and radius are copied in blocks of this many particles, one per thread
// at a time.
constexpr std::size_t kRowsBlock = 256;

// A law whose normal part runs batched (engine/law_in_batch.hpp's evaluate_normal_part_batched),
// for the batch's pairs. None is opened (a cohesive law's caller marks those pulled beyond their
// range).
template <std::size_t N, class NormalPart>
void pairs_normal_part_batched(const std::array<std::size_t, N>& offsets, NormalPart normal_part,
                               const std::uint32_t* slot, ContactStore& c, PairBatch& b,
                               std::uint8_t* opened) {
  evaluate_normal_part_batched(offsets, normal_part, slot, c.state, b);
  std::fill_n(opened, b.size, std::uint8_t{0});
}

// The batch's torques (its kernels': the arms' alone) with the model's rolling friction added, as
// the scalar path adds it to each. Without rolling friction they stay as they are: rolling_torque()
// would add zeros.
void add_rolling_torques(const contact::ContactModel& model, PairBatch& b,
                         const std::uint32_t* slot, const ContactStore& c, const ParticleStore& p,
                         double dt) {
  if (!(model.rolling_friction > 0.0)) return;
  for (std::size_t q = 0; q < b.size; ++q) {
    const std::uint32_t k = slot[q];
    b.inertia_i[q] = p.inertia[c.pairs[k].i], b.inertia_j[q] = p.inertia[c.pairs[k].j];
  }
  add_rolling_torques_batch(model.rolling_friction, dt, b);
}

// Law I (an alternative of contact::Law) for the batch's contacts, from the kinematics kernel's
// output, as World::compute_pair_forces evaluates it; `opened[q]` = 1 where a cohesive contact
// was pulled beyond its range (it gets no force). The tangential springs are computed for the
// whole batch at once afterwards (a third of EEPA's run was the spring's call, contact by
// contact, and its branches).
template <std::size_t I>
void evaluate_law(const contact::ContactModel& model, PairBatch& b, const std::uint32_t* slot,
                  ContactStore& c, const ParticleStore& p, double dt, std::uint8_t* opened) {
  using Params = std::variant_alternative_t<I, contact::Law>;
  using State = typename Params::Law::State;
  static_assert(defers_spring<Params, State>, "the law's evaluate() must take a spring policy");
  static_assert(offsetof(State, xi) == 0, "the batch writes the spring at the slot's start");
  const Params& params = *std::get_if<I>(&model.law);
  // `policy...`: what the law takes after the spring (EEPA: its exponents).
  auto each_contact = [&](auto... policy) {
    for (std::size_t q = 0; q < b.size; ++q) {
      const std::uint32_t k = slot[q];
      const contact::Kinematics kin = kinematics_of(b, q, dt);
      State& s = *std::launder(reinterpret_cast<State*>(c.state[k]));
      const auto [f, next] = contact::evaluate(params, s, kin, SpringLater{&b, q}, policy...);
      contact::copy_state(next, s);
      opened[q] = kin.overlap <= 0.0 && !contact::still_bonded(s);
      b.fn[q] = f.normal;
    }
  };
  if constexpr (std::is_same_v<Params, contact::Luding::Params>) {
    // The whole normal part in one vectorised pass (1.7x Hertz-Mindlin's touching work before).
    pairs_normal_part_batched(
        std::array{offsetof(State, delta_max)}, [&] { evaluate_luding_normal_batch(params, b); },
        slot, c, b, opened);
  } else if constexpr (std::is_same_v<Params, contact::Tabulated::Params>) {
    // Likewise (its touching work was 2.3x Hertz-Mindlin's, contact by contact).
    pairs_normal_part_batched(
        std::array{offsetof(State, h_max), offsetof(State, f0), offsetof(State, a0)},
        [&] { evaluate_tabulated_normal_batch(params, b); }, slot, c, b, opened);
  } else if constexpr (std::is_same_v<Params, contact::SoEquilibrium::Params>) {
    // Likewise, its update of h_eq contact by contact where it moves (1.5-1.75x Hertz-Mindlin's
    // whole run per contact before, contact by contact).
    pairs_normal_part_batched(
        std::array{offsetof(State, h_eq), offsetof(State, fused)},
        [&] { evaluate_so_equilibrium_normal_batch(params, dt, b); }, slot, c, b, opened);
  } else if constexpr (std::is_same_v<Params, contact::Storakers::Params>) {
    // Likewise, its pow, exp and cbrt only for the contacts whose branch needs them (1.5x
    // Hertz-Mindlin's whole run per contact before, contact by contact); a bond that broke beyond
    // contact opens the pair, as each_contact() finds it.
    double stiffness[PairBatch::kCapacity]; // (the walls' sums read it; the pairs do not)
    pairs_normal_part_batched(
        kStorakersHistory, [&] { evaluate_storakers_normal_batch(params, b, stiffness); }, slot, c,
        b, opened);
    for (std::size_t q = 0; q < b.size; ++q)
      opened[q] = b.overlap[q] <= 0.0 && b.history[4][q] == 0.0;
  } else if constexpr (std::is_same_v<Params, contact::Eepa::Params>) {
    // EEPA's usual exponents at compile time (Hertz-like 3/2, linear 1): 16 % off its die
    // benchmark.
    using Hertzian = contact::eepa_detail::FixedExponents<3, 3>;
    using Linear = contact::eepa_detail::FixedExponents<2, 2>;
    if (Hertzian::fit(params)) { // and at 3/2 its whole normal part batched
      pairs_normal_part_batched(
          std::array{offsetof(State, delta_max), offsetof(State, delta_p), offsetof(State, k_adh)},
          [&] { evaluate_eepa_hertzian_normal_batch(params, b); }, slot, c, b, opened);
    } else if (Linear::fit(params))
      each_contact(Linear{});
    else
      each_contact();
  } else {
    each_contact();
  }
  finish_tangential_batch(dt, params.coulomb_limit,
                          std::is_same_v<Params, contact::Storakers::Params>, b);
  // (The springs are stored with the forces, World::compute_pair_forces_batched.)
  add_rolling_torques(model, b, slot, c, p, dt);
}

} // namespace

void World::find_uniform_pair_model() {
  uniform_pair_model_ = -1;
  std::vector<std::uint8_t>& present = material_present_; // (the walls' batched path reads it)
  present.assign(n_materials_, 0);
  for (const std::uint16_t m : particles.material) present[m] = 1;
  int common = -1;
  for (std::size_t a = 0; a < n_materials_; ++a)
    for (std::size_t b = 0; b < n_materials_; ++b) {
      if (!present[a] || !present[b]) continue;
      const int m = model_of_pair_[a * n_materials_ + b];
      if (common >= 0 && m != common) return; // two laws among the particles
      common = m;
    }
  uniform_pair_model_ = common;
}

void World::mark_shared_particles(int threads, std::size_t batches) {
  const auto& c = contacts_;
  const std::size_t n = particles.size();
  const auto t_count = static_cast<std::size_t>(threads);
  // Each thread a contiguous range of batches of about equal time. A touching pair costs about
  // four times an open one; and threads are not equally fast (on this project's 2-core machine
  // the second ran 30 % slower, whichever half of the pairs it had): the shares follow each
  // thread's measured speed since the last split. The split changes no result.
  constexpr std::size_t kTouchingWeight = 4;
  std::vector<std::size_t> work(batches, 0);
  for (std::size_t k = 0; k < c.size(); ++k)
    work[k / PairBatch::kCapacity] += 1 + (c.touching[k] ? kTouchingWeight - 1 : 0);
  std::size_t total = 0;
  for (const std::size_t w : work) total += w;
  if (thread_share_.size() != t_count)
    thread_share_.assign(t_count, 1.0 / static_cast<double>(threads));
  if (thread_seconds_.size() == t_count) {
    std::vector<double> speed(t_count, 0.0);
    double sum = 0.0;
    bool measured = true;
    for (std::size_t t = 0; t < t_count; ++t) {
      measured = measured && thread_seconds_[t] > 0.0 && thread_work_[t] > 0.0;
      speed[t] = measured ? thread_work_[t] / thread_seconds_[t] : 0.0;
      sum += speed[t];
    }
    if (measured) // halfway to the measured shares: no see-saw on noisy timings
      for (std::size_t t = 0; t < t_count; ++t)
        thread_share_[t] = 0.5 * thread_share_[t] + 0.5 * speed[t] / sum;
  }
  thread_seconds_.assign(t_count, 0.0);
  thread_work_.assign(t_count, 0.0);
  thread_first_batch_.assign(t_count + 1, batches);
  thread_first_batch_[0] = 0;
  std::size_t done = 0, t = 1;
  double due = thread_share_[0] * static_cast<double>(total);
  for (std::size_t b = 0; b < batches && t < t_count; ++b) {
    while (t < t_count && static_cast<double>(done) >= due) {
      thread_first_batch_[t] = b;
      due += thread_share_[t++] * static_cast<double>(total);
    }
    done += work[b];
  }
  batch_work_ = std::move(work);
  owned_.split_like_pairs(c.pairs, thread_first_batch_, PairBatch::kCapacity, n);
  // The thread of a pair: the last range that starts at or before its batch.
  auto thread_of = [&](std::uint32_t pair) {
    const std::size_t b = pair / PairBatch::kCapacity;
    return std::upper_bound(thread_first_batch_.begin(), thread_first_batch_.end() - 1, b) -
           thread_first_batch_.begin();
  };
  shared_.assign(n, 0);
  shared_list_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (c.offset[i] == c.offset[i + 1]) continue;
    // Entries are in increasing pair order: the first and the last bound the particle's pairs.
    const std::uint32_t first = c.pair_of[c.offset[i]] >> 1;
    const std::uint32_t last = c.pair_of[c.offset[i + 1] - 1] >> 1;
    if (thread_of(first) != thread_of(last)) {
      shared_[i] = 1;
      shared_list_.push_back(static_cast<std::uint32_t>(i));
    }
  }
  contacts_.keep_results_of(shared_); // the rows of the pairs summed after the loop
  shared_threads_ = threads;
}

void World::compute_pair_forces_batched(const bool forces_preset, const bool with_walls,
                                        const bool rows_written) {
  const contact::ContactModel& model = models_[static_cast<std::size_t>(uniform_pair_model_)];
  const auto* hertz_mindlin = std::get_if<contact::HertzMindlin::Params>(&model.law);
  // The whole of Hertz-Mindlin in one kernel (its rolling friction added after it); any other law
  // through the kinematics kernel and the law's own function.
  const bool hm_kernel = hertz_mindlin != nullptr;
  const bool cohesive = model.acts_beyond_contact();
  auto& p = particles;
  auto& c = contacts_;
  const std::size_t n_particles = p.size();
  const std::size_t np = c.size();
  const std::size_t batches = (np + PairBatch::kCapacity - 1) / PairBatch::kCapacity;
  const double dt = settings_.dt;
  const Vec3 g = gravity_per_mass(); // on the real mass
  // The rows serve the scans eight at a time only (the walls' too, which follow).
  const bool rows = avx512_available();
  if (rows) position_radius_.resize(n_particles);
  // The walls share the region where the bed is large enough for threads at all (a wall's own
  // regions take them from kParallelMin entries).
  const int threads =
      np >= kParallelMin || (with_walls && n_particles >= kParallelMin) ? omp_get_max_threads() : 1;
  std::size_t touching = 0;
  double worst = 0.0, scan_ticks = 0.0, wall_seconds = 0.0;
  const bool clock = time_stages_;
  const std::uint64_t call_start = clock ? stage_ticks() : 0;
  std::uint64_t wall_ticks = 0;
  // Marked before the region (the region's team is `threads` strong: OpenMP's dynamic
  // adjustment is off), so that no `single` and its barrier is needed in it.
  if (shared_threads_ != threads || shared_.size() != n_particles ||
      c.result_rows() != ContactStore::ResultRows::listed)
    mark_shared_particles(threads, std::max<std::size_t>(batches, 1));
  // (engine/parallel_region.hpp: on one thread, no OpenMP team and none of its barriers)
  parallel_region(threads, [&](const std::size_t t, const std::size_t t_count) {
    std::size_t my_touching = 0;
    double my_worst = 0.0, my_scan_ticks = 0.0;
    // The scans' rows of position and radius (engine/position_radius_rows.hpp), unless the
    // particles' pass wrote them.
    if (rows && !rows_written) {
#pragma omp for schedule(static)
      for (std::size_t b = 0; b < n_particles; b += kRowsBlock)
        position_radius_.copy(p, b, std::min(n_particles, b + kRowsBlock));
    }
    if (!forces_preset) { // (set by the step's particles' pass: World::advance)
#pragma omp for schedule(static)
      for (std::size_t i = 0; i < n_particles; ++i)
        if (!shared_[i]) {
          p.force[i] = p.mass[i] * g;
          p.torque[i] = {};
        }
    }
    PairBatch& batch = this_threads_batch();
    std::uint32_t slot[PairBatch::kCapacity];
    std::uint8_t opened[PairBatch::kCapacity] = {};
    const std::size_t first_batch = thread_first_batch_[t], end_batch = thread_first_batch_[t + 1];
    const double started = omp_get_wtime();
    double done = 0.0;
    for (std::size_t block = first_batch; block < end_batch; ++block)
      done += static_cast<double>(batch_work_[block]);
    // Each batch takes the touching pairs of as many candidates as fill it (engine/
    // pair_selection.hpp). The pairs are evaluated and added in candidate order whatever the
    // batches: the same bits.
    const std::size_t range_begin = std::min(np, first_batch * PairBatch::kCapacity);
    const std::size_t range_end = std::min(np, end_batch * PairBatch::kCapacity);
    ParticleSweep sweep = ParticleSweep::from(range_begin < np ? c.pairs[range_begin].i : 0);
    for (std::size_t next = range_begin; next < range_end;) {
      PairSelection selected;
      const std::uint64_t scan_start = clock ? stage_ticks() : 0;
      // Which pairs touch; pairs that have just come apart are opened, their slots zeroed.
      next = select_touching(c, p, position_radius_.data(), next, range_end, cohesive,
                             settings_.periodic, sweep, batch, slot, selected);
      for (std::size_t o = 0; o < selected.opened; ++o) {
        const std::uint32_t k = selected.opened_slot[o];
        c.touching[k] = 0;
        c.state.clear(k);
        c.clear_results(k);
      }
      const std::size_t n = selected.touching;
      if (clock) my_scan_ticks += static_cast<double>(stage_ticks() - scan_start);
      // The rest of the touching pairs' kinematics (and Hertz-Mindlin's springs: its State is
      // its spring), engine/pair_particles_gather.hpp.
      gather_pair_particles(c, p, slot, n, hm_kernel, batch);
      batch.size = n;
      if (hm_kernel) {
        evaluate_hertz_mindlin_batch(*hertz_mindlin, dt, batch);
        add_rolling_torques(model, batch, slot, c, p, dt);
      } else {
        compute_batch_kinematics(batch);
        for_law_alternative(model.law, [&](auto law) {
          evaluate_law<decltype(law)::value>(model, batch, slot, c, p, dt, opened);
        });
      }
      std::size_t broken = 0;
      // Store the results; add them to the particles this thread owns, in pair order.
      for (std::size_t q = 0; q < n; ++q) {
        const std::uint32_t k = slot[q], i = c.pairs[k].i, j = c.pairs[k].j;
        my_worst = std::max(my_worst, batch.overlap_ratio[q]);
        if (opened[q]) { // a cohesive contact pulled beyond its range: open, no force
          c.touching[k] = 0;
          c.state.clear(k);
          c.clear_results(k);
          ++broken;
          continue;
        }
        const Vec3 fj{batch.fx[q], batch.fy[q], batch.fz[q]};
        const Vec3 ti{batch.tix[q], batch.tiy[q], batch.tiz[q]};
        const Vec3 tj{batch.tjx[q], batch.tjy[q], batch.tjz[q]};
        double* xi = c.state[k]; // the tangential spring, at the State's start for every law
        xi[0] = batch.ox[q], xi[1] = batch.oy[q], xi[2] = batch.oz[q];
        c.touching[k] = 1;
        if (shared_[i] | shared_[j]) { // summed below (a private end's results are not read)
          const std::uint32_t r = c.result_row[k];
          c.row_force[r] = fj;
          c.row_torque_i[r] = ti;
          c.row_torque_j[r] = tj;
        }
        if (!shared_[i]) {
          p.force[i] -= fj;
          p.torque[i] += ti;
        }
        if (!shared_[j]) {
          p.force[j] += fj;
          p.torque[j] += tj;
        }
      }
      my_touching += n - broken;
    }
    thread_seconds_[t] += omp_get_wtime() - started;
    thread_work_[t] += done;
#pragma omp critical(tamp_pair_stage_totals)
    {
      touching += my_touching;
      worst = std::max(worst, my_worst);
      scan_ticks += my_scan_ticks;
    }
#pragma omp barrier
    // The shared particles, as gather_forces() sums them: gravity, then every pair in order; each
    // by the thread that owns it (engine/particle_ownership.hpp), which meets the walls with it
    // next.
    const ParticleRange mine = owned_.of(t, t_count, n_particles);
    const ParticleRange my_shared = part_in(shared_list_, mine);
    for (std::size_t s = my_shared.begin; s < my_shared.end; ++s) {
      const std::uint32_t i = shared_list_[s];
      const ContactStore::Sums sums = c.sums_of(i, p.mass[i] * g);
      p.force[i] = sums.force;
      p.torque[i] = sums.torque;
    }
    if (with_walls) { // each particle's walls in their order, after its pair forces
      const auto wall_start = clock && t == 0 ? std::chrono::steady_clock::now()
                                              : std::chrono::steady_clock::time_point{};
      const std::uint64_t wall_tick_start = clock && t == 0 ? stage_ticks() : 0;
      double my_wall_worst = 0.0;
      const double* wall_rows = rows ? position_radius_.data() : nullptr; // (eight at a time)
      for (std::size_t w = 0; w < walls.size(); ++w) {
        const ParticleRange entries = part_in(wall_contacts_[w].particle, mine);
        my_wall_worst =
            std::max(my_wall_worst, wall_forces_of_entries(w, *wall_models_[w], entries.begin,
                                                           entries.end, wall_rows));
      }
      if (clock && t == 0) {
        wall_seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
        wall_ticks = stage_ticks() - wall_tick_start;
      }
#pragma omp critical(tamp_pair_stage_totals)
      worst = std::max(worst, my_wall_worst);
    }
  });
  position_radius_current_ = rows; // (copied in the region above)
  touching_pairs_ = touching;
  max_overlap_ratio_ = worst;
  if (clock) {
    // The walls' time (thread 0's) is theirs, not the pair stage's.
    pair_ticks_ += static_cast<double>(stage_ticks() - call_start - wall_ticks);
    scan_ticks_ += scan_ticks / static_cast<double>(threads);
    stage_seconds_.pairs -= wall_seconds;
    stage_seconds_.walls += wall_seconds;
  }
}

} // namespace tamp::engine
