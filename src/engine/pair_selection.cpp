#include "engine/pair_selection.hpp"

#include "engine/avx512.hpp"
#include "engine/position_radius_rows.hpp"

#include <algorithm>
#include <cstring>
#include <immintrin.h>
#include <unistd.h>

// GCC 12 warns that the AVX-512 intrinsics' own "undefined" source operands (avx512fintrin.h)
// may be used uninitialised: they are by design, and masked off.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace tamp::engine {

namespace {
// How far ahead the sweep looks for the farthest second particle: one batch of candidates (a
// batch's scan, gather and kernel take a few hundred nanoseconds, more than a fetch from
// memory); their pairs were prefetched with the States two batches ahead (in every bed large
// enough for the sweep), so reading them here does not wait.
constexpr std::size_t kLookahead = PairBatch::kCapacity;
// The States', two batches ahead: the scan of a batch and its gather, which read them, are a
// batch's candidates apart (64 candidates and 256 gave the gather's wait less back).
constexpr std::size_t kStateLookahead = 2 * PairBatch::kCapacity;
// The sweep runs this many particles past that second particle (16 to 1,024 gave the same
// within the noise at 200k).
constexpr std::size_t kSweepMargin = 64;

template <class T> void prefetch(const T* address) noexcept {
  __builtin_prefetch(address, 0, 3);
}

// The lines of particles sweep.next .. `to` (eight at a time, none past the last whole eight) of
// each array the batches read and write: rows of position and radius, velocities, spins, masses,
// forces and torques.
void sweep_to(const ParticleStore& p, const double* rows, std::size_t to,
              ParticleSweep& sweep) noexcept {
  const std::size_t last_eight = p.size() & ~std::size_t{7};
  sweep.reach = std::min(std::max(sweep.reach, to), last_eight);
  for (; sweep.next < sweep.reach; sweep.next += 8) {
    const std::size_t i = sweep.next;
    const auto* row = reinterpret_cast<const char*>(rows + PositionRadiusRows::kWidth * i);
    for (std::size_t line = 0; line < 4; ++line) prefetch(row + 64 * line); // 8 x 32 bytes
    for (const Vec3* a : {p.v.data(), p.omega.data(), p.force.data(), p.torque.data()}) {
      const auto* first = reinterpret_cast<const char*>(a + i);
      for (std::size_t line = 0; line < 3; ++line) prefetch(first + 64 * line); // 8 x 24 bytes
    }
    prefetch(p.mass.data() + i); // (its next line is the next eight's)
  }
}

// (Two copies of the loop: a run-time test of cohesion in it cost 8 %.) Without prefetches: in
// this loop they cost more than they saved at 10k (+6 to +10 %, against -4 % at 200k).
template <bool kHoldsApart>
std::size_t one_by_one(const ContactStore& c, const ParticleStore& p, std::size_t begin,
                       std::size_t end, const PeriodicXY& periodic, PairBatch& batch,
                       std::uint32_t* slot, PairSelection& out) noexcept {
  const PairIndex* pairs = c.pairs.data();
  const Vec3* x = p.x.data();
  const double* radius = p.radius.data();
  std::size_t n = out.touching, opened = 0, k = begin;
  // Without a branch on the outcome (half the candidates do not touch: it would be mispredicted
  // half the time): every candidate is written at position n, which advances only if it touches.
  // Eight at a time while both lists have room for eight more, as the other way stops.
  while (k < end && has_room_for_eight(n, opened))
    for (const std::size_t eight_end = std::min(end, k + 8); k < eight_end; ++k) {
      const std::uint32_t i = pairs[k].i, j = pairs[k].j;
      const Vec3 d = periodic.image(x[j] - x[i]);
      const double rsum = radius[i] + radius[j];
      const bool was = c.touching[k] != 0;
      bool now = !(norm2(d) >= rsum * rsum);
      if constexpr (kHoldsApart) now = now || was;
      batch.dx[n] = d.x, batch.dy[n] = d.y, batch.dz[n] = d.z;
      batch.ri[n] = radius[i], batch.rj[n] = radius[j];
      slot[n] = static_cast<std::uint32_t>(k);
      n += now ? 1 : 0;
      if (!now & was) out.opened_slot[opened++] = static_cast<std::uint32_t>(k);
    }
  out.touching = n;
  out.opened = opened;
  return k;
}
} // namespace

