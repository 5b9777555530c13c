#include "engine/integration_pass.hpp"

#include <cstdint>
#include <immintrin.h>

#include "engine/avx512.hpp"
#include "engine/position_radius_rows.hpp"

// GCC 12 warns that the AVX-512 intrinsics' own "undefined" source operands (avx512fintrin.h)
// may be used uninitialised: they are by design.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace tamp::engine {

namespace {
// Particle i's row of position and radius.
inline void write_row(const IntegrationArrays& a, std::size_t i) noexcept {
  PositionRadiusRows::set(a.rows, i, a.x[i], a.radius[i]);
}

void integrate_one(const IntegrationArrays& a, const IntegrationStep& s, std::size_t i,
                   IntegrationTotals& out) noexcept {
  if (s.closing) {
    const double v2 = close_half_kick(a.v[i], a.omega[i], a.kick_v[i], a.kick_omega[i], a.force[i],
                                      a.torque[i], s.cap, out.capped);
    out.largest_v2 = fold_speed2(out.largest_v2, v2);
  }
  a.v[i] += a.kick_v[i] * a.force[i];
  a.omega[i] += a.kick_omega[i] * a.torque[i];
  if (a.mass != nullptr) {
    a.force[i] = a.mass[i] * s.gravity;
    a.torque[i] = {};
  }
  a.x[i] += s.dt * a.v[i];
  if (a.rows != nullptr) write_row(a, i);
  if (a.x_at_build != nullptr) out.drifts.add(norm2(a.x[i] - a.x_at_build[i]));
}

// Lane tables for eight particles as three vectors of 24 doubles (x0 y0 z0 x1 ...; double f of
// the eight is lane f mod 8 of vector f / 8).
// A factor per particle spread over its three components: vector r takes lanes kSpread[r].
alignas(64) constexpr std::int64_t kSpread[3][8] = {
    {0, 0, 0, 1, 1, 1, 2, 2}, {2, 3, 3, 3, 4, 4, 4, 5}, {5, 5, 6, 6, 6, 7, 7, 7}};
// Component c of the eight particles into one vector, in two two-source permutes: the first
// takes what vectors 0 and 1 hold (indices 8-15 name vector 1), the second keeps those lanes
// (0-7) and takes the rest from vector 2 (8-15).
alignas(64) constexpr std::int64_t kFirst[3][8] = {
    {0, 3, 6, 9, 12, 15, 0, 0}, {1, 4, 7, 10, 13, 0, 0, 0}, {2, 5, 8, 11, 14, 0, 0, 0}};
alignas(64) constexpr std::int64_t kSecond[3][8] = {
    {0, 1, 2, 3, 4, 5, 10, 13}, {0, 1, 2, 3, 4, 8, 11, 14}, {0, 1, 2, 3, 4, 9, 12, 15}};

struct Eight {
  __m512d r[3];
};

[[gnu::target("avx512f")]] inline Eight load_eight(const Vec3* p) noexcept {
  const double* d = &p->x;
  return {{_mm512_loadu_pd(d), _mm512_loadu_pd(d + 8), _mm512_loadu_pd(d + 16)}};
}

[[gnu::target("avx512f")]] inline void store_eight(Vec3* p, const Eight& e) noexcept {
  double* d = &p->x;
  _mm512_storeu_pd(d, e.r[0]);
  _mm512_storeu_pd(d + 8, e.r[1]);
  _mm512_storeu_pd(d + 16, e.r[2]);
}

// |e|^2 of each particle, as norm2() sums it: (x x + y y) + z z.
[[gnu::target("avx512f")]] inline __m512d norm2_eight(const Eight& e) noexcept {
  __m512d sq[3];
  for (int r = 0; r < 3; ++r) sq[r] = _mm512_mul_pd(e.r[r], e.r[r]);
  __m512d c[3];
  for (int k = 0; k < 3; ++k) {
    const __m512d first = _mm512_permutex2var_pd(sq[0], _mm512_load_si512(kFirst[k]), sq[1]);
    c[k] = _mm512_permutex2var_pd(first, _mm512_load_si512(kSecond[k]), sq[2]);
  }
  return _mm512_add_pd(_mm512_add_pd(c[0], c[1]), c[2]);
}
} // namespace

void integrate_particles_one_by_one(const IntegrationArrays& a, const IntegrationStep& s,
                                    std::size_t begin, std::size_t end,
                                    IntegrationTotals& out) noexcept {
  for (std::size_t i = begin; i < end; ++i) integrate_one(a, s, i, out);
}

