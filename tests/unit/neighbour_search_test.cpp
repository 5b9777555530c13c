// The linked-cell search finds exactly the pairs of the brute-force oracle.
#include <array>
#include <cmath>
#include <gtest/gtest.h>
#include <omp.h>
#include <tuple>

#include "core/rng.hpp"
#include "engine/neighbour_search.hpp"
#include "support/random_cloud.hpp"

namespace tamp_tests::unit_neighbour_search_test {

using namespace tamp;

namespace {

using test::Cloud;
using test::random_cloud;

// Seed 002's PSD 10 by number (a tenth of the mass in each of its ten classes, so 81 % of the
// spheres in the smallest), at about its die's number density: the larger levels hold fewer
// spheres than the smallest, and search it.
Cloud psd10_cloud(std::size_t n, std::uint64_t seed, double box) {
  const std::array<double, 10> d{303, 681, 840, 969, 1086, 1206, 1338, 1494, 1713, 2049}; // um
  std::array<double, 10> weight{};
  double total = 0.0;
  for (std::size_t k = 0; k < d.size(); ++k) total += weight[k] = 1.0 / (d[k] * d[k] * d[k]);
  Rng rng(seed);
  Cloud c;
  for (std::size_t i = 0; i < n; ++i) {
    double u = rng.uniform() * total;
    std::size_t k = 0;
    while (k + 1 < d.size() && u > weight[k]) u -= weight[k++];
    c.x.push_back({rng.uniform(0, box), rng.uniform(0, box), rng.uniform(0, box)});
    c.r.push_back(0.5e-6 * d[k]);
  }
  return c;
}

// The search on `threads` threads (the pairs of two levels found by one of them are merged in).
std::vector<engine::PairIndex> cells_on(int threads, const Cloud& c, double skin,
                                        const engine::PeriodicXY& periodic = {}) {
  const int before = omp_get_max_threads();
  omp_set_num_threads(threads);
  auto pairs = engine::find_pairs_cells(c.x, c.r, skin, periodic);
  omp_set_num_threads(before);
  return pairs;
}

} // namespace

TEST(NeighbourSearch, SizeLevelsEqualBruteForceWhereTheSmallSpheresAreMany) {
  for (const std::uint64_t seed : {1u, 2u}) {
    const Cloud c = psd10_cloud(2500, seed, 8e-3);
    const double skin = 3e-5;
    const auto brute = engine::find_pairs_brute_force(c.x, c.r, skin);
    ASSERT_GT(brute.size(), 1000u);
    EXPECT_EQ(cells_on(1, c, skin), brute) << "seed " << seed;
    EXPECT_EQ(cells_on(2, c, skin), brute) << "seed " << seed << ", 2 threads";
    EXPECT_EQ(cells_on(3, c, skin), brute) << "seed " << seed << ", 3 threads";
  }
}

TEST(NeighbourSearch, SizeLevelsEqualBruteForceAcrossPeriodicSides) {
  const double width = 6e-3;
  const engine::PeriodicXY periodic{0.0, 0.0, width, width};
  Cloud c = psd10_cloud(2000, 7, width);
  const double skin = 3e-5;
  const auto brute = engine::find_pairs_brute_force(c.x, c.r, skin, periodic);
  EXPECT_GT(brute.size(), engine::find_pairs_brute_force(c.x, c.r, skin).size());
  EXPECT_EQ(cells_on(1, c, skin, periodic), brute);
  EXPECT_EQ(cells_on(2, c, skin, periodic), brute);
}

TEST(NeighbourSearch, SizeRatioBeyondTheLastLevel) {
  // Radii over a factor 1,000 (the eight levels of a factor 2 end at 128): the last level takes
  // every larger sphere; uniform in log r, so that every level holds some.
  Rng rng(21);
  Cloud c;
  for (std::size_t i = 0; i < 1500; ++i) {
    c.x.push_back({rng.uniform(0, 0.05), rng.uniform(0, 0.05), rng.uniform(0, 0.05)});
    c.r.push_back(1e-5 * std::pow(1000.0, rng.uniform()));
  }
  const auto brute = engine::find_pairs_brute_force(c.x, c.r, 1e-6);
  ASSERT_GT(brute.size(), 500u);
  EXPECT_EQ(cells_on(1, c, 1e-6), brute);
  EXPECT_EQ(cells_on(2, c, 1e-6), brute);
}

TEST(NeighbourSearch, CellsEqualBruteForceOnPolydisperseSets) {
  for (const double ratio : {1.0, 3.0, 7.0}) {
    for (const std::uint64_t seed : {1u, 2u, 3u}) {
      const Cloud c = random_cloud(1500, ratio, seed, 4e-3);
      const double skin = 2e-5;
      const auto cells = engine::find_pairs_cells(c.x, c.r, skin);
      const auto brute = engine::find_pairs_brute_force(c.x, c.r, skin);
      ASSERT_FALSE(brute.empty());
      EXPECT_EQ(cells, brute) << "size ratio " << ratio << ", seed " << seed;
    }
  }
}

// The engine keeps one search for the whole run: its cells and lists from a larger, or denser,
// earlier bed must not leak into the next search.
TEST(NeighbourSearch, ASearchReusedOnOtherBedsFindsEachBedsOwnPairs) {
  engine::CellSearch search;
  std::vector<engine::PairIndex> out;
  const std::array<std::tuple<std::size_t, double, double>, 4> beds{
      {{1500, 3.0, 4e-3}, {300, 1.0, 2e-3}, {2000, 7.0, 3e-3}, {40, 2.0, 1e-3}}};
  std::uint64_t seed = 11;
  for (const auto& [n, ratio, box] : beds) {
    const Cloud c = random_cloud(n, ratio, seed++, box);
    search.find(c.x, c.r, 2e-5, {}, out);
    EXPECT_EQ(out, engine::find_pairs_brute_force(c.x, c.r, 2e-5)) << n << " particles";
  }
}

TEST(NeighbourSearch, AFarAwayParticleDoesNotBreakTheGrid) {
  Cloud c = random_cloud(500, 2.0, 9, 2e-3);
  c.x.push_back({10.0, -5.0, 3.0}); // an escaped particle, kilometres of cells away
  c.r.push_back(1e-4);
  EXPECT_EQ(engine::find_pairs_cells(c.x, c.r, 1e-5),
            engine::find_pairs_brute_force(c.x, c.r, 1e-5));
}

TEST(NeighbourSearch, PairsAreCanonicalAndSorted) {
  const Cloud c = random_cloud(800, 2.0, 4, 3e-3);
  const auto pairs = engine::find_pairs_cells(c.x, c.r, 1e-5);
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    EXPECT_LT(pairs[k].i, pairs[k].j);
    if (k > 0) {
      EXPECT_TRUE(pairs[k - 1] < pairs[k]);
    }
  }
}

