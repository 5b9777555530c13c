#pragma once
// The resolved law of one material pair (particle-particle or particle-wall). Laws are a closed
// std::variant, so adding a law adds one alternative, not a type per combination. Each law's
// Params names its law (Params::Law), whose State is the per-contact history.
#include <array>
#include <cstddef>
#include <cstring>
#include <new>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>

#include "contact/eepa.hpp"
#include "contact/hertz_mindlin.hpp"
#include "contact/jkr.hpp"
#include "contact/luding.hpp"
#include "contact/rolling/constant_torque.hpp"
#include "contact/so_equilibrium.hpp"
#include "contact/storakers.hpp"
#include "contact/tabulated.hpp"

namespace tamp::contact {

using Law = std::variant<HertzMindlin::Params, Luding::Params, Eepa::Params, Jkr::Params,
                         SoEquilibrium::Params, Storakers::Params, Tabulated::Params>;

// A contact's history is stored as raw words (doubles), not as a variant: each law's State is a
// struct of doubles that starts with the tangential spring xi, and all-zero words are a fresh
// State of every law. The engine keeps its contacts' histories at the size of the largest State
// among the laws in use (engine/law_state_array.hpp): 3 words for Hertz-Mindlin instead of the
// 72-byte variant, which made the force loop move three times the bytes it needed.
inline constexpr std::size_t kMaxStateWords = 8;
// One contact's history outside the engine's arrays (the single-contact lab, tests).
using StateSlot = std::array<double, kMaxStateWords>;

template <class Law> constexpr bool fits_state_slot() {
  using State = typename Law::State;
  return std::is_trivially_copyable_v<State> && std::is_standard_layout_v<State> &&
         alignof(State) <= alignof(double) && sizeof(State) % sizeof(double) == 0 &&
         sizeof(State) <= sizeof(StateSlot) && offsetof(State, xi) == 0;
}
static_assert(fits_state_slot<HertzMindlin>() && fits_state_slot<Luding>() &&
                  fits_state_slot<Eepa>() && fits_state_slot<Jkr>() &&
                  fits_state_slot<SoEquilibrium>() && fits_state_slot<Storakers>() &&
                  fits_state_slot<Tabulated>(),
              "every law's State is a run of doubles that fits a slot, its spring first");

template <class State> State load_state(const double* slot) noexcept {
  State s;
  std::memcpy(static_cast<void*>(&s), slot, sizeof(State));
  return s;
}
template <class State> void store_state(double* slot, const State& s) noexcept {
  std::memcpy(slot, &s, sizeof(State));
}

// False once a cohesive contact has broken (its law returned a fresh state).
template <class State> bool still_bonded(const State& s) noexcept {
  if constexpr (std::is_same_v<State, Jkr::State> || std::is_same_v<State, Storakers::State>)
    return s.bonded != 0.0;
  else
    return true;
}

struct ContactModel {
  Law law;
  double rolling_friction = 0.0; // mu_r [-], EDEM constant directional torque

  // Stiffness-based critical time step at a given overlap, for time-step selection and checks.
  double critical_dt(double m_eff, double r_eff, double overlap) const noexcept {
    return std::visit(
        [&](const auto& p) {
          return std::decay_t<decltype(p)>::Law::critical_dt(p, m_eff, r_eff, overlap);
        },
        law);
  }
  // How far apart (> 0, in m) a contact that has formed may be pulled before it breaks: only
  // cohesive laws (JKR, Storakers with bonding) act beyond contact.
  double range(double r_eff) const noexcept {
    if (const auto* j = std::get_if<Jkr::Params>(&law)) return -Jkr::separation(*j, r_eff);
    if (const auto* s = std::get_if<Storakers::Params>(&law)) return Storakers::range(*s, r_eff);
    return 0.0;
  }
  bool acts_beyond_contact() const noexcept {
    if (const auto* s = std::get_if<Storakers::Params>(&law)) return s->bond_ratio > 0.0;
    return std::holds_alternative<Jkr::Params>(law);
  }
  std::string_view keyword() const noexcept {
    return std::visit([](const auto& p) { return std::decay_t<decltype(p)>::Law::kKeyword; }, law);
  }
};

// `to = from`, a double at a time. The plain assignment of a State was compiled into 16-byte
// loads of the stack copy that evaluate() had written 8 bytes at a time: such a load cannot take
// its data from the two stores still in flight (no store-to-load forwarding) and waits for them,
// three times per contact-step for the Storakers history (a quarter of its pair stage).
template <class State> inline void copy_state(const State& from, State& to) noexcept {
  static_assert(sizeof(State) % sizeof(double) == 0 && alignof(State) == alignof(double));
  const double* src = reinterpret_cast<const double*>(&from);
  double* dst = reinterpret_cast<double*>(&to);
#pragma GCC unroll 8
  for (std::size_t w = 0; w < sizeof(State) / sizeof(double); ++w) dst[w] = src[w];
}

namespace detail {
template <std::size_t I>
[[gnu::always_inline]] inline ContactForce commit_alternative(const ContactModel& m, double* slot,
                                                              const Kinematics& k) noexcept {
  using P = std::variant_alternative_t<I, Law>;
  using State = typename P::Law::State;
  const P& p = *std::get_if<I>(&m.law);
  // The history is read and written in its slot, as the State it holds (a run of doubles, as
  // fits_state_slot checks): copying it out and back with memcpy made the 64-byte Storakers
  // history round-trip through the stack at every contact-step, 22 % of a bonded bed's run.
  State& s = *std::launder(reinterpret_cast<State*>(slot));
  const auto [f, next] = evaluate(p, s, k);
  copy_state(next, s);
  return f;
}
} // namespace detail

// The engine's evaluate-and-commit: each law's own function, dispatched by a switch that the
// compiler inlines into the force loop, with the history updated in place (a std::visit
// returning a whole variant was not inlined and cost 17 % of the die benchmark).
[[gnu::always_inline]] inline ContactForce evaluate_and_commit(const ContactModel& m, double* slot,
                                                               const Kinematics& k) noexcept {
  static_assert(std::variant_size_v<Law> == 7, "add the new law to this switch");
  switch (m.law.index()) {
  case 0:
    return detail::commit_alternative<0>(m, slot, k);
  case 1:
    return detail::commit_alternative<1>(m, slot, k);
  case 2:
    return detail::commit_alternative<2>(m, slot, k);
  case 3:
    return detail::commit_alternative<3>(m, slot, k);
  case 4:
    return detail::commit_alternative<4>(m, slot, k);
  case 5:
    return detail::commit_alternative<5>(m, slot, k);
  default:
    return detail::commit_alternative<6>(m, slot, k);
  }
}

// The number of words of the law's State.
inline std::size_t state_words(const Law& law) noexcept {
  return std::visit(
      [](const auto& p) {
        return sizeof(typename std::decay_t<decltype(p)>::Law::State) / sizeof(double);
      },
      law);
}

// False once a cohesive contact of model m has broken.
inline bool still_bonded(const ContactModel& m, const double* slot) noexcept {
  return std::visit(
      [&](const auto& p) {
        return still_bonded(load_state<typename std::decay_t<decltype(p)>::Law::State>(slot));
      },
      m.law);
}

// The history as seen from the other body (i and j swapped): the tangential spring is the
// displacement of j relative to i, so it changes sign; scalar histories do not.
inline void swap_sides(double* slot) noexcept {
  for (int c = 0; c < 3; ++c) slot[c] = -slot[c];
}

inline Vec3 tangential_spring_of(const double* slot) noexcept {
  return {slot[0], slot[1], slot[2]};
}

} // namespace tamp::contact
