#pragma once
// Hertz-Mindlin with JKR cohesion, as EDEM defines it: physics/contact-laws.md model M2.
//
//   F_n = -4 sqrt(pi gamma E*) a^(3/2) + 4 E* a^3/(3 R*)      (seed 002 eq. 3, exponent corrected)
//   delta = a^2/R* - sqrt(4 pi gamma a/E*)                    (solved for the stable branch)
//   the contact forms at delta = 0 and holds until delta < delta_c < 0, with EDEM's
//   a_c = [(9 pi gamma R*^2/(2E*)) (3/4 - 1/sqrt 2)]^(1/3), delta_c = a_c^2/R* - sqrt(4 pi gamma
//   a_c/E*) damping and tangential spring as Hertz-Mindlin with S_n = 2E* a, S_t = 8G* a (JKR a).
// References: K.L. Johnson, K. Kendall, A.D. Roberts, Proc. R. Soc. Lond. A 324 (1971) 301,
// doi:10.1098/rspa.1971.0141; Altair EDEM help, "Hertz-Mindlin with JKR Model".
// The largest tensile force on the stable branch is 3 pi gamma R*, not EDEM's printed
// (3/2) pi gamma R*; a contact followed continuously leaves at delta_c with F ~ -1.83 pi gamma R*
// (physics/contact-laws.md M2 and Appendix C.1). RECONSTRUCTED: the friction limit (a named
// option).
#include <algorithm>
#include <array>
#include <cmath>
#include <string_view>
#include <utility>

#include "contact/hertz_mindlin.hpp"
#include "contact/kinematics.hpp"
#include "contact/tangential/spring.hpp"

namespace tamp::contact {

// EDEM: mu times the repulsive (Hertzian) part 4E*a^3/(3R*); LAMMPS: mu |F + 2 F_pulloff|.
enum class JkrFrictionLimit { edem, lammps };

struct Jkr {
  static constexpr std::string_view kKeyword = "jkr";
  static constexpr std::array<std::string_view, 2> kStateNames = {"bonded", "contact_radius"};

  struct Params {
    using Law = Jkr;
    double e_eff = 0.0, g_eff = 0.0; // E*, G* [Pa]
    double gamma = 0.0;              // surface energy [J/m^2]
    double beta = 0.0, friction = 0.0;
    JkrFrictionLimit friction_limit = JkrFrictionLimit::edem;
    CoulombLimit coulomb_limit = CoulombLimit::total;
  };

  struct State {
    Vec3 xi;
    double bonded = 0.0; // 1 once the surfaces touched, until delta < delta_c
    double radius = 0.0; // contact radius a of the last evaluation [m]
  };

  static std::array<double, 2> state_values(const State& s) noexcept {
    return {s.bonded, s.radius};
  }

  // delta_c (< 0): how far apart the bonded surfaces may be pulled before the bond breaks.
  static double separation(const Params& p, double r_eff) noexcept {
    if (p.gamma <= 0.0) return 0.0;
    const double ac = std::cbrt(9.0 * M_PI * p.gamma * r_eff * r_eff / (2.0 * p.e_eff) *
                                (0.75 - 1.0 / std::sqrt(2.0)));
    return ac * ac / r_eff - std::sqrt(4.0 * M_PI * p.gamma * ac / p.e_eff);
  }

  // The contact radius on the stable branch: the largest root x = sqrt(a) of
  // x^4 - c R* x - R* delta = 0, c = sqrt(4 pi gamma/E*). Newton from the right of the root
  // converges monotonically (the quartic is convex for x > 0).
  static double contact_radius(const Params& p, double r_eff, double delta) noexcept {
    const double c = std::sqrt(4.0 * M_PI * p.gamma / p.e_eff);
    double x = std::max(std::cbrt(2.0 * c * r_eff),
                        std::sqrt(std::sqrt(2.0 * r_eff * std::max(delta, 0.0))));
    for (int it = 0; it < 60; ++it) {
      const double g = x * x * x * x - c * r_eff * x - r_eff * delta;
      const double dg = 4.0 * x * x * x - c * r_eff;
      const double step = g / dg;
      x -= step;
      if (std::abs(step) <= 1e-15 * x) break;
    }
    return x * x;
  }

  // The Hertz stiffness at the reference overlap, or the JKR tangent stiffness near the break,
  // whichever is stiffer: close to delta_c the contact radius changes fast with delta (the fixed-
  // grip instability is only 0.35 % beyond), so the tangent stiffness there is checked too.
  static double critical_dt(const Params& p, double m_eff, double r_eff, double overlap) noexcept {
    double k = 2.0 * p.e_eff * std::sqrt(r_eff * overlap);
    if (p.gamma > 0.0) {
      const double dc = separation(p, r_eff), h = 1e-3 * std::abs(dc);
      auto force = [&](double d) {
        const double a = contact_radius(p, r_eff, d);
        return -4.0 * std::sqrt(M_PI * p.gamma * p.e_eff) * a * std::sqrt(a) +
               4.0 * p.e_eff * a * a * a / (3.0 * r_eff);
      };
      k = std::max(k, std::abs(force(dc + h) - force(dc)) / h);
    }
    return 2.0 * std::sqrt(m_eff / k);
  }
};

template <class Spring = SpringNow>
inline std::pair<ContactForce, Jkr::State> evaluate(const Jkr::Params& p, const Jkr::State& s,
                                                    const Kinematics& k,
                                                    const Spring& spring = {}) noexcept {
  Jkr::State next = s;
  const double d = k.overlap;
  if (d > 0.0) next.bonded = 1.0;
  // The break is at a negative overlap (delta_c < 0): a compressed contact need not compute it.
  if (next.bonded == 0.0 || (d < 0.0 && d < Jkr::separation(p, k.r_eff)))
    return {ContactForce{}, Jkr::State{}};
  const double a = p.gamma > 0.0 ? Jkr::contact_radius(p, k.r_eff, d) : std::sqrt(k.r_eff * d);
  next.radius = a;
  const double repulsive = 4.0 * p.e_eff * a * a * a / (3.0 * k.r_eff);
  const double elastic = -4.0 * std::sqrt(M_PI * p.gamma * p.e_eff) * a * std::sqrt(a) + repulsive;
  const double sn = 2.0 * p.e_eff * a;
  const double st = 8.0 * p.g_eff * a;
  const double fn = elastic + 2.0 * kSqrt5Over6 * p.beta * std::sqrt(sn * k.m_eff) * k.overlap_rate;
  const double ct = 2.0 * kSqrt5Over6 * p.beta * std::sqrt(st * k.m_eff);
  const double pull_off = 3.0 * M_PI * p.gamma * k.r_eff;
  const double limit = p.friction_limit == JkrFrictionLimit::edem
                           ? p.friction * repulsive
                           : p.friction * std::abs(elastic + 2.0 * pull_off);
  const auto t = spring(s.xi, k.normal, k.v_tangential, k.dt, st, ct, limit, p.coulomb_limit);
  next.xi = t.xi;
  return {ContactForce{fn, t.force, sn}, next};
}

} // namespace tamp::contact
