#include "engine/normal_batch.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

// Clang reports an `omp simd` loop it could not vectorise (the fuzz build's coverage
// instrumentation prevents it); the loop is still correct, only scalar.
#if defined(__clang__)
#pragma clang diagnostic ignored "-Wpass-failed"
#endif

namespace tamp::engine {

namespace {

using contact::DampingStiffness;
using contact::Luding;
using contact::Tabulated;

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
    const double delta_max = std::max(b.history[0][q], d);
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
    b.history[0][q] = delta_max;
  }
}

// contact/tabulated.hpp's evaluate() and ContactTable::at() up to the spring, in three passes: the
// table's search, the loading and unloading curves as selects, and the arcsine.
[[gnu::always_inline]] inline void tabulated_pass(const Tabulated::Params& p,
                                                  PairBatch& b) noexcept {
  const contact::ContactTable& table = *p.table;
  const double* const overlap = table.overlap.data();
  const double* const force = table.force.data();
  const double* const radius = table.radius.data();
  const auto rows = static_cast<std::int64_t>(table.overlap.size()); // >= 2 (validated)
  const double table_radius = table.table_radius;
  const double two_p0 = 2.0 * p.contact_pressure, e_eff = p.e_eff;
  const double friction = p.friction, kt = p.kt;
  const std::size_t count = b.size;
  double* const h_max = b.history[0];
  double* const f0 = b.history[1];
  double* const a0 = b.history[2];
  alignas(64) double scale[PairBatch::kCapacity], scaled[PairBatch::kCapacity];
  alignas(64) std::int64_t row[PairBatch::kCapacity];
#pragma omp simd
  for (std::size_t q = 0; q < count; ++q) {
    scale[q] = b.r_eff[q] / table_radius; // geometric similarity
    scaled[q] = b.overlap[q] / scale[q];  // the overlap of the table's own pair
    row[q] = 0;
  }
  // The first row whose overlap exceeds the scaled one (std::upper_bound's partition point; NaN
  // goes past the end as there): the answer lies in [row, row + len] at every halving.
  for (std::int64_t len = rows; len > 1;) {
    const std::int64_t half = len / 2;
#pragma omp simd
    for (std::size_t q = 0; q < count; ++q)
      row[q] += !(scaled[q] < overlap[row[q] + half]) ? half : 0;
    len -= half;
  }
  // ContactTable::at() at the scaled overlap: the segment below the row, the first or the last
  // one outside the table; scaled back to the contact's pair.
  alignas(64) double f_load[PairBatch::kCapacity], a_load[PairBatch::kCapacity];
#pragma omp simd
  for (std::size_t q = 0; q < count; ++q) {
    const std::int64_t above = row[q] + (!(scaled[q] < overlap[row[q]]) ? 1 : 0);
    const std::int64_t k = std::min(std::max(above, std::int64_t{1}), rows - 1) - 1;
    const double span = overlap[k + 1] - overlap[k];
    const double t = (scaled[q] - overlap[k]) / span;
    const double s = scale[q];
    f_load[q] = (force[k] + t * (force[k + 1] - force[k])) * s * s;
    a_load[q] = (radius[k] + t * (radius[k + 1] - radius[k])) * s;
  }
  // The unloading curve from the last h_max (the values of a loading lane are not used: its h_u*
  // may be zero and its quotients infinite or NaN, and no floating-point trap is enabled).
#pragma omp simd
  for (std::size_t q = 0; q < count; ++q) {
    const double h = b.overlap[q];
    const bool loading = h >= h_max[q];
    const double hu_star = two_p0 * a0[q] / e_eff;
    const double ratio = (h_max[q] - h) / hu_star;
    const double c = std::sqrt(1.0 - ratio * ratio); // a/a0
    const double f_unload = contact::unloading_force(f0[q], ratio, c);
    // (open, ratio >= 1: no force, the residual overlap h_max - h_u*)
    const double fn = loading ? f_load[q] : (ratio < 1.0 ? f_unload : 0.0);
    b.fn[q] = fn;
    b.kt[q] = kt;
    b.ct[q] = 0.0; // no viscous damping: the unloading hysteresis is the damping
    b.limit[q] = friction * fn;
    h_max[q] = loading ? h : h_max[q];
    f0[q] = loading ? f_load[q] : f0[q];
    a0[q] = loading ? a_load[q] : a0[q];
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

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
[[gnu::target_clones("avx512f", "avx2", "default")]]
#endif
void evaluate_tabulated_normal_batch(const Tabulated::Params& params, PairBatch& batch) noexcept {
  tabulated_pass(params, batch);
}

} // namespace tamp::engine
