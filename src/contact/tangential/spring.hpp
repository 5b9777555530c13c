#pragma once
// The tangential spring shared by every law (physics/contact-laws.md section 0.4): the stored
// spring is rotated into the current tangent plane keeping its length, incremented by v_t dt, and
// reset onto Coulomb's limit when the contact slides. Laws differ only in the stiffness, damping
// and limit they pass in.
#include <cmath>

#include "core/vec3.hpp"

namespace tamp::contact {

// Which part of the tangential force Coulomb's limit caps (physics/contact-laws.md M1 leaves it
// open: EDEM does not say). `total`: spring + damping, the spring is reset so that it sits exactly
// at the limit (LAMMPS pair granular). `spring`: the spring alone, and tangential damping is
// dropped while sliding (LIGGGHTS 3.8 `tangential history`), for parity runs with LIGGGHTS.
enum class CoulombLimit { total, spring };

// Rotates a stored tangential spring into the current tangent plane, keeping its length
// (section 0.4 step 1), so that a rigid rotation of a stuck pair does not change |F_t|.
inline Vec3 rotate_into_tangent_plane(const Vec3& xi, const Vec3& n) noexcept {
  const double len2 = norm2(xi);
  if (len2 == 0.0) return xi;
  const Vec3 projected = xi - dot(n, xi) * n;
  const double plen2 = norm2(projected);
  if (plen2 == 0.0) return Vec3{}; // spring exactly along the new normal: nothing tangential left
  return projected * std::sqrt(len2 / plen2);
}

struct TangentialResult {
  Vec3 force; // on j
  Vec3 xi;    // the new spring
};

// kt: spring stiffness [N/m], ct: damping coefficient [N s/m], f_limit: Coulomb limit [N] (>= 0).
inline TangentialResult tangential_spring(const Vec3& xi_old, const Vec3& n, const Vec3& v_t,
                                          double dt, double kt, double ct, double f_limit,
                                          CoulombLimit mode) noexcept {
  TangentialResult r;
  r.xi = rotate_into_tangent_plane(xi_old, n) + v_t * dt;
  const double limit2 = f_limit * f_limit;
  if (mode == CoulombLimit::total) {
    r.force = -kt * r.xi - ct * v_t;
    const double len2 = norm2(r.force); // squared: the sqrt is only needed when sliding
    if (len2 > limit2) {
      r.force = r.force * (f_limit / std::sqrt(len2));
      r.xi = -(1.0 / kt) * (r.force + ct * v_t); // the spring sits exactly at the limit
    }
  } else {
    const Vec3 spring = -kt * r.xi;
    const double len2 = norm2(spring);
    if (len2 > limit2) {
      r.force = spring * (f_limit / std::sqrt(len2)); // sliding: no damping (LIGGGHTS)
      r.xi = -(1.0 / kt) * r.force;
    } else {
      r.force = spring - ct * v_t;
    }
  }
  return r;
}

// The laws' evaluate() take the spring as a policy: SpringNow (the default) computes it at once;
// the engine's batched path passes one that only records the law's stiffness, damping and limit
// and computes the springs of a whole batch afterwards in one vectorised pass, with these bits
// (engine/pair_batch.hpp). A law must use the result only as its tangential force and new spring.
struct SpringNow {
  TangentialResult operator()(const Vec3& xi_old, const Vec3& n, const Vec3& v_t, double dt,
                              double kt, double ct, double f_limit,
                              CoulombLimit mode) const noexcept {
    return tangential_spring(xi_old, n, v_t, dt, kt, ct, f_limit, mode);
  }
};

} // namespace tamp::contact
