#pragma once
// Hertz-Mindlin's normal part for one lane of a batch: contact/hertz_mindlin.hpp's evaluate() up
// to its spring, line by line (the products in the law's order: (4/3 E*) a delta,
// (2 sqrt(5/6)) beta sqrt(S m*); std::max(f, 0) as a select), so the bits are the law's. One copy
// for the two batched kernels that need it: the particle pairs' whole-law pass
// (engine/pair_batch.cpp) and the walls' normal pass (engine/normal_batch.cpp).
#include <cmath>

#include "contact/hertz_mindlin.hpp"

namespace tamp::engine {

struct HertzMindlinNormal {
  double fn;      // normal force [N]
  double sn;      // normal stiffness dF_n/d(delta) [N/m]
  double st;      // tangential stiffness [N/m]
  double ct;      // tangential damping [N s/m]
  double f_limit; // Coulomb limit mu max(F_n, 0) [N]
};

// overlap_rate = d(delta)/dt (= -v_n). Inlined into the callers' `omp simd` loops.
template <bool Clip>
[[gnu::always_inline]] inline HertzMindlinNormal
hertz_mindlin_normal_lane(const contact::HertzMindlin::Params& p, double overlap, double r_eff,
                          double m_eff, double overlap_rate) noexcept {
  const double a = std::sqrt(r_eff * overlap); // contact radius
  const double sn = 2.0 * p.e_eff * a;
  const double st = 8.0 * p.g_eff * a;
  const double elastic = (4.0 / 3.0) * p.e_eff * a * overlap;
  const double cn = 2.0 * contact::kSqrt5Over6 * p.beta * std::sqrt(sn * m_eff);
  double fn = elastic + cn * overlap_rate;
  if constexpr (Clip) fn = fn < 0.0 ? 0.0 : fn;
  const double ct = 2.0 * contact::kSqrt5Over6 * p.beta * std::sqrt(st * m_eff);
  return {fn, sn, st, ct, p.friction * (fn < 0.0 ? 0.0 : fn)};
}

} // namespace tamp::engine
