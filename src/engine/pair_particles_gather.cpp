#include "engine/pair_particles_gather.hpp"

#include <immintrin.h>

#include "engine/avx512.hpp"
#include "engine/triple_rows.hpp"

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
// The triples at base + at[0] .. base + at[7] (engine/triple_rows.hpp) into a[q..], b[q..] and
// c[q..], for the lanes of `lanes`.
[[gnu::target("avx512f,avx512vl")]] inline void triples(const double* base, const std::size_t* at,
                                                        __mmask8 lanes, double* a, double* b,
                                                        double* c) noexcept {
  __m512d x, y, z;
  load_triples(base, at, x, y, z);
  _mm512_mask_storeu_pd(a, lanes, x);
  _mm512_mask_storeu_pd(b, lanes, y);
  _mm512_mask_storeu_pd(c, lanes, z);
}
} // namespace

// Eight pairs at a time: each end's velocity and spin (and each pair's spring) loaded whole, as
// three lanes of a 256-bit row, and eight such rows transposed into vectors of x, y and z, as the
// scan transposes its rows of position and radius (engine/position_radius_rows.hpp). Gathers
// (one instruction per value and eight pairs) were the first way: on the AMD EPYC (Zen 5) host
// of 2026-12-21 they ran slower than one pair at a time (the touching pairs 20 against 17.7 ns a
// contact-step at 10k, 28 against 21-22 at 200k); Intel's Xeon had run them 10 % faster. Lanes
// past n repeat lane 0's pair, and their stores are masked off. (Loading only the lanes below n,
// by a mask per row, cost the touching pairs 10 % at 10k.)
[[gnu::target("avx512f,avx512vl")]] void gather_pair_particles_by_eight(const ContactStore& c,
                                                                        const ParticleStore& p,
                                                                        const std::uint32_t* slot,
                                                                        std::size_t n, bool spring,
                                                                        PairBatch& batch) noexcept {
  static_assert(sizeof(Vec3) == 3 * sizeof(double));
  const PairIndex* pairs = c.pairs.data();
  const double* v = &p.v.data()->x;
  const double* w = &p.omega.data()->x;
  const double* mass = p.mass.data();
  const double* state = c.state[0];
  const std::size_t words = c.state.words();
  for (std::size_t q = 0; q < n; q += 8) {
    const std::size_t left = n - q, count = left < 8 ? left : 8;
    const __mmask8 lanes = first_lanes(left);
    std::size_t at_i[8], at_j[8], at_state[8]; // the values' offsets (3 i, 3 j, words k)
    for (std::size_t l = 0; l < 8; ++l) {
      const std::uint32_t k = slot[q + (l < count ? l : 0)];
      const std::uint32_t i = pairs[k].i, j = pairs[k].j;
      if (l < count) batch.mi[q + l] = mass[i], batch.mj[q + l] = mass[j];
      at_i[l] = 3 * std::size_t{i}, at_j[l] = 3 * std::size_t{j}, at_state[l] = words * k;
    }
    triples(v, at_i, lanes, batch.vix + q, batch.viy + q, batch.viz + q);
    triples(v, at_j, lanes, batch.vjx + q, batch.vjy + q, batch.vjz + q);
    triples(w, at_i, lanes, batch.wix + q, batch.wiy + q, batch.wiz + q);
    triples(w, at_j, lanes, batch.wjx + q, batch.wjy + q, batch.wjz + q);
    if (spring) triples(state, at_state, lanes, batch.xix + q, batch.xiy + q, batch.xiz + q);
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
