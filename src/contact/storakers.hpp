#pragma once
// Hertz -> Storakers plastic similarity -> tensile bonding: the interparticle law of the
// quasi-continuum tablet model of seed 001 (Int. J. Pharm. 418 (2011) 273), physics/contact-laws.md
// model M6.
//
//   Hertz       F = (4/3) E* sqrt(R) delta^(3/2)                          delta < delta_e (eq. 34)
//   similarity  F = pi R^2 B (2c^2)^(1+1/(2 alpha)) k sigma (delta/R)^(1+1/(2 alpha))     (eq. 38)
//   c^2 = 1.5 - 1/sqrt(alpha), k = 3.07 0.16^(1/alpha), B = 0.74 + 0.26/alpha (alpha < 3) or
//   0.64 + 0.57/alpha, 1/sigma^alpha = 1/kappa_i^alpha + 1/kappa_j^alpha,
//   kappa = sigma_y (E/sigma_y)^(1/alpha)                                           (eqs. 36-39)
//   unloading   F = (4/3) E* sqrt(R) d~^(3/2), d~ = delta - (delta_max - delta_el),
//               delta_el = R (3 F_max/(4 E* R^2))^(2/3)                                 (eq. 42)
//   bonding     F = -pi R^2 s0 e(d~/R), s0 = c_b p0 for d~ < 0                    (eqs. 41, 43)
//               (or pi a_max^2 in place of pi R^2: `bond_area`)
// References: B. Storakers, S. Biwa, P.-L. Larsson, "Similarity analysis of inelastic contact",
// Int. J. Solids Struct. 34 (1997) 3061; seed 001, Int. J. Pharm. 418 (2011) 273.
//
// RECONSTRUCTED (physics/contact-laws.md M6, Appendix C.5; each a named parameter where a choice
// exists): k(alpha) read as 3.07 times the alpha-th root of 0.16; the delta_e exponent
// (2 alpha + 1)/(alpha - 1) and the delta_el exponent 2/3 (the printed ones break continuity);
// the bond function e(.) (`bond_function`: universal binding -(x/x_c) exp(1 + x/x_c), peak 1 at
// x = -x_c, or exponential exp(x/x_c)); p0 (`bond_pressure`: the loading branch's own pressure at
// delta_max, or the literal history maximum); the bond's area (`bond_area`: pi R^2 as printed, or
// the contact area pi a_max^2 reached at delta_max); the bond breaks at d~ < -cutoff x_c R. Damping
// from the restitution and a Mindlin friction spring are DEM additions (the seed's FE law has
// neither: restitution = 1 and friction = 0 recover it).
#include <algorithm>
#include <array>
#include <cmath>
#include <string_view>
#include <utility>

#include "contact/hertz_mindlin.hpp"
#include "contact/kinematics.hpp"
#include "contact/tangential/spring.hpp"

