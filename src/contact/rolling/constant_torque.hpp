#pragma once
// EDEM "standard" rolling friction: a constant directional torque on each body,
//   tau_i = -mu_r F_n R_i omega_hat_i
// (Altair EDEM help, "Standard Rolling Friction Model"; physics/contact-laws.md M1).
// It uses each body's own angular velocity, so it is not objective (it also brakes a pair that
// rotates rigidly together); it is kept for EDEM parity.
#include <algorithm>
#include <cmath>

#include "core/vec3.hpp"

namespace tamp::contact {

// Torque on one body. The magnitude is capped so that this torque alone cannot reverse the body's
// spin within one step (|tau| dt <= I |omega|); otherwise omega chatters around zero.
inline Vec3 rolling_torque(double mu_r, double fn, double radius, const Vec3& omega, double inertia,
                           double dt) noexcept {
  if (mu_r <= 0.0 || fn <= 0.0) return Vec3{}; // before the root: most laws run without it
  const double w = norm(omega);
  if (w == 0.0) return Vec3{};
  const double magnitude = std::min(mu_r * fn * radius, inertia * w / dt);
  return omega * (-magnitude / w);
}

} // namespace tamp::contact
