#pragma once
// The resolved law of one material pair (particle-particle or particle-wall). Normal-tangential
// laws are a closed std::variant, so adding a law adds one alternative, not a type per combination.
#include <string>
#include <variant>

#include "contact/hertz_mindlin.hpp"
#include "contact/rolling/constant_torque.hpp"

namespace tamp::contact {

using Law = std::variant<HertzMindlin::Params>;
using LawState = HertzMindlin::State;

struct ContactModel {
  Law law;
  double rolling_friction = 0.0; // mu_r [-], EDEM constant directional torque
  // Stiffness-based critical time step at a given overlap, for time-step selection and checks.
  double critical_dt(double m_eff, double r_eff, double overlap) const noexcept {
    return std::visit(
        [&](const auto& p) { return HertzMindlin::critical_dt(p, m_eff, r_eff, overlap); }, law);
  }
};

inline std::pair<ContactForce, LawState> evaluate(const ContactModel& m, const LawState& s,
                                                  const Kinematics& k) noexcept {
  return std::visit([&](const auto& p) { return evaluate(p, s, k); }, m.law);
}

} // namespace tamp::contact
