// The search through an outer list finds exactly the pairs of the brute-force oracle, call after
// call, whether it filters its outer list (with or without movers) or searches the cells again.
#include <cmath>
#include <gtest/gtest.h>

#include "core/rng.hpp"
#include "engine/two_skin_search.hpp"
#include "support/random_cloud.hpp"

namespace tamp_tests::unit_two_skin_search_test {

using namespace tamp;
using engine::TwoSkinSearch;

namespace {

using test::Cloud;
using test::random_cloud;

Vec3 random_step(Rng& rng, double length) {
  const Vec3 d{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
  return (length / std::max(norm(d), 1e-12)) * d;
}

constexpr double kSkin = 2e-5;

} // namespace

// Small moves of every particle, and a few rattlers moving far: the outer list is filtered, the
// rattlers' pairs found directly, and every list is the oracle's.
TEST(TwoSkinSearch, FilteredListsWithMoversEqualBruteForce) {
  for (const double ratio : {1.0, 7.0}) {
    Cloud c = random_cloud(1500, ratio, 3, 4e-3);
    Rng rng(17);
    TwoSkinSearch search;
    std::vector<engine::PairIndex> out;
    std::size_t checked = 0;
    for (int call = 0; call < 40; ++call) {
      search.find(c.x, c.r, kSkin, {}, out);
      ASSERT_EQ(out, engine::find_pairs_brute_force(c.x, c.r, kSkin))
          << "size ratio " << ratio << ", call " << call;
      checked += out.size();
      // Everyone a little (the lists' own test would rebuild at about this pace), and three
      // rattlers half a skin at every call: soon beyond the outer list's reach.
      for (auto& x : c.x) x += random_step(rng, 0.05 * kSkin);
      for (const std::size_t i : {7u, 700u, 1499u}) c.x[i] += random_step(rng, 0.5 * kSkin);
    }
    EXPECT_GT(checked, 40u * 500u);
    EXPECT_GT(search.filters(), 20u) << "the outer list is used";
    EXPECT_LT(search.searches(), 10u);
  }
}

// A rattler that crosses most of the bed: its pairs at every call come from the direct test,
// including those with partners it never met at the outer search.
TEST(TwoSkinSearch, ARattlerFarFromItsOuterPlaceFindsItsNewNeighbours) {
  Cloud c = random_cloud(800, 3.0, 5, 3e-3);
  TwoSkinSearch search;
  std::vector<engine::PairIndex> out;
  search.find(c.x, c.r, kSkin, {}, out);
  for (int call = 0; call < 30; ++call) {
    c.x[123] = {1e-4 * call, 1.5e-3, 1.5e-3};
    c.x[124] = {3e-3 - 1e-4 * call, 1.5e-3, 1.6e-3}; // two movers that meet each other
    search.find(c.x, c.r, kSkin, {}, out);
    ASSERT_EQ(out, engine::find_pairs_brute_force(c.x, c.r, kSkin)) << "call " << call;
  }
  EXPECT_EQ(search.searches(), 1u);
  EXPECT_EQ(search.filters(), 30u);
}

// Two particles just beyond the outer list's reach, closing the gap from both sides: each moved
// more than half the skins' difference, so they are movers and their pair is found directly
// (a bound of a whole difference each would take them for listed).
TEST(TwoSkinSearch, TwoParticlesClosingAGapBeyondTheOuterSkinFromBothSides) {
  const double outer = TwoSkinSearch::kOuterSkins * kSkin, r = 1e-4;
  Cloud c;
  c.x = {{0.0, 0.0, 0.0}, {2.0 * r + 1.02 * outer, 0.0, 0.0}, {0.0, 5e-3, 0.0}};
  c.r = {r, r, r};
  TwoSkinSearch search;
  std::vector<engine::PairIndex> out;
  search.find(c.x, c.r, kSkin, {}, out);
  EXPECT_TRUE(out.empty());
  const double move = 0.6 * (outer - kSkin); // gap 1.02 outer - 1.2 (outer - skin) < skin
  c.x[0].x += move;
  c.x[1].x -= move;
  search.find(c.x, c.r, kSkin, {}, out);
  EXPECT_EQ(search.filters(), 1u);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out, engine::find_pairs_brute_force(c.x, c.r, kSkin));
}

// Many movers, other radii, another count, another skin: the cells are searched again.
TEST(TwoSkinSearch, ItSearchesTheCellsWhenTheOuterListMayNotHold) {
  Cloud c = random_cloud(1000, 2.0, 8, 3e-3);
  Rng rng(4);
  TwoSkinSearch search;
  std::vector<engine::PairIndex> out;
  const auto expect_oracle = [&](const char* what, double skin) {
    search.find(c.x, c.r, skin, {}, out);
    EXPECT_EQ(out, engine::find_pairs_brute_force(c.x, c.r, skin)) << what;
  };
  expect_oracle("first", kSkin);
  for (std::size_t i = 0; i < 2 * TwoSkinSearch::kMaxMovers; ++i)
    c.x[i] += random_step(rng, 2.0 * kSkin);
  expect_oracle("many movers", kSkin);
  EXPECT_EQ(search.searches(), 2u);
  c.r[500] *= 1.5;
  expect_oracle("a radius grown", kSkin);
  EXPECT_EQ(search.searches(), 3u);
  c.x.pop_back();
  c.r.pop_back();
  expect_oracle("a particle removed", kSkin);
  EXPECT_EQ(search.searches(), 4u);
  expect_oracle("a larger skin", 2.0 * kSkin);
  EXPECT_EQ(search.searches(), 5u);
  // Two particles swapped (a re-ordering with the same radii): each moved, as the list sees it.
  std::swap(c.x[10], c.x[900]);
  expect_oracle("two particles swapped", 2.0 * kSkin);
  EXPECT_EQ(search.filters(), 1u);
  // The same positions in a periodic box: pairs across its sides that the open box has not.
  const engine::PeriodicXY box{0.0, 0.0, 3e-3, 3e-3};
  search.find(c.x, c.r, 2.0 * kSkin, box, out);
  EXPECT_EQ(out, engine::find_pairs_brute_force(c.x, c.r, 2.0 * kSkin, box)) << "a periodic box";
  EXPECT_EQ(search.searches(), 6u);
}

// In a periodic box, particles crossing the sides are wrapped: they are movers (they moved by a
// period), tested through the nearest image.
TEST(TwoSkinSearch, PeriodicCrossingsEqualBruteForce) {
  const double width = 2e-3;
  const engine::PeriodicXY periodic{0.0, 0.0, width, width};
  Cloud c = random_cloud(1200, 3.0, 6, width);
  Rng rng(9);
  TwoSkinSearch search;
  std::vector<engine::PairIndex> out;
  std::size_t across = 0;
  for (int call = 0; call < 30; ++call) {
    search.find(c.x, c.r, kSkin, periodic, out);
    ASSERT_EQ(out, engine::find_pairs_brute_force(c.x, c.r, kSkin, periodic)) << "call " << call;
    for (const auto& p : out) across += std::abs(c.x[p.j].x - c.x[p.i].x) > 0.5 * width;
    for (auto& x : c.x) x = periodic.wrapped(x + Vec3{0.04 * kSkin, 0.0, 0.0});
    for (auto& x : c.x) x += random_step(rng, 0.02 * kSkin);
  }
  EXPECT_GT(across, 0u);
  EXPECT_GT(search.filters(), 10u);
}

} // namespace tamp_tests::unit_two_skin_search_test
