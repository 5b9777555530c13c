#pragma once
// Edinburgh Elasto-Plastic Adhesion (EEPA), as in EDEM: physics/contact-laws.md model M3.
//
//   F_L = k1 delta^n,  F_U = k2 (delta^n - delta_p^n),  F_A = -k_adh delta^chi
//   F_hys = f0 + F_L if F_U >= F_L;  f0 + F_U if F_L > F_U > F_A;  f0 + F_A if F_A >= F_U
//   k2 = k1/(1 - lambda_p);  on the virgin branch delta_max = delta, delta_p = lambda_p^(1/n) delta
//   F_n = F_hys + c delta_dot,  c = 2|beta| sqrt(m* k_d)
//   F_t: spring k_t = m_t k_tan, limit mu |F_hys + k_adh delta^chi - f0| (zero when adhesive)
// References: J.P. Morrissey, PhD thesis, University of Edinburgh (2013);
// S.C. Thakur, J.P. Morrissey, J. Sun, J.F. Chen, J.Y. Ooi,
// Granular Matter 16 (2014) 383 (eqs. 5-14); seed 002 eqs. 4-6.
//
// RECONSTRUCTED (physics/contact-laws.md M3, named parameters below):
//  - k1 when not given: (4/3) E* R*^(2-n) (LAMMPS; Hertz at n = 3/2). EDEM's rule is not public.
//  - adhesion from a surface energy: f_min = f0 - (3/2) pi dgamma sqrt(R* delta_p), the k2 line
//    gives delta_min, and k_adh = (f0 - f_min)/delta_min^chi, renewed on the virgin branch.
//  - on the adhesive branch delta_p moves so that the k2 line passes through the current point.
//  - damping stiffness k_d: the tangent of the current branch (default) or of the virgin line.
#include <algorithm>
#include <array>
#include <cmath>
#include <string_view>
#include <utility>

#include "contact/kinematics.hpp"
#include "contact/tangential/spring.hpp"

namespace tamp::contact {

enum class EepaDamping { tangent, virgin };

struct Eepa {
  static constexpr std::string_view kKeyword = "eepa";
  static constexpr std::array<std::string_view, 3> kStateNames = {"delta_max", "delta_p", "k_adh"};

  struct Params {
    using Law = Eepa;
    double e_eff = 0.0;          // E* [Pa], for k1 when k1 is not given
    double k1 = 0.0;             // loading stiffness [N/m^n]; 0: (4/3) E* R*^(2-n)
    double n = 1.0;              // slope exponent [-], >= 1
    double chi = 1.0;            // tensile exponent [-], > 0
    double lambda_p = 0.0;       // contact plasticity ratio [-], in [0, 1)
    double f0 = 0.0;             // constant pull-off force [N], <= 0
    double k_adh = 0.0;          // adhesive stiffness [N/m^chi], used when surface_energy = 0
    double surface_energy = 0.0; // dgamma [J/m^2]: load-dependent adhesion (reconstructed)
    double mt = 0.0;             // tangential stiffness multiplier [-]
    double beta = 0.0;           // |beta| from the coefficient of restitution [-]
    double friction = 0.0;
    EepaDamping damping = EepaDamping::tangent;
    CoulombLimit coulomb_limit = CoulombLimit::total;

    double k1_for(double r_eff) const noexcept { return k1_for(r_eff, n); }
    // With the slope exponent given (the batched path's compile-time one: the same value).
    double k1_for(double r_eff, double slope) const noexcept {
      if (k1 > 0.0) return k1;
      const double r_power = slope == 1.5   ? std::sqrt(r_eff)
                             : slope == 1.0 ? r_eff
                                            : std::pow(r_eff, 2.0 - slope);
      return (4.0 / 3.0) * e_eff * r_power;
    }
  };

  struct State {
    Vec3 xi;
    double delta_max = 0.0; // largest overlap on the virgin branch [m]
    double delta_p = 0.0;   // plastic overlap [m]
    double k_adh = 0.0;     // current adhesive stiffness [N/m^chi]
  };

  static std::array<double, 3> state_values(const State& s) noexcept {
    return {s.delta_max, s.delta_p, s.k_adh};
  }

