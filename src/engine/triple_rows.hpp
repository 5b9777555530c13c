#pragma once
// Eight triples of doubles (a particle's Vec3 at 3 i, or a State's first three words at words k)
// into vectors of their first, second and third values: each triple by a masked 256-bit load of
// three lanes (no read past the three, so no read past an array's end), and the eight transposed as
// the scans transpose their rows of position and radius (engine/position_radius_rows.hpp). They
// replace the gathers of one value of eight particles each: on the AMD EPYC (Zen 5) host of
// 2026-12-21 those ran slower than loading the values one at a time
// (engine/pair_particles_gather.cpp has the numbers).
#include <cstddef>
#include <immintrin.h>

#include "engine/position_radius_rows.hpp"

namespace tamp::engine {

// The triples at base + at[0] .. base + at[7] into a, b and c, lane by lane (each at[] read; a
// caller's spare lanes repeat a valid one, and their values are not stored). The fourth lanes of
// the loads are 0.
[[gnu::target("avx512f,avx512vl")]] inline void load_triples(const double* base,
                                                             const std::size_t* at, __m512d& a,
                                                             __m512d& b, __m512d& c) noexcept {
  constexpr __mmask8 kThree = 0x7;
  __m512d rows[4], fourth;
  for (std::size_t h = 0; h < 4; ++h)
    rows[h] =
        _mm512_insertf64x4(_mm512_castpd256_pd512(_mm256_maskz_loadu_pd(kThree, base + at[2 * h])),
                           _mm256_maskz_loadu_pd(kThree, base + at[2 * h + 1]), 1);
  transpose_rows(rows, a, b, c, fourth); // (the fourth lanes: zeros)
}

} // namespace tamp::engine
