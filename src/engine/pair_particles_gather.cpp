#include "engine/pair_particles_gather.hpp"

#include <immintrin.h>

#include "engine/avx512.hpp"

// GCC 12 warns that the AVX-512 intrinsics' own "undefined" source operands (avx512fintrin.h)
// may be used uninitialised: they are by design, and masked off.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace tamp::engine {

void gather_pair_particles_one_by_one(const ContactStore& c, const ParticleStore& p,
                                      const std::uint32_t* slot, std::size_t n, bool spring,
                                      PairBatch& batch) noexcept {
  for (std::size_t q = 0; q < n; ++q) {
    const std::uint32_t k = slot[q], i = c.pairs[k].i, j = c.pairs[k].j;
    batch.mi[q] = p.mass[i], batch.mj[q] = p.mass[j];
    batch.vix[q] = p.v[i].x, batch.viy[q] = p.v[i].y, batch.viz[q] = p.v[i].z;
    batch.vjx[q] = p.v[j].x, batch.vjy[q] = p.v[j].y, batch.vjz[q] = p.v[j].z;
    batch.wix[q] = p.omega[i].x, batch.wiy[q] = p.omega[i].y, batch.wiz[q] = p.omega[i].z;
    batch.wjx[q] = p.omega[j].x, batch.wjy[q] = p.omega[j].y, batch.wjz[q] = p.omega[j].z;
    if (spring) {
      const double* xi = c.state[k];
      batch.xix[q] = xi[0], batch.xiy[q] = xi[1], batch.xiz[q] = xi[2];
    }
  }
}

namespace {
// The three components of the Vec3s at 3 * index (x, y, z) into a[q..], b[q..] and c[q..], for
// the lanes of `lanes`.
[[gnu::target("avx512f")]] inline void gather_vec3(const double* base, __m512i index3,
                                                   __mmask8 lanes, double* a, double* b,
                                                   double* c) noexcept {
  const __m512d zero = _mm512_setzero_pd();
  _mm512_mask_storeu_pd(a, lanes, _mm512_mask_i64gather_pd(zero, lanes, index3, base, 8));
  _mm512_mask_storeu_pd(b, lanes, _mm512_mask_i64gather_pd(zero, lanes, index3, base + 1, 8));
  _mm512_mask_storeu_pd(c, lanes, _mm512_mask_i64gather_pd(zero, lanes, index3, base + 2, 8));
}
} // namespace

// A pair (i, j) is one 64-bit lane, i in its low half, gathered at its slot; a particle's Vec3s
// are the doubles at 3i, 3i+1 and 3i+2. Masked lanes past n read nothing.
[[gnu::target("avx512f")]] void gather_pair_particles_by_eight(const ContactStore& c,
                                                               const ParticleStore& p,
                                                               const std::uint32_t* slot,
                                                               std::size_t n, bool spring,
                                                               PairBatch& batch) noexcept {
  static_assert(sizeof(PairIndex) == 8 && sizeof(Vec3) == 3 * sizeof(double));
  if (n == 0) return;
  const auto* pairs = reinterpret_cast<const long long*>(c.pairs.data());
  const double* v = &p.v.data()->x;
  const double* w = &p.omega.data()->x;
  const double* mass = p.mass.data();
  const double* state = c.state[0];
  const __m512i words = _mm512_set1_epi64(static_cast<long long>(c.state.words()));
  const __m512i low = _mm512_set1_epi64(0xffffffffLL);
  for (std::size_t q = 0; q < n; q += 8) {
    const std::size_t left = n - q;
    const __mmask8 lanes = first_lanes(left);
    const __m256i k = _mm512_castsi512_si256(_mm512_maskz_loadu_epi32(lanes, slot + q));
    const __m512i ij = _mm512_mask_i32gather_epi64(_mm512_setzero_si512(), lanes, k, pairs, 8);
    const __m512i i = _mm512_and_epi64(ij, low);
    const __m512i j = _mm512_srli_epi64(ij, 32);
    const __m512d zero = _mm512_setzero_pd();
    _mm512_mask_storeu_pd(batch.mi + q, lanes, _mm512_mask_i64gather_pd(zero, lanes, i, mass, 8));
    _mm512_mask_storeu_pd(batch.mj + q, lanes, _mm512_mask_i64gather_pd(zero, lanes, j, mass, 8));
    const __m512i i3 = _mm512_add_epi64(_mm512_slli_epi64(i, 1), i);
    const __m512i j3 = _mm512_add_epi64(_mm512_slli_epi64(j, 1), j);
    gather_vec3(v, i3, lanes, batch.vix + q, batch.viy + q, batch.viz + q);
    gather_vec3(v, j3, lanes, batch.vjx + q, batch.vjy + q, batch.vjz + q);
    gather_vec3(w, i3, lanes, batch.wix + q, batch.wiy + q, batch.wiz + q);
    gather_vec3(w, j3, lanes, batch.wjx + q, batch.wjy + q, batch.wjz + q);
    if (spring) { // the State of slot k starts at word k * words
      const __m512i start = _mm512_mul_epu32(_mm512_cvtepu32_epi64(k), words);
      gather_vec3(state, start, lanes, batch.xix + q, batch.xiy + q, batch.xiz + q);
    }
  }
  // The upper halves of the vector registers cleared before the scalar code that follows
  // (engine/integration_pass.cpp says why; tests/support/vector_state.hpp tests it).
  _mm256_zeroupper();
}

void gather_pair_particles(const ContactStore& c, const ParticleStore& p, const std::uint32_t* slot,
                           std::size_t n, bool spring, PairBatch& batch) noexcept {
  if (avx512_available())
    gather_pair_particles_by_eight(c, p, slot, n, spring, batch);
  else
    gather_pair_particles_one_by_one(c, p, slot, n, spring, batch);
}

} // namespace tamp::engine