  // The unloading stiffness at a compacted overlap (0.1 R*) sets the step.
  static double critical_dt(const Params& p, double m_eff, double r_eff, double overlap) noexcept {
    const double k2 = p.k1_for(r_eff) / (1.0 - p.lambda_p);
    const double k = p.n * k2 * std::pow(std::max(overlap, 1e-300), p.n - 1.0);
    return 2.0 * std::sqrt(m_eff / k);
  }
};

namespace eepa_detail {
// x^n and x^(1/n) without std::pow for the exponents in use (1, 3/2 and their relatives): pow is
// several times the cost of the whole linear law.
inline double pow_n(double x, double n) noexcept {
  if (n == 1.0) return x;
  if (n == 1.5) return x * std::sqrt(x);
  if (n == 0.5) return std::sqrt(x);
  if (n == 0.0) return 1.0;
  if (n == 2.0) return x * x;
  return std::pow(x, n);
}
inline double root_n(double x, double n) noexcept {
  if (n == 1.0) return x;
  if (n == 1.5) return std::cbrt(x * x);
  if (n == 2.0) return std::sqrt(x);
  return std::pow(x, 1.0 / n);
}

// The slope and tensile exponents as the case gives them, read at every call.
struct AnyExponents {
  static double n(const Eepa::Params& p) noexcept { return p.n; }
  static double chi(const Eepa::Params& p) noexcept { return p.chi; }
};
// Exponents known at compile time (in halves: 3 is 3/2), for the batched path: pow_n and root_n
// fold into the same sqrt, cbrt and products they compute at run time, so the bits are the same,
// and sqrt(delta) is computed once instead of once in each power's branch.
template <int TwiceN, int TwiceChi> struct FixedExponents {
  static constexpr double n(const Eepa::Params&) noexcept { return TwiceN / 2.0; }
  static constexpr double chi(const Eepa::Params&) noexcept { return TwiceChi / 2.0; }
  static bool fit(const Eepa::Params& p) noexcept {
    return p.n == TwiceN / 2.0 && p.chi == TwiceChi / 2.0;
  }
};
} // namespace eepa_detail

template <class Spring = SpringNow, class Exponents = eepa_detail::AnyExponents>
inline std::pair<ContactForce, Eepa::State> evaluate(const Eepa::Params& p, const Eepa::State& s,
                                                     const Kinematics& k, const Spring& spring = {},
                                                     Exponents = {}) noexcept {
  using eepa_detail::pow_n;
  using eepa_detail::root_n;
  const double d = k.overlap, n = Exponents::n(p), chi = Exponents::chi(p);
  const double k1 = p.k1_for(k.r_eff, n);
  const double k2 = k1 / (1.0 - p.lambda_p);
  const double dn = pow_n(d, n);
  Eepa::State next = s;
  if (next.k_adh == 0.0 && p.surface_energy == 0.0) next.k_adh = p.k_adh;

  const double f_load = k1 * dn;
  double f_unload = k2 * (dn - pow_n(next.delta_p, n));
  double f_hys, k_tan;
  bool adhesive = false;
  if (f_unload >= f_load) { // virgin loading: the plastic overlap follows (seed 002 eq. 5)
    next.delta_max = d;
    next.delta_p = root_n(p.lambda_p, n) * d;
    if (p.surface_energy > 0.0) {
      // RECONSTRUCTED: load-dependent adhesion from the surface energy.
      const double reach = 1.5 * M_PI * p.surface_energy * std::sqrt(k.r_eff * next.delta_p);
      const double dmin_n = pow_n(next.delta_p, n) - reach / k2;
      next.k_adh = dmin_n > 0.0 ? reach / pow_n(root_n(dmin_n, n), chi) : 0.0;
    }
    f_hys = f_load;
    k_tan = n * k1 * pow_n(d, n - 1.0);
  } else {
    const double f_adh = -next.k_adh * pow_n(d, chi);
    // k_adh = 0 with a surface energy means no intersection: unload along k2 to separation.
    const bool has_adhesive = next.k_adh > 0.0;
    if (!has_adhesive || f_unload > f_adh) {
      f_hys = f_unload;
      k_tan = n * k2 * pow_n(d, n - 1.0);
    } else {
      // RECONSTRUCTED: the k2 line is moved through the current point (reload from here).
      f_hys = f_adh;
      next.delta_p = root_n(dn + next.k_adh / k2 * pow_n(d, chi), n);
      k_tan = chi * next.k_adh * pow_n(d, chi - 1.0);
      adhesive = true;
    }
  }
  const double kd = p.damping == EepaDamping::tangent ? k_tan : n * k1 * pow_n(d, n - 1.0);
  const double fn =
      p.f0 + f_hys + 2.0 * p.beta * std::sqrt(k.m_eff * std::max(kd, 0.0)) * k.overlap_rate;

  const double kt = std::max(p.mt * n * k1 * pow_n(d, n - 1.0), 1e-300);
  const double ct = 2.0 * p.beta * std::sqrt(k.m_eff * kt);
  // Thakur 2014 eq. 13: the limit counts from the adhesive line, so it is zero when adhesive.
  const double limit = adhesive ? 0.0 : p.friction * std::abs(f_hys + next.k_adh * pow_n(d, chi));
  const auto t = spring(s.xi, k.normal, k.v_tangential, k.dt, kt, ct, limit, p.coulomb_limit);
  next.xi = t.xi;
  return {ContactForce{fn, t.force, k_tan}, next};
}

} // namespace tamp::contact
