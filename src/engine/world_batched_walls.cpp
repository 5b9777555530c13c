// The fast path of one wall's forces, for a wall whose particles all meet it with one law: each
// run of 64 of its entries finds which touch (and, for a law that acts beyond contact, which it
// still holds) and their sphere-wall kinematics (engine/wall_selection.hpp: eight at a time where
// it can), evaluates the law's normal part (Hertz-Mindlin's and Storakers' for the whole run,
// engine/normal_batch.hpp; the others contact by contact), then the tangential springs and the
// rolling torques of the whole run in the batch kernels (engine/pair_batch.hpp). The results are
// World::compute_wall_forces' scalar loop's, bit for bit: the same operations in the same order,
// and each particle meets a wall once.
#include <algorithm>
#include <array>
#include <cstddef>
#include <new>
#include <omp.h>
#include <type_traits>
#include <variant>

#include "engine/avx512.hpp"
#include "engine/law_in_batch.hpp"
#include "engine/normal_batch.hpp"
#include "engine/pair_batch.hpp"
#include "engine/parallel_region.hpp"
#include "engine/wall_selection.hpp"
#include "engine/world.hpp"

namespace tamp::engine {

namespace {
// Law I (an alternative of contact::Law) for the batch's wall contacts: the normal part and the
// law's new history, the spring left to finish_tangential_batch; the stiffness per contact.
template <std::size_t I>
void evaluate_wall_law(const contact::ContactModel& model, PairBatch& b, const std::uint32_t* entry,
                       WallContacts& wc, double dt, double* stiffness) {
  using Params = std::variant_alternative_t<I, contact::Law>;
  using State = typename Params::Law::State;
  static_assert(defers_spring<Params, State>, "the law's evaluate() must take a spring policy");
  static_assert(offsetof(State, xi) == 0, "the batch writes the spring at the slot's start");
  const Params& params = *std::get_if<I>(&model.law);
  if constexpr (std::is_same_v<Params, contact::HertzMindlin::Params>) {
    // Its normal part in one vectorised pass (its State is the spring alone): a die wall's
    // contacts cost 1.6 times a particle pair's, contact by contact.
    evaluate_normal_part_batched(
        std::array<std::size_t, 0>{},
        [&] { evaluate_hertz_mindlin_normal_batch(params, b, stiffness); }, entry, wc.state, b);
  } else if constexpr (std::is_same_v<Params, contact::Storakers::Params>) {
    evaluate_normal_part_batched(
        kStorakersHistory, [&] { evaluate_storakers_normal_batch(params, b, stiffness); }, entry,
        wc.state, b);
  } else {
    for (std::size_t q = 0; q < b.size; ++q) {
      const contact::Kinematics kin = kinematics_of(b, q, dt);
      State& s = *std::launder(reinterpret_cast<State*>(wc.state[entry[q]]));
      const auto [f, next] = contact::evaluate(params, s, kin, SpringLater{&b, q});
      contact::copy_state(next, s);
      b.fn[q] = f.normal;
      stiffness[q] = f.stiffness;
    }
  }
  finish_tangential_batch(dt, params.coulomb_limit,
                          std::is_same_v<Params, contact::Storakers::Params>, b);
}

} // namespace

const contact::ContactModel* World::batched_wall_model(const Wall& wall) const {
  if (reference_only_ || !wall.active || material_present_.size() != n_materials_) return nullptr;
  const contact::ContactModel* common = nullptr;
  for (std::size_t a = 0; a < n_materials_; ++a) {
    if (!material_present_[a]) continue;
    const contact::ContactModel* m = &model(static_cast<std::uint16_t>(a), wall.material);
    if (common != nullptr && m != common) return nullptr; // two laws at this wall
    common = m;
  }
  return common;
}

bool World::find_batched_wall_models() {
  wall_models_.clear();
  for (const Wall& wall : walls) {
    const contact::ContactModel* m = batched_wall_model(wall);
    if (m == nullptr) return false;
    wall_models_.push_back(m);
  }
  return true;
}

double World::wall_forces_of_entries(const std::size_t w, const contact::ContactModel& model,
                                     const std::size_t begin, const std::size_t end,
                                     const double* rows) {
  auto& p = particles;
  const Wall& wall = walls[w];
  WallContacts& wc = wall_contacts_[w];
  const double dt = settings_.dt;
  const Vec3 v_wall = wall.velocity();
  // A cohesive law's contacts are held beyond contact while their bonds hold (Storakers' bonding
  // cost its die benchmark's walls three times Hertz-Mindlin's, in the scalar loop).
  const bool holds_apart = model.acts_beyond_contact();
  double worst = 0.0;
  PairBatch& b = this_threads_batch();
  std::uint32_t entry[PairBatch::kCapacity];
  double stiffness[PairBatch::kCapacity];
  for (std::size_t start = begin; start < end; start += PairBatch::kCapacity) {
    WallSelection selected;
    selected.worst = worst;
    select_wall_touching(wall, wc, p, rows, v_wall, holds_apart, start,
                         std::min(end, start + PairBatch::kCapacity), b, entry, selected);
    for (std::size_t o = 0; o < selected.opened; ++o) wc.open(selected.opened_entry[o]);
    worst = selected.worst;
    const std::size_t n = selected.touching;
    b.size = n;
    for_law_alternative(model.law, [&](auto law) {
      evaluate_wall_law<decltype(law)::value>(model, b, entry, wc, dt, stiffness);
    });
    // The j side of the batch (the wall's) is computed too and not read.
    if (model.rolling_friction > 0.0) add_rolling_torques_batch(model.rolling_friction, dt, b);
    for (std::size_t q = 0; q < n; ++q) {
      const std::size_t e = entry[q], i = wc.particle[e];
      if (holds_apart && selected.held[q] && !contact::still_bonded(model, wc.state[e])) {
        wc.open(e); // held apart, and its bond broke in this evaluation
        continue;
      }
      double* xi = wc.state[e]; // the tangential spring, at the State's start for every law
      xi[0] = b.ox[q], xi[1] = b.oy[q], xi[2] = b.oz[q];
      wc.touching[e] = 1;
      const Vec3 f_wall{b.fx[q], b.fy[q], b.fz[q]};
      wc.force_on_wall[e] = f_wall;
      wc.normal_force[e] = b.fn[q];
      wc.stiffness[e] = stiffness[q];
      p.force[i] -= f_wall;
      p.torque[i] += Vec3{b.tix[q], b.tiy[q], b.tiz[q]};
    }
  }
  return worst;
}

double World::compute_wall_forces_batched(const std::size_t w, const contact::ContactModel& model) {
  const WallContacts& wc = wall_contacts_[w];
  const std::size_t count = wc.size();
  const double* rows = avx512_available() ? position_radius_rows() : nullptr; // (eight at a time)
  double worst = 0.0;
  // (engine/parallel_region.hpp: on one thread, no OpenMP team and none of its barriers)
  parallel_region(count >= kParallelMin ? omp_get_max_threads() : 1,
                  [&](const std::size_t t, const std::size_t threads) {
                    // Each thread the entries of the particles it owns.
                    const ParticleRange mine =
                        threads > 1 ? part_in(wc.particle, owned_.of(t, threads, particles.size()))
                                    : ParticleRange{0, count};
                    const double my_worst =
                        wall_forces_of_entries(w, model, mine.begin, mine.end, rows);
#pragma omp critical(tamp_wall_stage_worst)
                    worst = std::max(worst, my_worst);
                  });
  return worst;
}

} // namespace tamp::engine
