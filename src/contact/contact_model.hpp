#pragma once
// The resolved law of one material pair (particle-particle or particle-wall). Laws are a closed
// std::variant, so adding a law adds one alternative, not a type per combination. Each law's
// Params names its law (Params::Law), whose State is the per-contact history.
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>

#include "contact/eepa.hpp"
#include "contact/hertz_mindlin.hpp"
#include "contact/luding.hpp"
#include "contact/rolling/constant_torque.hpp"

namespace tamp::contact {

using Law = std::variant<HertzMindlin::Params, Luding::Params, Eepa::Params>;
// A value-initialised LawState (the first alternative) means "no history yet" for every law.
using LawState = std::variant<HertzMindlin::State, Luding::State, Eepa::State>;
static_assert(std::is_trivially_copyable_v<LawState>, "checkpoints copy contact states as bytes");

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
  std::string_view keyword() const noexcept {
    return std::visit([](const auto& p) { return std::decay_t<decltype(p)>::Law::kKeyword; }, law);
  }
};

inline std::pair<ContactForce, LawState> evaluate(const ContactModel& m, const LawState& s,
                                                  const Kinematics& k) noexcept {
  return std::visit(
      [&](const auto& p) -> std::pair<ContactForce, LawState> {
        using State = typename std::decay_t<decltype(p)>::Law::State;
        const State* own = std::get_if<State>(&s);
        const auto [f, next] = evaluate(p, own ? *own : State{}, k);
        return {f, LawState{next}};
      },
      m.law);
}

// The history as seen from the other body (i and j swapped): the tangential spring is the
// displacement of j relative to i, so it changes sign; scalar histories do not.
inline LawState swapped(const LawState& s) noexcept {
  return std::visit(
      [](auto st) -> LawState {
        st.xi = -st.xi;
        return st;
      },
      s);
}

inline Vec3 tangential_spring_of(const LawState& s) noexcept {
  return std::visit([](const auto& st) { return st.xi; }, s);
}

} // namespace tamp::contact