TEST(NeighbourSearch, PeriodicCellsEqualBruteForceAcrossTheSides) {
  // Boxes of 2.5 to 20 largest diameters across: with fewer than three cells a side meets the
  // same neighbouring cell twice, which must not double a pair. Size ratio 7: cells half of
  // the largest reach, each particle searching as far as its own (down to a box of less than one
  // largest diameter, where a stencil meets a cell several times).
  for (const double ratio : {2.0, 7.0})
    for (const double width : {1e-3, 2e-3, 8e-3}) {
      const engine::PeriodicXY periodic{-0.5 * width, -0.5 * width, width, 0.75 * width};
      Cloud c = random_cloud(1200, ratio, 5, width);
      for (auto& x : c.x) {
        x = {x.x - 0.5 * width, 0.75 * x.y - 0.5 * width, x.z};
        x = periodic.wrapped(x);
      }
      const double skin = 2e-5;
      const auto cells = engine::find_pairs_cells(c.x, c.r, skin, periodic);
      const auto brute = engine::find_pairs_brute_force(c.x, c.r, skin, periodic);
      std::size_t across = 0;
      for (const auto& p : brute)
        across += std::abs(c.x[p.j].x - c.x[p.i].x) > 0.5 * width ||
                  std::abs(c.x[p.j].y - c.x[p.i].y) > 0.375 * width;
      EXPECT_GT(across, 0u) << width;
      EXPECT_EQ(cells, brute) << "size ratio " << ratio << ", box " << width;
      // Without the periodic sides, the pairs across them are gone (in a box wide enough that no
      // pair is within reach both directly and through an image).
      if (width > 4 * (2e-4 * ratio + skin)) {
        EXPECT_EQ(engine::find_pairs_brute_force(c.x, c.r, skin).size(), brute.size() - across);
      }
    }
}

TEST(NeighbourSearch, NearestImageAndWrapping) {
  const engine::PeriodicXY p{-1.0, -2.0, 2.0, 4.0};
  const Vec3 d = p.image({1.9, -3.9, 5.0});
  EXPECT_NEAR(d.x, -0.1, 1e-12);
  EXPECT_NEAR(d.y, 0.1, 1e-12);
  EXPECT_EQ(d.z, 5.0); // z is not periodic
  const Vec3 w = p.wrapped({1.5, 2.5, -7.0});
  EXPECT_NEAR(w.x, -0.5, 1e-12);
  EXPECT_NEAR(w.y, -1.5, 1e-12);
  EXPECT_EQ(w.z, -7.0);
}

} // namespace tamp_tests::unit_neighbour_search_test