std::size_t select_touching_one_by_one(const ContactStore& c, const ParticleStore& p,
                                       std::size_t begin, std::size_t end, bool holds_apart,
                                       const PeriodicXY& periodic, PairBatch& batch,
                                       std::uint32_t* slot, PairSelection& out) noexcept {
  return holds_apart ? one_by_one<true>(c, p, begin, end, periodic, batch, slot, out)
                     : one_by_one<false>(c, p, begin, end, periodic, batch, slot, out);
}

// Eight candidates per step: a pair (i, j) is one 64-bit word, i in its low half. Each end's
// position and radius is one row of PositionRadiusRows, loaded whole (engine/position_radius_rows
// .hpp says why); lanes past `end` take particle 0's rows, and their results are masked off.
// (Two copies, with and without the sweep: with a run-time test in the loop instead, the scan
// without the particles' prefetches of the time kept half their cost, 0.97 s against 0.91 over
// the tabulated law's 5,000 steps.)
namespace {
template <bool kSweeping>
[[gnu::target("avx512f")]] std::size_t
by_eight(const ContactStore& c, const ParticleStore& p, const double* rows, std::size_t begin,
         std::size_t end, bool holds_apart, bool prefetch_states, ParticleSweep* sweep,
         PairBatch& batch, std::uint32_t* slot, PairSelection& out) noexcept {
  static_assert(sizeof(PairIndex) == 8);
  const PairIndex* pairs = c.pairs.data();
  const std::size_t ahead_end = c.size() > kLookahead ? c.size() - kLookahead : 0;
  const __m512i lane_index = _mm512_set_epi32(0, 0, 0, 0, 0, 0, 0, 0, 7, 6, 5, 4, 3, 2, 1, 0);
  std::size_t n = out.touching, opened = 0, k = begin;
  // The candidates' States (the gather reads a touching pair's spring, the store writes it):
  // `words` cache lines per eight candidates; and the candidates themselves, a line per eight
  // (the scan's loads of them were its longest wait at 200k once the States were prefetched).
  const std::size_t words = c.state.words();
  const std::size_t state_ahead_end =
      prefetch_states && c.size() > kStateLookahead ? c.size() - kStateLookahead : 0;
  for (; k < end && has_room_for_eight(n, opened); k += 8) {
    if (k < state_ahead_end) {
      const auto* ahead = reinterpret_cast<const char*>(c.state[k + kStateLookahead]);
      for (std::size_t w = 0; w < words; ++w) prefetch(ahead + 64 * w);
      prefetch(pairs + k + kStateLookahead);
    }
    if constexpr (kSweeping)
      if (k < ahead_end) sweep_to(p, rows, pairs[k + kLookahead].j + kSweepMargin, *sweep);
    const std::size_t left = end - k;
    const __mmask8 lanes = first_lanes(left);
    // The eight pairs' rows, two to a vector (masked lanes: particle 0's), transposed.
    alignas(64) std::uint64_t ij[8];
    _mm512_store_si512(ij, _mm512_maskz_loadu_epi64(lanes, pairs + k));
    __m512d ends_i[4], ends_j[4];
    for (std::size_t q = 0; q < 4; ++q) {
      const std::uint64_t a = ij[2 * q], b = ij[2 * q + 1];
      ends_i[q] = two_rows(rows, a & 0xffffffffu, b & 0xffffffffu);
      ends_j[q] = two_rows(rows, a >> 32, b >> 32);
    }
    __m512d xi, yi, zi, ri, xj, yj, zj, rj;
    transpose_rows(ends_i, xi, yi, zi, ri);
    transpose_rows(ends_j, xj, yj, zj, rj);
    const __m512d dx = _mm512_sub_pd(xj, xi), dy = _mm512_sub_pd(yj, yi);
    const __m512d dz = _mm512_sub_pd(zj, zi);
    // norm2 as dot(): (dx dx + dy dy) + dz dz; no fused multiply-adds (-ffp-contract=off).
    const __m512d d2 = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)),
                                     _mm512_mul_pd(dz, dz));
    const __m512d rsum = _mm512_add_pd(ri, rj);
    __mmask8 now =
        _mm512_mask_cmp_pd_mask(lanes, d2, _mm512_mul_pd(rsum, rsum), _CMP_NGE_UQ); // !(>=)
    std::uint64_t flags = 0;
    std::memcpy(&flags, c.touching.data() + k, left >= 8 ? 8 : left);
    const __m512i was_v = _mm512_cvtepu8_epi64(_mm_cvtsi64_si128(static_cast<long long>(flags)));
    const __mmask8 was = _mm512_mask_test_epi64_mask(lanes, was_v, was_v);
    if (holds_apart) now = static_cast<__mmask8>(now | was);
    const int count = __builtin_popcount(now);
    const auto first = static_cast<__mmask8>((1u << count) - 1u);
    _mm512_mask_storeu_pd(batch.dx + n, first, _mm512_maskz_compress_pd(now, dx));
    _mm512_mask_storeu_pd(batch.dy + n, first, _mm512_maskz_compress_pd(now, dy));
    _mm512_mask_storeu_pd(batch.dz + n, first, _mm512_maskz_compress_pd(now, dz));
    _mm512_mask_storeu_pd(batch.ri + n, first, _mm512_maskz_compress_pd(now, ri));
    _mm512_mask_storeu_pd(batch.rj + n, first, _mm512_maskz_compress_pd(now, rj));
    // The slots compressed as the values are: a loop over the touching lanes (0-8 of them)
    // mispredicted its exit about once per eight candidates.
    const __m512i ks = _mm512_add_epi32(_mm512_set1_epi32(static_cast<int>(k)), lane_index);
    _mm512_mask_storeu_epi32(slot + n, first, _mm512_maskz_compress_epi32(now, ks));
    n += static_cast<std::size_t>(count);
    for (unsigned m = was & ~static_cast<unsigned>(now) & 0xffu; m != 0; m &= m - 1)
      out.opened_slot[opened++] =
          static_cast<std::uint32_t>(k + static_cast<std::size_t>(__builtin_ctz(m)));
  }
  out.touching = n;
  out.opened = opened;
  return std::min(k, end);
}
} // namespace