namespace tamp::contact {

enum class BondFunction { universal, exponential };
// branch: the mean contact pressure of the loading branch at delta_max (rises with compaction);
// history_max: the largest pressure ever reached (frozen at the Hertz peak just below delta_e).
enum class BondPressure { branch, history_max };
// The area the bond strength acts on, A in F = -A s0 e(d~/R): effective_radius is eq. 43 as
// printed, A = pi R^2, the same for every contact; contact is A = pi a_max^2, the contact area
// reached at delta_max (the paper's "bonding forces form ... as a function of contact area"), so a
// bond is as strong as its contact was pressed (pi a^2 p0 = F_max on the similarity branch).
enum class BondArea { effective_radius, contact };

// Storakers' fitted similarity coefficients of seed 001 (below its eq. 39).
struct SimilarityCoefficients {
  double c2, k, b;
};
inline SimilarityCoefficients similarity_coefficients(double alpha) noexcept {
  return {1.5 - 1.0 / std::sqrt(alpha), 3.07 * std::pow(0.16, 1.0 / alpha),
          alpha < 3.0 ? 0.74 + 0.26 / alpha : 0.64 + 0.57 / alpha};
}

// Seed 001 eqs. 37 and 39: kappa = sigma_y (E/sigma_y)^(1/alpha) per material, combined by
// 1/sigma^alpha = 1/kappa_i^alpha + 1/kappa_j^alpha (a rigid partner has kappa = infinity).
inline double storakers_reference_stress(double alpha, double e_i, double sy_i, double e_j,
                                         double sy_j) noexcept {
  const double ki = sy_i * std::pow(e_i / sy_i, 1.0 / alpha);
  const double kj = sy_j * std::pow(e_j / sy_j, 1.0 / alpha);
  // Factored as kappa_min (1 + (kappa_min/kappa_max)^alpha)^(-1/alpha): no underflow at large
  // alpha (the ideal-plastic limit).
  const double lo = std::min(ki, kj), hi = std::max(ki, kj);
  return lo * std::pow(1.0 + std::pow(lo / hi, alpha), -1.0 / alpha);
}

struct Storakers {
  static constexpr std::string_view kKeyword = "storakers";
  static constexpr std::array<std::string_view, 5> kStateNames = {
      "delta_max", "force_max", "delta_elastic", "bond_pressure", "bonded"};

  struct Params {
    using Law = Storakers;
    double e_eff = 0.0, g_eff = 0.0; // E*, G* [Pa]
    double alpha = 1.0;              // hardening exponent [-], >= 1 (1: Hertz everywhere)
    double sigma_ref = 0.0;          // equivalent reference stress sigma [Pa], eq. 39
    double bond_ratio = 0.0;         // c_b: bond strength s0 = c_b p0 [-]
    double bond_length = 0.0;        // x_c: length of the bond function in units of R [-]
    double bond_cutoff = 8.0;        // the bond breaks at d~/R < -cutoff x_c [-]
    BondFunction bond_function = BondFunction::universal;
    BondPressure bond_pressure = BondPressure::branch;
    BondArea bond_area = BondArea::effective_radius;
    double beta = 0.0, friction = 0.0;
    CoulombLimit coulomb_limit = CoulombLimit::total;

    // Derived once per pair (Params::derive): the similarity coefficients and prefactors.
    double c2 = 0.5, sim_prefactor = 0.0, delta_e_ratio = 0.0; // delta_e/R (infinite: alpha = 1)

    void derive() noexcept {
      const auto s = similarity_coefficients(alpha);
      c2 = s.c2;
      // F/(pi R^2) = sim_prefactor (delta/R)^(1 + 1/(2 alpha))
      sim_prefactor = s.b * std::pow(2.0 * c2, 1.0 + 0.5 / alpha) * s.k * sigma_ref;
      delta_e_ratio = alpha > 1.0 ? std::pow(3.0 * M_PI * sigma_ref / (4.0 * e_eff) * s.b * s.k,
                                             2.0 * alpha / (alpha - 1.0)) *
                                        std::pow(2.0 * c2, (2.0 * alpha + 1.0) / (alpha - 1.0))
                                  : INFINITY;
    }
  };

  struct State {
    Vec3 xi;
    double delta_max = 0.0; // largest overlap reached [m]
    double force_max = 0.0; // loading force at delta_max [N]
    double delta_el = 0.0;  // elastic recovery length [m]
    double p0 = 0.0;        // bonding pressure [Pa]
    double bonded = 0.0;    // 1 once compressed, until the bond breaks
  };

  static std::array<double, 5> state_values(const State& s) noexcept {
    return {s.delta_max, s.force_max, s.delta_el, s.p0, s.bonded};
  }

