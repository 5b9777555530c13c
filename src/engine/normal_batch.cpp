#include "engine/normal_batch.hpp"

#include <algorithm>
#include <cmath>

// Clang reports an `omp simd` loop it could not vectorise (the fuzz build's coverage
// instrumentation prevents it); the loop is still correct, only scalar.
#if defined(__clang__)
#pragma clang diagnostic ignored "-Wpass-failed"
#endif

namespace tamp::engine {

namespace {

using contact::DampingStiffness;
using contact::Luding;

// contact/luding.hpp's evaluate() up to its spring, line by line; its if-else chain on the branch
// becomes two selects. The factors that do not depend on the contact are taken out of the loop
// only where the law multiplies them first (left to right), so every product is the law's.
template <DampingStiffness Damping>
[[gnu::always_inline]] inline void luding_pass(const Luding::Params& p, PairBatch& b) noexcept {
  const double k1 = p.k1, k2_max = p.k2_max, kc = p.kc, f0 = p.f0, friction = p.friction;
  const bool hardens = k2_max > k1;
  // delta*_max = k2_max/(k2_max - k1) phi_f 2 R*: all but R* (zero when k2 never grows)
  const double star_factor = hardens ? k2_max / (k2_max - k1) * p.phi_f * 2.0 : 0.0;
  const double k2_growth = k2_max - k1;
  const double two_beta = 2.0 * p.beta;
  const double kt = p.kt_ratio * k1;
  const std::size_t count = b.size;
#pragma omp simd
  for (std::size_t q = 0; q < count; ++q) {
    const double d = b.overlap[q];
    const double delta_max = std::max(b.history[q], d);
    const double delta_star = hardens ? star_factor * b.r_eff[q] : 0.0;
    // (the growth's quotient is computed in every lane; the select keeps k2_max where it is not
    // the law's value, and no floating-point trap is enabled)
    const double k2 = delta_max >= delta_star ? k2_max : k1 + k2_growth * delta_max / delta_star;
    const double delta0 = (1.0 - k1 / k2) * delta_max;
    const double f_load = k1 * d, f_unload = k2 * (d - delta0), f_adh = -kc * d;
    const bool virgin = f_unload >= f_load, elastic = f_unload > f_adh;
    const double f_hys = virgin ? f_load : (elastic ? f_unload : f_adh);
    double kd = k1;
    if constexpr (Damping == DampingStiffness::branch) kd = virgin ? k1 : (elastic ? k2 : kc);
    const double m_eff = b.m_eff[q];
    b.fn[q] = f_hys + f0 + two_beta * std::sqrt(m_eff * kd) * b.overlap_rate[q];
    b.kt[q] = kt;
    b.ct[q] = two_beta * std::sqrt(m_eff * kt);
    b.limit[q] = friction * std::max(f_hys + kc * d, 0.0);
    b.history[q] = delta_max;
  }
}

} // namespace

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
[[gnu::target_clones("avx512f", "avx2", "default")]]
#endif
void evaluate_luding_normal_batch(const Luding::Params& params, PairBatch& batch) noexcept {
  if (params.damping == DampingStiffness::k1)
    luding_pass<DampingStiffness::k1>(params, batch);
  else
    luding_pass<DampingStiffness::branch>(params, batch);
}

} // namespace tamp::engine
