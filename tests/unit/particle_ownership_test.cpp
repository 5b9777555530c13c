// The particles each thread owns (engine/particle_ownership.hpp): split where the threads' pair
// ranges start, in whole eights, the equal split where no split was made for these threads and
// particles, and the part of an increasing list that falls in a range.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "engine/particle_ownership.hpp"

namespace tamp::engine {
namespace {

struct Pair {
  std::uint32_t i, j;
};

// Pairs in increasing i: particle i has `per` pairs, for i = 0 .. n - 1.
std::vector<Pair> pairs_of(std::uint32_t n, std::uint32_t per) {
  std::vector<Pair> pairs;
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t k = 0; k < per; ++k) pairs.push_back({i, i + 1});
  return pairs;
}

TEST(ParticleOwnership, EachThreadOwnsFromTheFirstParticleOfItsPairsInWholeEights) {
  const auto pairs = pairs_of(100, 2); // 200 pairs, batches of 4: particle i starts batch i / 2
  ParticleOwnership owned;
  // Thread 1 starts at batch 21 (pair 84, particle 42: down to 40), thread 2 at batch 40 (pair
  // 160, particle 80), thread 3 has no pairs (it starts past the end).
  owned.split_like_pairs(pairs, {0, 21, 40, 50, 50}, 4, 100);
  EXPECT_EQ(owned.of(0, 4, 100).begin, 0u);
  EXPECT_EQ(owned.of(0, 4, 100).end, 40u);
  EXPECT_EQ(owned.of(1, 4, 100).begin, 40u);
  EXPECT_EQ(owned.of(1, 4, 100).end, 80u);
  EXPECT_EQ(owned.of(2, 4, 100).begin, 80u);
  EXPECT_EQ(owned.of(2, 4, 100).end, 100u);
  EXPECT_EQ(owned.of(3, 4, 100).begin, 100u); // nothing
  EXPECT_EQ(owned.of(3, 4, 100).end, 100u);
}

TEST(ParticleOwnership, WithoutASplitForTheseThreadsAndParticlesTheRangesAreEqualEights) {
  ParticleOwnership owned;
  const auto equal_halves = [&](std::size_t n) {
    return std::vector<std::size_t>{owned.of(0, 2, n).begin, owned.of(0, 2, n).end,
                                    owned.of(1, 2, n).begin, owned.of(1, 2, n).end};
  };
  EXPECT_EQ(equal_halves(100), (std::vector<std::size_t>{0, 48, 48, 100})); // 13 eights: 6 + 7
  owned.split_like_pairs(pairs_of(100, 2), {0, 21, 50}, 4, 100);
  EXPECT_EQ(equal_halves(100), (std::vector<std::size_t>{0, 40, 40, 100}));
  EXPECT_EQ(equal_halves(90), (std::vector<std::size_t>{0, 48, 48, 90})); // another n: equal
  EXPECT_EQ(owned.of(0, 3, 100).end, 32u); // another thread count: equal (13 eights: 4, 4, 5)
  owned.reset();
  EXPECT_EQ(equal_halves(100), (std::vector<std::size_t>{0, 48, 48, 100}));
}

TEST(ParticleOwnership, ThePartOfAListInARange) {
  const std::vector<std::uint32_t> list{2, 5, 8, 9, 15, 40};
  EXPECT_EQ(part_in(list, {0, 8}).begin, 0u);
  EXPECT_EQ(part_in(list, {0, 8}).end, 2u);
  EXPECT_EQ(part_in(list, {8, 40}).begin, 2u);
  EXPECT_EQ(part_in(list, {8, 40}).end, 5u);
  EXPECT_EQ(part_in(list, {40, 41}).begin, 5u);
  EXPECT_EQ(part_in(list, {40, 41}).end, 6u);
  EXPECT_EQ(part_in(list, {41, 100}).begin, 6u); // none
  EXPECT_EQ(part_in(list, {41, 100}).end, 6u);
}

} // namespace
} // namespace tamp::engine
