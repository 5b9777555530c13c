#pragma once
// Hertz-Mindlin (no slip), as EDEM defines it: the exemplar law, and the template for the others.
//
//   F_n   = (4/3) E* sqrt(R*) delta^(3/2) + 2 sqrt(5/6) |beta| sqrt(S_n m*) d(delta)/dt
//   S_n   = 2 E* sqrt(R* delta),      S_t = 8 G* sqrt(R* delta)
//   F_t   = -S_t xi - 2 sqrt(5/6) |beta| sqrt(S_t m*) v_t,  |F_t| <= mu F_n
//   beta  = ln e / sqrt(ln^2 e + pi^2)
// References: H. Hertz (1882); R.D. Mindlin, J. Appl. Mech. 16 (1949) 259; Altair EDEM help,
// "Hertz-Mindlin (no slip) Model"; Y. Tsuji et al., Powder Technol. 71 (1992) 239,
// doi:10.1016/0032-5910(92)88030-L. physics/contact-laws.md model M1.
//
// A law is data plus a pure function: Params (immutable per material pair, SI), State (per contact,
// value-initialised at first touch), evaluate() returning the force and the new state (the engine
// commits it; calling evaluate() again with the old state is a free "probe"), critical_dt().
#include <algorithm>
#include <array>
#include <cmath>
#include <string_view>
#include <utility>

#include "contact/kinematics.hpp"
#include "contact/tangential/spring.hpp"

namespace tamp::contact {

struct HertzMindlin {
  static constexpr std::string_view kKeyword = "hertz_mindlin";

  static constexpr std::array<std::string_view, 0> kStateNames = {};

  struct Params {
    using Law = HertzMindlin;
    double e_eff = 0.0;        // E* [Pa]
    double g_eff = 0.0;        // G* [Pa]
    double beta = 0.0;         // |beta| from the coefficient of restitution [-]
    double friction = 0.0;     // mu_s [-]
    bool clip_tensile = false; // clip F_n >= 0: damping may otherwise pull at the end of a rebound
    CoulombLimit coulomb_limit = CoulombLimit::total;
  };

  struct State {
    Vec3 xi; // accumulated tangential displacement of j relative to i [m]
  };

  static std::array<double, 0> state_values(const State&) noexcept { return {}; }

  // Critical time step of one contact at overlap delta: 2 sqrt(m*/S_n) (seed 004 eq. 16).
  static double critical_dt(const Params& p, double m_eff, double r_eff, double overlap) noexcept {
    const double sn = 2.0 * p.e_eff * std::sqrt(r_eff * overlap);
    return 2.0 * std::sqrt(m_eff / sn);
  }
};

inline constexpr double kSqrt5Over6 = 0.91287092917527685576;

// Pure: no allocation, no hidden state. Requires k.overlap > 0.
template <class Spring = SpringNow>
inline std::pair<ContactForce, HertzMindlin::State>
evaluate(const HertzMindlin::Params& p, const HertzMindlin::State& s, const Kinematics& k,
         const Spring& spring = {}) noexcept {
  const double a = std::sqrt(k.r_eff * k.overlap); // contact radius
  const double sn = 2.0 * p.e_eff * a;
  const double st = 8.0 * p.g_eff * a;
  const double elastic = (4.0 / 3.0) * p.e_eff * a * k.overlap; // = (4/3) E* sqrt(R*) delta^(3/2)
  const double cn = 2.0 * kSqrt5Over6 * p.beta * std::sqrt(sn * k.m_eff);
  double fn = elastic + cn * k.overlap_rate; // EDEM damping, opposing the approach
  if (p.clip_tensile) fn = std::max(fn, 0.0);

  const double ct = 2.0 * kSqrt5Over6 * p.beta * std::sqrt(st * k.m_eff);
  const auto t = spring(s.xi, k.normal, k.v_tangential, k.dt, st, ct,
                        p.friction * std::max(fn, 0.0), p.coulomb_limit);
  return {ContactForce{fn, t.force, sn}, HertzMindlin::State{t.xi}};
}

} // namespace tamp::contact
