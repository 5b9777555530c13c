#pragma once
// What the batched paths (engine/world_batched_pairs.cpp, engine/world_batched_walls.cpp) hand a
// law's evaluate(): a batch contact's kinematics, and a spring policy that leaves the springs of
// the whole batch to finish_tangential_batch (engine/pair_batch.hpp); and what they hand a law
// whose normal part runs batched (engine/normal_batch.hpp): its history in the batch.
#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <utility>
#include <variant>

#include "contact/contact_model.hpp"
#include "contact/tangential/spring.hpp"
#include "engine/law_state_array.hpp"
#include "engine/pair_batch.hpp"

namespace tamp::engine {

// What a law sees of batch contact q, from the kinematics kernel's output (or the walls' own).
inline contact::Kinematics kinematics_of(const PairBatch& b, std::size_t q, double dt) noexcept {
  contact::Kinematics kin;
  kin.overlap = b.overlap[q];
  kin.overlap_rate = b.overlap_rate[q];
  kin.normal = {b.nx[q], b.ny[q], b.nz[q]};
  kin.v_tangential = {b.vtx[q], b.vty[q], b.vtz[q]};
  kin.r_eff = b.r_eff[q];
  kin.m_eff = b.m_eff[q];
  kin.dt = dt;
  return kin;
}

// The spring policy of the laws' evaluate() (contact/tangential/spring.hpp) that leaves the spring
// to finish_tangential_batch: it records what the law passes in and returns the spring unchanged
// and no force, which the batch then replaces.
struct SpringLater {
  PairBatch* b;
  std::size_t q;
  contact::TangentialResult operator()(const Vec3& xi_old, const Vec3&, const Vec3&, double,
                                       double kt, double ct, double f_limit,
                                       contact::CoulombLimit) const noexcept {
    b->xix[q] = xi_old.x, b->xiy[q] = xi_old.y, b->xiz[q] = xi_old.z;
    b->kt[q] = kt, b->ct[q] = ct, b->limit[q] = f_limit;
    return {Vec3{}, xi_old};
  }
};

// A law whose normal part runs batched, for the batch's contacts, whose histories are
// state[slot[q]]: the spring (the State's first three words) and the history values at the given
// byte offsets of the State into the batch, `normal_part()`, and the history values back (the
// springs are stored with the forces, later).
template <std::size_t N, class NormalPart>
void evaluate_normal_part_batched(const std::array<std::size_t, N>& offsets, NormalPart normal_part,
                                  const std::uint32_t* slot, LawStateArray& state, PairBatch& b) {
  static_assert(N <= PairBatch::kHistoryValues);
  for (std::size_t q = 0; q < b.size; ++q) {
    const double* s = state[slot[q]];
    b.xix[q] = s[0], b.xiy[q] = s[1], b.xiz[q] = s[2];
    for (std::size_t v = 0; v < N; ++v) b.history[v][q] = s[offsets[v] / sizeof(double)];
  }
  normal_part();
  for (std::size_t q = 0; q < b.size; ++q) {
    double* s = state[slot[q]];
    for (std::size_t v = 0; v < N; ++v) s[offsets[v] / sizeof(double)] = b.history[v][q];
  }
}

// Storakers' history values, as evaluate_storakers_normal_batch takes them.
inline constexpr std::array kStorakersHistory{
    offsetof(contact::Storakers::State, delta_max), offsetof(contact::Storakers::State, force_max),
    offsetof(contact::Storakers::State, delta_el), offsetof(contact::Storakers::State, p0),
    offsetof(contact::Storakers::State, bonded)};

// Calls f(std::integral_constant<std::size_t, I>{}) for I = law.index(): the batched paths' code
// for each law, instantiated once per alternative of contact::Law (new laws included).
template <class F> void for_law_alternative(const contact::Law& law, F&& f) {
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (void)((law.index() == I ? (f(std::integral_constant<std::size_t, I>{}), true) : false) || ...);
  }
  (std::make_index_sequence<std::variant_size_v<contact::Law>>{});
}

// Whether a law's evaluate() takes a spring policy. Every law does, and uses the result only as
// its tangential force and new spring, with the spring the first word of the State (Storakers'
// law drops the spring where its stiffness vanishes: finish_tangential_batch drops the same).
template <class Params, class State>
constexpr bool defers_spring = requires(const Params& p, const State& s, contact::Kinematics k) {
  contact::evaluate(p, s, k, SpringLater{});
};

} // namespace tamp::engine
