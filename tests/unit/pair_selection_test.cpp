// The scan of candidate pairs (engine/pair_selection.hpp): eight at a time selects the same pairs,
// with the same bits, as one at a time, for every block length, with touching flags, cohesion and
// NaN positions.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <gtest/gtest.h>
#include <limits>
#include <random>
#include <vector>

#include "engine/avx512.hpp"
#include "engine/pair_selection.hpp"
#include "engine/position_radius_rows.hpp"
#include "support/vector_state.hpp"

namespace tamp_tests::unit_pair_selection_test {

using namespace tamp;
using namespace tamp::engine;
using test::upper_vector_state_clean;

namespace {

struct Scene {
  ParticleStore p;
  ContactStore c;
  PositionRadiusRows rows; // of p, for the scan eight at a time
};

// 40 spheres of radii 0.5-1.5 in a 6 x 6 x 6 box (about half the candidates touch), every pair a
// candidate, a third of them touching at the "last evaluation"; sphere 7's position is NaN.
Scene scene(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Scene s;
  const std::size_t n = 40;
  for (std::size_t i = 0; i < n; ++i)
    s.p.add(static_cast<std::int64_t>(i), {6 * u(rng), 6 * u(rng), 6 * u(rng)}, 0.5 + u(rng),
            1000.0, 0);
  s.p.x[7].y = std::numeric_limits<double>::quiet_NaN();
  std::vector<PairIndex> pairs;
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t j = i + 1; j < n; ++j) pairs.push_back({i, j});
  s.c.rebuild(pairs, n);
  for (std::size_t k = 0; k < s.c.size(); ++k) s.c.touching[k] = u(rng) < 0.33 ? 1 : 0;
  s.rows.resize(n);
  s.rows.copy(s.p, 0, n);
  return s;
}

void expect_same(const PairSelection& a, const PairBatch& ba, const std::uint32_t* sa,
                 const PairSelection& b, const PairBatch& bb, const std::uint32_t* sb) {
  ASSERT_EQ(a.touching, b.touching);
  ASSERT_EQ(a.opened, b.opened);
  for (std::size_t q = 0; q < a.touching; ++q) {
    EXPECT_EQ(sa[q], sb[q]);
    for (const auto member : {&PairBatch::dx, &PairBatch::dy, &PairBatch::dz, &PairBatch::ri,
                              &PairBatch::rj}) // bit for bit, NaN included
      EXPECT_EQ(std::memcmp(&(ba.*member)[q], &(bb.*member)[q], sizeof(double)), 0) << q;
  }
  for (std::size_t o = 0; o < a.opened; ++o) EXPECT_EQ(a.opened_slot[o], b.opened_slot[o]);
}

} // namespace

TEST(PairSelection, EightAtATimeSelectsWhatOneAtATimeDoes) {
  if (!avx512_available()) GTEST_SKIP() << "no AVX-512 on this machine";
  const PeriodicXY none;
  std::size_t selected = 0, opened = 0, nan = 0;
  for (const unsigned seed : {1u, 2u, 3u}) {
    const Scene s = scene(seed);
    for (const bool holds_apart : {false, true})
      for (std::size_t begin = 0; begin + 64 <= s.c.size(); begin += 61) // every offset mod 8
        for (std::size_t length = 1; length <= PairBatch::kCapacity; ++length) {
          PairBatch ba, bb;
          std::uint32_t sa[PairBatch::kCapacity], sb[PairBatch::kCapacity];
          PairSelection a, b;
          select_touching_one_by_one(s.c, s.p, begin, begin + length, holds_apart, none, ba, sa, a);
          // (with each of the prefetches in every other block: they change nothing)
          ParticleSweep sweep = ParticleSweep::from(s.c.pairs[begin].i);
          const ScanPrefetches prefetches{begin % 2 == 0 ? &sweep : nullptr, begin % 4 < 2};
          select_touching_by_eight(s.c, s.p, s.rows.data(), begin, begin + length, holds_apart,
                                   prefetches, bb, sb, b);
          EXPECT_TRUE(upper_vector_state_clean());
          expect_same(a, ba, sa, b, bb, sb);
          selected += a.touching, opened += a.opened;
          for (std::size_t q = 0; q < a.touching; ++q) nan += std::isnan(ba.dy[q]) ? 1 : 0;
        }
  }
  // The cases were there: touching and open pairs, opened ones and NaN positions.
  EXPECT_GT(selected, 1000u);
  EXPECT_GT(opened, 100u);
  EXPECT_GT(nan, 10u);
}