[[gnu::target("avx512f")]] std::size_t
select_touching_by_eight(const ContactStore& c, const ParticleStore& p, const double* rows,
                         std::size_t begin, std::size_t end, bool holds_apart,
                         ScanPrefetches prefetches, PairBatch& batch, std::uint32_t* slot,
                         PairSelection& out) noexcept {
  return prefetches.particles != nullptr
             ? by_eight<true>(c, p, rows, begin, end, holds_apart, prefetches.states,
                              prefetches.particles, batch, slot, out)
             : by_eight<false>(c, p, rows, begin, end, holds_apart, prefetches.states, nullptr,
                               batch, slot, out);
}

std::size_t step_bytes(const ContactStore& c, const ParticleStore& p) noexcept {
  // A particle's x, v, omega, force and torque, its radius, mass and two kicks, its position at
  // the last build and its row of position and radius; a candidate's pair, flag and State.
  constexpr std::size_t kPerParticle = 6 * sizeof(Vec3) + 4 * sizeof(double) + 4 * sizeof(double);
  const std::size_t per_candidate = sizeof(PairIndex) + 1 + c.state.words() * sizeof(double);
  return p.size() * kPerParticle + c.size() * per_candidate;
}

namespace {
// A cache's size as sysconf reports it (`name`: _SC_LEVEL2_CACHE_SIZE, ...), or `otherwise`.
std::size_t reported_cache_bytes(int name, std::size_t otherwise) noexcept {
  const long reported = sysconf(name);
  return reported > 0 ? static_cast<std::size_t>(reported) : otherwise;
}
} // namespace

bool particle_sweep_pays(std::size_t bytes) noexcept {
  static const std::size_t l3_bytes =
      std::min(reported_cache_bytes(_SC_LEVEL3_CACHE_SIZE, std::size_t{8} << 20), kCoreL3Limit);
  return bytes > l3_bytes;
}

bool states_prefetch_pay(std::size_t bytes) noexcept {
  static const std::size_t l2_bytes =
      reported_cache_bytes(_SC_LEVEL2_CACHE_SIZE, std::size_t{1} << 20);
  return bytes > l2_bytes;
}

std::size_t select_touching(const ContactStore& c, const ParticleStore& p, const double* rows,
                            std::size_t begin, std::size_t end, bool holds_apart,
                            const PeriodicXY& periodic, ParticleSweep& sweep, PairBatch& batch,
                            std::uint32_t* slot, PairSelection& out) noexcept {
  if (!periodic.on() && avx512_available())
    return select_touching_by_eight(
        c, p, rows, begin, end, holds_apart,
        {particle_sweep_pays(step_bytes(c, p)) ? &sweep : nullptr,
         states_prefetch_pay(c.size() * c.state.words() * sizeof(double))},
        batch, slot, out);
  return select_touching_one_by_one(c, p, begin, end, holds_apart, periodic, batch, slot, out);
}

} // namespace tamp::engine
