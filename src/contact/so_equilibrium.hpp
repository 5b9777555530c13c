#pragma once
// So et al. (2022) equilibrium-overlap model: a Hertz spring about an equilibrium overlap h_eq
// that grows by Maxwell relaxation once the spring force exceeds a hardness threshold (plastic
// consolidation), with fusion (sintering) bonds that pull on separation. physics/contact-laws.md
// model M5, seed 000.
//
//   k     = (4/3) E* sqrt(R* h) (1 + c_spring h_eq/R*)^(3/2)        spring constant (eqs. 9, 15)
//   F_s   = k (h - h_eq)            (>= 0 unless the contact is fused)              (eq. 1)
//   F_th  = (2/3) H pi h R* (1 + c_area h_eq/R*) alpha  (0 in the visco-elastic mode) (eqs. 5-8)
//   dh_eq/dt = (F_s - F_th)/(t_rel k)  if F_s > F_th;  (F_s + F_th)/(t_rel k) if F_s < -F_th
//              (fused only); 0 otherwise                                              (eq. 7)
//   0 <= h_eq <= h_lim R*                                            consolidation limit (§4.6)
//   F_n   = F_s + eta dh/dt,  eta = 2 |beta| sqrt(m* k)                             (eq. 12)
//   F_t   : Mindlin spring S_t = 8 G* sqrt(R* h), |F_t| <= mu |F_n|                  (eq. 18)
// References: So et al., MethodsX 9 (2022) 101857, doi:10.1016/j.mex.2022.101857 (seed 000); So et
// al., J. Power Sources 530 (2022) 231279.
//
// RECONSTRUCTED (physics/contact-laws.md M5, each a named parameter): the equations come from a
// transcription of the paper, not its PDF; the update of h_eq is the exponential integrator of M5
// (`update`: exponential, stable for any t_rel/dt, or the paper's explicit Euler), solved by
// Newton's method to round-off when k and F_th depend on h_eq (Appendix C.4); which pairs fuse
// (both materials); friction in tension (`tension_friction`: the literal mu |F_n| or none); the
// tangential spring (Mindlin with h in place of delta); a broken fusion bond forms again on new
// consolidation; a non-fused contact with h <= h_eq carries no force, damping included.
#include <algorithm>
#include <array>
#include <cmath>
#include <string_view>
#include <utility>

#include "contact/hertz_mindlin.hpp"
#include "contact/kinematics.hpp"
#include "contact/tangential/spring.hpp"

namespace tamp::contact {

// plastic: the threshold F_th from the hardness (So's plastic runs, t_rel << press time);
// viscoelastic: F_th = 0 and t_rel is the physical Maxwell time.
enum class SoMode { plastic, viscoelastic };
// exponential: the exact update at frozen k and F_th (M5), unconditionally stable, and a return
// mapping onto F_s = F_th for t_rel << dt. explicit: the paper's forward Euler, stable only for
// dt < 2 t_rel, which can overshoot and so break a fused bond at h_eq = 0 while h > 0 (C.3).
enum class SoUpdate { exponential, explicit_euler };
// literal: mu |F_n| also when a fused contact pulls (as printed); none: no friction in tension.
enum class SoTensionFriction { literal, none };

struct SoEquilibrium {
  static constexpr std::string_view kKeyword = "so_equilibrium";
  static constexpr std::array<std::string_view, 2> kStateNames = {"h_eq", "fused"};

  struct Params {
    using Law = SoEquilibrium;
    double e_eff = 0.0, g_eff = 0.0; // E*, G* [Pa]
    double hardness = 0.0;           // min(H_i, H_j) [Pa], the yield threshold
    double roughness = 1.0;          // alpha, the JES 2021 area factor [-] (MethodsX: 1)
    double t_rel = 0.0;              // relaxation time [s]; 0 = rate-independent plasticity
    double c_area = 0.0;             // area factor [-]
    double c_spring = 0.0;           // spring factor [-]
    double h_lim = 0.6;              // consolidation limit h_eq <= h_lim R* [-]
    bool fusion = false;             // both materials may form fusion bonds
    SoMode mode = SoMode::plastic;
    SoUpdate update = SoUpdate::exponential;
    SoTensionFriction tension_friction = SoTensionFriction::literal;
    double beta = 0.0;     // |beta| = |ln e|/sqrt(ln^2 e + pi^2) [-]
    double friction = 0.0; // mu [-]
    CoulombLimit coulomb_limit = CoulombLimit::total;
  };

  struct State {
    Vec3 xi;
    double h_eq = 0.0;  // equilibrium overlap [m]
    double fused = 0.0; // 1 while a fusion bond holds (fusion pair with h_eq > 0)
  };

  static std::array<double, 2> state_values(const State& s) noexcept { return {s.h_eq, s.fused}; }

  // The stiffest the contact gets: the Hertz tangent stiffness 2E* sqrt(R* h) times the spring
  // factor at the consolidation limit; the explicit update is also unstable beyond dt = 2 t_rel.
  static double critical_dt(const Params& p, double m_eff, double r_eff, double overlap) noexcept {
    const double k =
        2.0 * p.e_eff * std::sqrt(r_eff * overlap) * std::pow(1.0 + p.c_spring * p.h_lim, 1.5);
    const double dt = 2.0 * std::sqrt(m_eff / k);
    return p.update == SoUpdate::explicit_euler ? std::min(dt, 2.0 * p.t_rel) : dt;
  }

  static double pow_three_halves(double x) noexcept { return x * std::sqrt(x); } // not std::pow

  // Threshold force F_th(h, h_eq) [N] (eqs. 5-8).
  static double threshold(const Params& p, double r, double h, double h_eq) noexcept {
    if (p.mode == SoMode::viscoelastic) return 0.0;
    return (2.0 / 3.0) * p.hardness * M_PI * h * r * (1.0 + p.c_area * h_eq / r) * p.roughness;
  }