TEST(PairSelection, ScansInPiecesAppendToOneBatch) {
  // The pair stage gathers the touching pairs of several scans into one batch (a sparse bed):
  // scans of 16 candidates in turn give the batch one scan of all of them gives, and each lists
  // the pairs it opened.
  const PeriodicXY none;
  const Scene s = scene(4);
  std::size_t appended = 0, opened_pairs = 0;
  for (const bool eight : {false, true}) {
    if (eight && !avx512_available()) continue;
    ParticleSweep sweep;
    auto scan = [&](std::size_t begin, std::size_t end, PairBatch& b, std::uint32_t* slot,
                    PairSelection& out) {
      if (eight)
        select_touching_by_eight(s.c, s.p, s.rows.data(), begin, end, false, {&sweep, true}, b,
                                 slot, out);
      else
        select_touching_one_by_one(s.c, s.p, begin, end, false, none, b, slot, out);
    };
    for (std::size_t begin = 0; begin + 64 <= s.c.size(); begin += 125) {
      PairBatch whole, pieces;
      std::uint32_t whole_slot[PairBatch::kCapacity], pieces_slot[PairBatch::kCapacity];
      PairSelection all, piecewise;
      scan(begin, begin + 64, whole, whole_slot, all);
      std::vector<std::uint32_t> opened;
      std::size_t after_first = 0;
      for (std::size_t from = begin; from < begin + 64; from += 16) {
        scan(from, from + 16, pieces, pieces_slot, piecewise);
        if (from == begin) after_first = piecewise.touching;
        opened.insert(opened.end(), piecewise.opened_slot,
                      piecewise.opened_slot + piecewise.opened);
      }
      appended += after_first > 0 && all.touching > after_first ? 1 : 0;
      opened_pairs += opened.size();
      piecewise.opened = opened.size();
      std::copy(opened.begin(), opened.end(), piecewise.opened_slot);
      expect_same(all, whole, whole_slot, piecewise, pieces, pieces_slot);
    }
  }
  // The cases were there: batches whose later pieces appended to the first's, opened pairs.
  EXPECT_GT(appended, 3u);
  EXPECT_GT(opened_pairs, 0u);
}

TEST(PairSelection, AScanFillsTheBatchAndStopsWhereItIsFull) {
  // The pair stage scans all of a thread's candidates, a batch at a time: each scan goes on,
  // eight at a time, until the batch or the opened list might not hold eight more, and says
  // where it stopped. Scans from there on take every candidate once, in order: the touching
  // slots and the opened ones, concatenated, are those of the candidates taken one by one.
  const PeriodicXY none;
  for (const bool eight : {false, true}) {
    if (eight && !avx512_available()) continue;
    for (const unsigned seed : {5u, 6u}) {
      const Scene s = scene(seed);
      auto scan = [&](std::size_t begin, std::size_t end, PairBatch& b, std::uint32_t* slot,
                      PairSelection& out) {
        return eight ? select_touching_by_eight(s.c, s.p, s.rows.data(), begin, end, false, {}, b,
                                                slot, out)
                     : select_touching_one_by_one(s.c, s.p, begin, end, false, none, b, slot, out);
      };
      std::vector<std::uint32_t> touching_one_by_one, opened_one_by_one;
      for (std::size_t k = 0; k < s.c.size(); ++k) {
        PairBatch b;
        std::uint32_t slot[PairBatch::kCapacity];
        PairSelection out;
        EXPECT_EQ(scan(k, k + 1, b, slot, out), k + 1);
        if (out.touching == 1) touching_one_by_one.push_back(slot[0]);
        if (out.opened == 1) opened_one_by_one.push_back(out.opened_slot[0]);
      }
      std::vector<std::uint32_t> touching, opened;
      std::size_t scans = 0, full = 0;
      for (std::size_t next = 0; next < s.c.size(); ++scans) {
        PairBatch b;
        std::uint32_t slot[PairBatch::kCapacity];
        PairSelection out;
        const std::size_t stop = scan(next, s.c.size(), b, slot, out);
        ASSERT_GT(stop, next);
        ASSERT_LE(stop, s.c.size());
        // Every eight from the scan's start, while there was room for eight more.
        EXPECT_TRUE(stop == s.c.size() || (stop - next) % 8 == 0);
        if (stop < s.c.size()) {
          EXPECT_FALSE(has_room_for_eight(out.touching, out.opened));
          ++full;
        }
        touching.insert(touching.end(), slot, slot + out.touching);
        opened.insert(opened.end(), out.opened_slot, out.opened_slot + out.opened);
        next = stop;
      }
      EXPECT_EQ(touching, touching_one_by_one);
      EXPECT_EQ(opened, opened_one_by_one);
      // The case was there: scans that filled their batch (780 candidates, a quarter touching).
      EXPECT_GE(full, 2u);
      EXPECT_EQ(full + 1, scans);
    }
  }
}