  // Hertz is the stiffest compressive branch (the similarity branch is softer beyond delta_e, and
  // unloading is Hertz in the shifted overlap d~ <= delta); a bond can be stiffer still: its
  // steepest slope pi R s0 max|e'|, with s0 = c_b p0 of a contact loaded to this overlap.
  static double critical_dt(const Params& p, double m_eff, double r_eff, double overlap) noexcept {
    const double hertz = 2.0 * std::sqrt(m_eff / (2.0 * p.e_eff * std::sqrt(r_eff * overlap)));
    if (p.bond_ratio <= 0.0) return hertz;
    const double k_bond = bond_area_over_r(p, r_eff, overlap) *
                          (p.bond_ratio * loading(p, r_eff, overlap).pressure) * max_bond_slope(p);
    return std::min(hertz, 2.0 * std::sqrt(m_eff / k_bond));
  }

  // How far beyond contact (> 0, in m) a bond can hold: cutoff x_c R.
  static double range(const Params& p, double r_eff) noexcept {
    return p.bond_ratio > 0.0 ? p.bond_cutoff * p.bond_length * r_eff : 0.0;
  }

  // The virgin loading law: force, tangent stiffness and mean contact pressure at overlap d > 0.
  struct Loading {
    double force, stiffness, pressure, radius;
  };
  static Loading loading(const Params& p, double r, double d) noexcept {
    const double a = loading_radius(p, r, d);
    if (d < p.delta_e_ratio * r) {
      const double f = (4.0 / 3.0) * p.e_eff * a * d;
      return {f, 2.0 * p.e_eff * a, 1.5 * f / (M_PI * a * a), a}; // Hertz peak = 3/2 mean
    }
    const double m = 1.0 + 0.5 / p.alpha;
    const double f = M_PI * r * r * p.sim_prefactor * std::pow(d / r, m);
    // (the mean pressure over a^2 as the similarity law gives it, not over the root's square)
    return {f, m * f / d, f / (M_PI * plastic_radius2(p, r, d)), a};
  }

  // The loading law's contact radius at overlap d > 0: Hertz's sqrt(R d) below delta_e, the
  // similarity law's sqrt(2 c^2 R d) above (loading().radius, without its force).
  static double loading_radius(const Params& p, double r, double d) noexcept {
    return d < p.delta_e_ratio * r ? std::sqrt(r * d) : std::sqrt(plastic_radius2(p, r, d));
  }
  static double plastic_radius2(const Params& p, double r, double d) noexcept {
    return 2.0 * p.c2 * r * d;
  }

  // A/R of the bond force -A s0 e(d~/R) (BondArea) for a contact loaded to delta_max; as a ratio,
  // so that the force (A/R) R s0 e and its slope (A/R) s0 e' share it.
  static double bond_area_over_r(const Params& p, double r, double delta_max) noexcept {
    if (p.bond_area == BondArea::effective_radius) return M_PI * r;
    const double a_max = loading_radius(p, r, delta_max);
    return M_PI * a_max * a_max / r;
  }

  // The bond function e(x) of seed 001 eq. 43 (x = d~/R < 0), >= 0.
  static double bond_shape(const Params& p, double x) noexcept {
    const double u = x / p.bond_length;
    return p.bond_function == BondFunction::universal ? -u * std::exp(1.0 + u) : std::exp(u);
  }
  // de/dx, and the largest |de/dx| (at x = 0 for both functions: e/x_c and 1/x_c).
  static double bond_slope(const Params& p, double x) noexcept {
    const double u = x / p.bond_length;
    return (p.bond_function == BondFunction::universal ? -(1.0 + u) * std::exp(1.0 + u)
                                                       : std::exp(u)) /
           p.bond_length;
  }
  static double max_bond_slope(const Params& p) noexcept {
    return (p.bond_function == BondFunction::universal ? M_E : 1.0) / p.bond_length;
  }