  // The equilibrium overlap after one step of length dt at overlap h (M5 eq. 7), clamped to
  // [0, h_lim R*]. Pure.
  // sqrt_rh = sqrt(R* h), shared with the caller (the kernel's costliest operations are roots).
  static double update_h_eq(const Params& p, double r, double h, double sqrt_rh, double h_eq,
                            double dt) noexcept {
    const double k =
        (4.0 / 3.0) * p.e_eff * sqrt_rh * pow_three_halves(1.0 + p.c_spring * h_eq / r);
    const double fs = k * (h - h_eq), fth = threshold(p, r, h, h_eq);
    double sign; // +1 consolidation (towards F_s = F_th), -1 detachment (towards F_s = -F_th)
    if (fs > fth)
      sign = 1.0;
    else if (p.fusion && h_eq > 0.0 && fs < -fth)
      sign = -1.0;
    else
      return h_eq; // dead band: |F_s| <= F_th, or a non-fused contact that cannot pull
    const double cap = p.h_lim * r;
    double next;
    if (p.update == SoUpdate::explicit_euler) {
      next = h_eq + (fs - sign * fth) / (p.t_rel * k) * dt;
    } else {
      // h_eq relaxes towards the overlap where F_s = sign F_th with time constant t_rel:
      //   x = phi h_eq + (1 - phi) (h - sign F_th(x)/k(x)),  phi = exp(-dt/t_rel),
      // implicit in x because k and F_th grow with h_eq (c_spring, c_area). With u = x/R*,
      // F_th/k = c0 q(u), q = (1 + c_area u)/(1 + c_spring u)^(3/2), c0 = F_th/k at h_eq = 0.
      // Newton's method converges in 3-4 iterations (one without the factors); a fixed-point
      // pass left a residual of ~1e-4 (Appendix C.4).
      const double phi = p.t_rel > 0.0 ? std::exp(-dt / p.t_rel) : 0.0;
      const double c0 =
          fth / (k * (1.0 + p.c_area * h_eq / r)) * pow_three_halves(1.0 + p.c_spring * h_eq / r);
      const double base = phi * h_eq + (1.0 - phi) * h, gain = (1.0 - phi) * sign * c0;
      next = h_eq;
      for (int it = 0; it < 30; ++it) {
        const double u = std::clamp(next, 0.0, cap) / r;
        const double sp = 1.0 + p.c_spring * u, ar = 1.0 + p.c_area * u;
        const double inv = 1.0 / pow_three_halves(sp);
        const double dq = (p.c_area - 1.5 * p.c_spring * ar / sp) * inv; // dq/du
        const double residual = next - base + gain * ar * inv;
        const double slope = 1.0 + gain * dq / r;
        // Newton, or a plain fixed-point step where the slope is too flat to trust.
        const double step = slope > 0.05 ? residual / slope : residual;
        next -= step;
        // Quadratic convergence: after a step of 1e-8 R* the error left is ~1e-16 R*.
        if (std::abs(step) <= 1e-8 * r || (p.c_area == 0.0 && p.c_spring == 0.0)) break;
      }
    }
    return std::clamp(next, 0.0, cap);
  }
};

// Requires k.overlap > 0 (a So contact ends where the surfaces part: k -> 0 at h -> 0).
template <class Spring = SpringNow>
inline std::pair<ContactForce, SoEquilibrium::State>
evaluate(const SoEquilibrium::Params& p, const SoEquilibrium::State& s, const Kinematics& k,
         const Spring& spring = {}) noexcept {
  const double h = k.overlap, r = k.r_eff;
  SoEquilibrium::State next;
  const double sqrt_rh = std::sqrt(r * h);
  next.h_eq = SoEquilibrium::update_h_eq(p, r, h, sqrt_rh, s.h_eq, k.dt);
  // A fusion bond breaks when h_eq returns to 0 (seed 000); it forms again on new consolidation.
  const bool fused = p.fusion && next.h_eq > 0.0;
  next.fused = fused ? 1.0 : 0.0;
  const double spring_factor = SoEquilibrium::pow_three_halves(1.0 + p.c_spring * next.h_eq / r);
  const double kn = (4.0 / 3.0) * p.e_eff * sqrt_rh * spring_factor;
  double fs = kn * (h - next.h_eq);
  const bool open = !fused && fs <= 0.0; // h <= h_eq: the surfaces no longer press (M5 edge case)
  if (open) fs = 0.0;                    // only fusion bonds attract
  const double eta = 2.0 * p.beta * std::sqrt(k.m_eff * kn); // So eq. 12, with k incl. c_spring
  const double fn = open ? 0.0 : fs + eta * k.overlap_rate;
  // dF_s/dh at fixed h_eq: (2/3) E* sqrt(R*/h) f (3h - h_eq).
  const double tangent = fs > 0.0 || fused ? (2.0 / 3.0) * p.e_eff * (sqrt_rh / h) * spring_factor *
                                                 (3.0 * h - next.h_eq)
                                           : 0.0;

  const double st = 8.0 * p.g_eff * sqrt_rh;
  const double ct = 2.0 * kSqrt5Over6 * p.beta * std::sqrt(st * k.m_eff);
  const double limit = p.tension_friction == SoTensionFriction::literal
                           ? p.friction * std::abs(fn)
                           : p.friction * std::max(fn, 0.0);
  const auto t = spring(s.xi, k.normal, k.v_tangential, k.dt, st, ct, limit, p.coulomb_limit);
  next.xi = t.xi;
  return {ContactForce{fn, t.force, tangent}, next};
}

} // namespace tamp::contact
