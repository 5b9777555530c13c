#pragma once
// Luding (2008) / Walton-Braun linear hysteretic elasto-plastic adhesive normal law, with the
// shared linear tangential spring. physics/contact-laws.md model M4.
//
//   f_hys = k1 delta            if k2 (delta - delta0) >= k1 delta        (virgin loading)
//         = k2 (delta - delta0) if k1 delta > k2 (delta - delta0) > -kc delta (un/reloading)
//         = -kc delta           if -kc delta >= k2 (delta - delta0)       (adhesive)
//   k2(delta_max) = k2_max                                  if delta_max >= delta*_max
//                 = k1 + (k2_max - k1) delta_max/delta*_max otherwise,
//   delta*_max = k2_max/(k2_max - k1) phi_f 2R*,  delta0 = (1 - k1/k2) delta_max
//   f_n = f_hys + f0 + c delta_dot,  c = 2|beta| sqrt(m* k_d)
//   |F_t| <= mu (f_hys + kc delta)  (zero on the adhesive branch)
// References: S. Luding, Granular Matter 10 (2008) 235, doi:10.1007/s10035-008-0099-x (eqs. 6-8);
// O. Walton, R. Braun, J. Rheol. 30 (1986) 949, doi:10.1122/1.549893.
#include <algorithm>
#include <array>
#include <cmath>
#include <string_view>
#include <utility>

#include "contact/kinematics.hpp"
#include "contact/tangential/spring.hpp"

namespace tamp::contact {

// Which stiffness sets the viscous damping c = 2|beta| sqrt(m* k_d). Luding uses one constant
// gamma_0 (k1, the default); `branch` uses the stiffness of the current branch.
enum class DampingStiffness { k1, branch };

struct Luding {
  static constexpr std::string_view kKeyword = "luding";
  static constexpr std::array<std::string_view, 1> kStateNames = {"delta_max"};

  struct Params {
    using Law = Luding;
    double k1 = 0.0;             // initial loading stiffness [N/m]
    double k2_max = 0.0;         // limit un/reloading stiffness [N/m], >= k1
    double kc = 0.0;             // adhesive (tensile) stiffness [N/m], >= 0
    double phi_f = 0.0;          // plastic-flow depth relative to 2R* [-], in (0, 1]
    double f0 = 0.0;             // constant cohesion force [N] (negative attracts), optional
    double kt_ratio = 2.0 / 7.0; // tangential stiffness k_t = kt_ratio k1 (Walton-Braun 2/7)
    double beta = 0.0;           // |beta| from the coefficient of restitution [-]
    double friction = 0.0;
    DampingStiffness damping = DampingStiffness::k1;
    CoulombLimit coulomb_limit = CoulombLimit::total;
  };

  struct State {
    Vec3 xi;
    double delta_max = 0.0; // largest overlap reached [m]
  };

  static std::array<double, 1> state_values(const State& s) noexcept { return {s.delta_max}; }

  static double critical_dt(const Params& p, double m_eff, double, double) noexcept {
    return 2.0 * std::sqrt(m_eff / p.k2_max);
  }
};

template <class Spring = SpringNow>
inline std::pair<ContactForce, Luding::State> evaluate(const Luding::Params& p,
                                                       const Luding::State& s, const Kinematics& k,
                                                       const Spring& spring = {}) noexcept {
  const double d = k.overlap;
  Luding::State next;
  next.delta_max = std::max(s.delta_max, d);
  // Luding 2008, eq. 8: k2 grows with the largest overlap up to k2_max.
  const double delta_star =
      p.k2_max > p.k1 ? p.k2_max / (p.k2_max - p.k1) * p.phi_f * 2.0 * k.r_eff : 0.0;
  const double k2 = next.delta_max >= delta_star
                        ? p.k2_max
                        : p.k1 + (p.k2_max - p.k1) * next.delta_max / delta_star;
  const double delta0 = (1.0 - p.k1 / k2) * next.delta_max; // plastic overlap
  // Luding 2008, eq. 6
  const double f_load = p.k1 * d, f_unload = k2 * (d - delta0), f_adh = -p.kc * d;
  double f_hys, k_branch;
  if (f_unload >= f_load)
    f_hys = f_load, k_branch = p.k1;
  else if (f_unload > f_adh)
    f_hys = f_unload, k_branch = k2;
  else
    f_hys = f_adh, k_branch = p.kc;
  const double kd = p.damping == DampingStiffness::k1 ? p.k1 : k_branch;
  const double fn = f_hys + p.f0 + 2.0 * p.beta * std::sqrt(k.m_eff * kd) * k.overlap_rate;

  const double kt = p.kt_ratio * p.k1;
  const double ct = 2.0 * p.beta * std::sqrt(k.m_eff * kt);
  const double limit = p.friction * std::max(f_hys + p.kc * d, 0.0); // Luding: mu (f + kc delta)
  const auto t = spring(s.xi, k.normal, k.v_tangential, k.dt, kt, ct, limit, p.coulomb_limit);
  next.xi = t.xi;
  return {ContactForce{fn, t.force, k_branch}, next};
}

} // namespace tamp::contact