  // The three branches of evaluate(), each its elastic force, the stiffness |dF/d(delta)| and the
  // contact radius (of the tangential spring); one function each, so that the engine's batch
  // (engine/normal_batch.cpp) computes each branch with the law's own operations.
  struct Branch {
    double force, stiffness, radius;
  };
  // Virgin loading (d > delta_max): the loading law, and the history it leaves in `next`.
  static Branch virgin_loading(const Params& p, const State& s, double r, double d,
                               State& next) noexcept {
    const auto l = loading(p, r, d);
    next.delta_max = d;
    next.force_max = l.force;
    next.delta_el = std::cbrt(std::pow(3.0 * l.force / (4.0 * p.e_eff), 2.0) / r);
    next.p0 = p.bond_pressure == BondPressure::branch ? l.pressure : std::max(s.p0, l.pressure);
    next.bonded = p.bond_ratio > 0.0 ? 1.0 : 0.0;
    return {l.force, l.stiffness, l.radius};
  }
  // Elastic un/reloading: Hertz in the shifted overlap d~ = d - (delta_max - delta_el) > 0.
  static Branch unloading(const Params& p, double r, double shifted) noexcept {
    const double a = std::sqrt(r * shifted);
    return {(4.0 / 3.0) * p.e_eff * a * shifted, 2.0 * p.e_eff * a, a};
  }
  // The tensile bond (d~ <= 0), while it holds; a bond pulled beyond its cutoff breaks (in
  // `next`).
  static Branch bond(const Params& p, const State& s, double r, double shifted,
                     State& next) noexcept {
    const double x = shifted / r;
    if (s.bonded != 0.0 && x < -p.bond_cutoff * p.bond_length) next.bonded = 0.0; // broken
    // The bond's strength A s0 (A of BondArea: the contact area is that of the virgin loading at
    // delta_max).
    const double area_over_r = next.bonded != 0.0 ? bond_area_over_r(p, r, s.delta_max) : 0.0;
    const double s0 = p.bond_ratio * s.p0;
    // The bond's stiffness |dF/d(delta)| = (A/R) s0 |e'| gives it the damping of the other
    // branches (a DEM addition: seed 001's quasi-static law has none) and counts in a punch's
    // summed stiffness; undamped, a stiff bond rings without end.
    return {-area_over_r * r * s0 * bond_shape(p, x), std::abs(area_over_r * s0 * bond_slope(p, x)),
            0.0};
  }
};

// Valid for any overlap while the contact is bonded (the bond acts beyond contact). Where the
// spring's stiffness vanishes (the bond's branch) the spring is dropped: its result is not used
// and the spring restarts from zero; the batched path (`Spring` = its recorder) drops the same.
template <class Spring = SpringNow>
inline std::pair<ContactForce, Storakers::State>
evaluate(const Storakers::Params& p, const Storakers::State& s, const Kinematics& k,
         const Spring& spring = {}) noexcept {
  const double d = k.overlap, r = k.r_eff;
  Storakers::State next = s;
  Storakers::Branch branch;
  if (d > s.delta_max) { // virgin loading
    branch = Storakers::virgin_loading(p, s, r, d, next);
  } else {
    const double shifted = d - (s.delta_max - s.delta_el); // d~
    branch = shifted > 0.0 ? Storakers::unloading(p, r, shifted)
                           : Storakers::bond(p, s, r, shifted, next);
  }
  const double fe = branch.force, stiffness = branch.stiffness, radius = branch.radius;
  const double cn = 2.0 * kSqrt5Over6 * p.beta * std::sqrt(stiffness * k.m_eff);
  const double fn = fe + cn * k.overlap_rate;
  const double st = 8.0 * p.g_eff * radius;
  const double ct = 2.0 * kSqrt5Over6 * p.beta * std::sqrt(st * k.m_eff);
  const auto t = spring(s.xi, k.normal, k.v_tangential, k.dt, st, ct,
                        p.friction * std::max(fn, 0.0), p.coulomb_limit);
  next.xi = st > 0.0 ? t.xi : Vec3{};
  return {ContactForce{fn, st > 0.0 ? t.force : Vec3{}, stiffness}, next};
}

} // namespace tamp::contact
