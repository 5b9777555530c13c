#pragma once
// Each particle's position and radius as one row of four doubles, 32-byte aligned, copied at the
// start of the batched pair stage (World::compute_pair_forces_batched) for its scan of the
// candidates (engine/pair_selection.hpp): one 256-bit load of a row gives what three gathers of
// the Vec3 positions and one of the radii gave, and eight pairs' rows are transposed into
// vectors of x, y, z and r by a few shuffles. In a micro-benchmark of the scan's core on the AMD
// host of 2026-12-21 (3,255 particles, 6,500 candidates): 1.0 ns a candidate against 2.3 with the
// gathers.
#include <cstddef>
#include <cstdint>
#include <immintrin.h>
#include <vector>

#include "core/vec3.hpp"
#include "engine/particle_store.hpp"

namespace tamp::engine {

class PositionRadiusRows {
public:
  static constexpr std::size_t kWidth = 4; // x, y, z, r

  // Room for n rows (their values are those of copy()).
  void resize(std::size_t n) {
    storage_.resize(kWidth * n + kWidth); // a row more: the aligned start may be one row in
    const auto address = reinterpret_cast<std::uintptr_t>(storage_.data());
    offset_ = ((kAlignment - address % kAlignment) % kAlignment) / sizeof(double);
    rows_ = n;
  }
  // Row i of the rows at `rows`: position x and radius r.
  static void set(double* rows, std::size_t i, const Vec3& x, double r) noexcept {
    double* row = rows + kWidth * i;
    row[0] = x.x, row[1] = x.y, row[2] = x.z, row[3] = r;
  }
  // Rows begin .. end-1 from the particles' positions and radii.
  void copy(const ParticleStore& p, std::size_t begin, std::size_t end) noexcept {
    for (std::size_t i = begin; i < end; ++i) set(data(), i, p.x[i], p.radius[i]);
  }
  std::size_t size() const noexcept { return rows_; }
  double* data() noexcept { return storage_.data() + offset_; }
  const double* data() const noexcept { return storage_.data() + offset_; }

private:
  static constexpr std::size_t kAlignment = kWidth * sizeof(double);
  std::vector<double> storage_; // (new gives 16-byte alignment: the rows start 0 or 2 in)
  std::size_t offset_ = 0, rows_ = 0;
};

// Rows a and b in the low and high halves of a vector.
[[gnu::target("avx512f")]] inline __m512d two_rows(const double* rows, std::uint64_t a,
                                                   std::uint64_t b) noexcept {
  constexpr std::size_t w = PositionRadiusRows::kWidth;
  return _mm512_insertf64x4(_mm512_castpd256_pd512(_mm256_load_pd(rows + w * a)),
                            _mm256_load_pd(rows + w * b), 1);
}

// Four vectors of two rows each, rows 2q and 2q+1 in v[q], into vectors of the eight rows' x, y, z
// and r (the pair scan's ends, the wall scan's particles). Per 128-bit lane, unpacklo takes (x, z)
// and unpackhi (y, r) of two rows; a permute of two such vectors puts their lanes in pair order.
[[gnu::target("avx512f")]] inline void transpose_rows(const __m512d* v, __m512d& x, __m512d& y,
                                                      __m512d& z, __m512d& r) noexcept {
  // t0 = x0 x2 z0 z2 x1 x3 z1 z3, t1 = y0 y2 r0 r2 y1 y3 r1 r3 (and t2, t3 for rows 4-7).
  const __m512d t0 = _mm512_unpacklo_pd(v[0], v[1]), t1 = _mm512_unpackhi_pd(v[0], v[1]);
  const __m512d t2 = _mm512_unpacklo_pd(v[2], v[3]), t3 = _mm512_unpackhi_pd(v[2], v[3]);
  const __m512i first = _mm512_set_epi64(13, 9, 12, 8, 5, 1, 4, 0);
  const __m512i second = _mm512_set_epi64(15, 11, 14, 10, 7, 3, 6, 2);
  x = _mm512_permutex2var_pd(t0, first, t2);
  z = _mm512_permutex2var_pd(t0, second, t2);
  y = _mm512_permutex2var_pd(t1, first, t3);
  r = _mm512_permutex2var_pd(t1, second, t3);
}

} // namespace tamp::engine