TEST(PairSelection, ACohesivePairHeldApartStaysSelected) {
  Scene s = scene(4);
  // A pair far apart that touched at the last evaluation: open, unless the law holds it.
  std::size_t k = 0;
  while (!(norm2(s.p.x[s.c.pairs[k].j] - s.p.x[s.c.pairs[k].i]) > 16.0)) ++k;
  s.c.touching[k] = 1;
  const PeriodicXY none;
  for (const bool eight : {false, true}) {
    if (eight && !avx512_available()) continue;
    for (const bool holds_apart : {false, true}) {
      PairBatch b;
      std::uint32_t slot[PairBatch::kCapacity];
      PairSelection out;
      if (eight)
        select_touching_by_eight(s.c, s.p, s.rows.data(), k, k + 1, holds_apart, {}, b, slot, out);
      else
        select_touching_one_by_one(s.c, s.p, k, k + 1, holds_apart, none, b, slot, out);
      EXPECT_EQ(out.touching, holds_apart ? 1u : 0u);
      EXPECT_EQ(out.opened, holds_apart ? 0u : 1u);
    }
  }
}

TEST(PairSelection, SweepsTheParticlesOfTheNextBatchAhead) {
  if (!avx512_available()) GTEST_SKIP() << "no AVX-512 on this machine";
  // A chain of 1,000 spheres 0.9 apart, each a candidate with the next and the one three on (the
  // first touches, the second does not): a thread's scans, a batch at a time from candidate 0,
  // with a sweep. After each scan the sweep has gone as far as the farthest second end of the
  // candidates a batch ahead of every eight it took, and 64 particles on: so past the second end
  // of every candidate of the next batch. It stops at the last whole eight.
  Scene s;
  const std::size_t n = 1000;
  for (std::size_t i = 0; i < n; ++i)
    s.p.add(static_cast<std::int64_t>(i), {0.9 * static_cast<double>(i), 0.0, 0.0}, 0.5, 1000.0, 0);
  std::vector<PairIndex> pairs;
  for (std::uint32_t i = 0; i < n; ++i)
    for (const std::uint32_t j : {i + 1, i + 3})
      if (j < n) pairs.push_back({i, j});
  s.c.rebuild(pairs, n);
  s.rows.resize(n);
  s.rows.copy(s.p, 0, n);
  const std::size_t size = s.c.size(), last_eight = n / 8 * 8;
  ParticleSweep sweep = ParticleSweep::from(s.c.pairs[0].i);
  std::size_t want = 0, scans = 0, ahead_checked = 0;
  for (std::size_t next = 0; next < size; ++scans) {
    PairBatch b;
    std::uint32_t slot[PairBatch::kCapacity];
    PairSelection out;
    const std::size_t stop = select_touching_by_eight(s.c, s.p, s.rows.data(), next, size, false,
                                                      {&sweep, false}, b, slot, out);
    for (std::size_t k = next; k < stop; k += 8)
      if (k + PairBatch::kCapacity < size)
        want = std::max<std::size_t>(want, s.c.pairs[k + PairBatch::kCapacity].j + 64);
    EXPECT_EQ(sweep.reach, std::min(want, last_eight)) << stop;
    EXPECT_EQ(sweep.next, (sweep.reach + 7) / 8 * 8) << stop; // (whole eights)
    for (std::size_t k = stop; k < std::min(size, stop + PairBatch::kCapacity); ++k)
      if (sweep.next < last_eight) {
        EXPECT_LT(s.c.pairs[k].j, sweep.next) << k;
        ++ahead_checked;
      }
    next = stop;
  }
  EXPECT_GT(scans, 10u);             // the case was there: many batches,
  EXPECT_GT(ahead_checked, 500u);    // each with a batch ahead,
  EXPECT_EQ(sweep.next, last_eight); // and the sweep at the end
}

TEST(PairSelection, SweepsOnlyABedBeyondTheL3Cache) {
  // A thousand bytes fit any L3 cache of this century, 10 GB none; one core reaches at most
  // kCoreL3Limit of a socket's L3.
  EXPECT_FALSE(particle_sweep_pays(1000));
  EXPECT_TRUE(particle_sweep_pays(std::size_t{10} << 30));
  EXPECT_TRUE(particle_sweep_pays(kCoreL3Limit + 1));
  EXPECT_FALSE(particle_sweep_pays(0));
}

TEST(PairSelection, CountsTheBytesOfAStep) {
  // 208 bytes a particle; a candidate's pair (8), flag (1) and State (8 a word).
  const Scene s = scene(1);
  EXPECT_EQ(step_bytes(s.c, s.p), 40 * 208 + s.c.size() * (8 + 1 + 8 * s.c.state.words()));
}

TEST(PairSelection, PrefetchesTheStatesOnlyBeyondTheL2Cache) {
  // No core's L2 cache holds 1 GB of States; every one holds 10 kB.
  EXPECT_FALSE(states_prefetch_pay(10'000));
  EXPECT_TRUE(states_prefetch_pay(std::size_t{1} << 30));
  EXPECT_FALSE(states_prefetch_pay(0));
}

} // namespace tamp_tests::unit_pair_selection_test