[[gnu::target("avx512f")]] void integrate_particles_by_eight(const IntegrationArrays& a,
                                                             const IntegrationStep& s,
                                                             std::size_t begin, std::size_t end,
                                                             IntegrationTotals& out) noexcept {
  static_assert(sizeof(Vec3) == 3 * sizeof(double));
  const __m512i spread[3] = {_mm512_load_si512(kSpread[0]), _mm512_load_si512(kSpread[1]),
                             _mm512_load_si512(kSpread[2])};
  const __m512d dt = _mm512_set1_pd(s.dt);
  const bool capping = s.cap > 0.0;
  const __m512d cap2 = _mm512_set1_pd(s.cap * s.cap);
  // g over the three vectors of eight particles' components (x y z x y z ...).
  const double gravity[3] = {s.gravity.x, s.gravity.y, s.gravity.z};
  Eight g;
  for (int r = 0; r < 3; ++r) {
    alignas(64) double lanes[8];
    for (int l = 0; l < 8; ++l) lanes[l] = gravity[(8 * r + l) % 3];
    g.r[r] = _mm512_load_pd(lanes);
  }
  std::size_t i = begin;
  for (; i + 8 <= end; i += 8) {
    Eight v = load_eight(a.v + i), w = load_eight(a.omega + i);
    const Eight f = load_eight(a.force + i), t = load_eight(a.torque + i);
    const __m512d kv = _mm512_loadu_pd(a.kick_v + i), kw = _mm512_loadu_pd(a.kick_omega + i);
    Eight dv, dw; // kick * force and kick * torque, component by component
    for (int r = 0; r < 3; ++r) {
      dv.r[r] = _mm512_mul_pd(_mm512_permutexvar_pd(spread[r], kv), f.r[r]);
      dw.r[r] = _mm512_mul_pd(_mm512_permutexvar_pd(spread[r], kw), t.r[r]);
    }
    if (s.closing) {
      for (int r = 0; r < 3; ++r) {
        v.r[r] = _mm512_add_pd(v.r[r], dv.r[r]);
        w.r[r] = _mm512_add_pd(w.r[r], dw.r[r]);
      }
      const __m512d v2 = norm2_eight(v);
      __mmask8 aside = _mm512_cmp_pd_mask(v2, v2, _CMP_UNORD_Q);
      if (capping) aside = static_cast<__mmask8>(aside | _mm512_cmp_pd_mask(v2, cap2, _CMP_GT_OQ));
      if (aside != 0) {     // nothing is stored yet: these eight from the start, one at a time
        _mm256_zeroupper(); // (see below)
        integrate_particles_one_by_one(a, s, i, i + 8, out);
        continue;
      }
      // No NaN among the eight: folding them one by one gives their largest (or the fold's own
      // value, where it is not NaN and larger).
      out.largest_v2 = fold_speed2(out.largest_v2, _mm512_reduce_max_pd(v2));
    }
    for (int r = 0; r < 3; ++r) {
      v.r[r] = _mm512_add_pd(v.r[r], dv.r[r]);
      w.r[r] = _mm512_add_pd(w.r[r], dw.r[r]);
    }
    Eight x = load_eight(a.x + i);
    for (int r = 0; r < 3; ++r) x.r[r] = _mm512_add_pd(x.r[r], _mm512_mul_pd(dt, v.r[r]));
    store_eight(a.v + i, v);
    store_eight(a.omega + i, w);
    store_eight(a.x + i, x);
    if (a.rows != nullptr)
      for (std::size_t l = i; l < i + 8; ++l) write_row(a, l);
    if (a.mass != nullptr) { // the weights m g, the torques zero
      const __m512d m = _mm512_loadu_pd(a.mass + i);
      Eight weight;
      for (int r = 0; r < 3; ++r)
        weight.r[r] = _mm512_mul_pd(_mm512_permutexvar_pd(spread[r], m), g.r[r]);
      store_eight(a.force + i, weight);
      store_eight(a.torque + i,
                  Eight{{_mm512_setzero_pd(), _mm512_setzero_pd(), _mm512_setzero_pd()}});
    }
    if (a.x_at_build == nullptr) continue;
    const Eight b = load_eight(a.x_at_build + i);
    Eight d;
    for (int r = 0; r < 3; ++r) d.r[r] = _mm512_sub_pd(x.r[r], b.r[r]);
    const __m512d d2 = norm2_eight(d);
    // LargestDrifts::add returns at once for a value not above the second largest (and that
    // only grows): only the others are added, in order.
    const __mmask8 above = _mm512_cmp_pd_mask(d2, _mm512_set1_pd(out.drifts.second), _CMP_NLE_UQ);
    if (above == 0) continue;
    alignas(64) double lanes[8];
    _mm512_store_pd(lanes, d2);
    for (unsigned m = above; m != 0; m &= m - 1) out.drifts.add(lanes[__builtin_ctz(m)]);
  }
  // The upper halves of the vector registers cleared before the scalar code (SSE2, as all of the
  // engine but its kernels) runs: GCC 12 left them dirty on this path, and every SSE instruction
  // after it paid for that until the next clearing (the neighbour-list rebuilds of die_psd.toml
  // took 2.5 times as long). tests/support/vector_state.hpp tests it.
  _mm256_zeroupper();
  integrate_particles_one_by_one(a, s, i, end, out);
}

void integrate_particles(const IntegrationArrays& a, const IntegrationStep& s, std::size_t begin,
                         std::size_t end, IntegrationTotals& out) noexcept {
  if (avx512_available())
    integrate_particles_by_eight(a, s, begin, end, out);
  else
    integrate_particles_one_by_one(a, s, begin, end, out);
}

} // namespace tamp::engine
