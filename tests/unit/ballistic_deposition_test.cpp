// Ballistic deposition: no overlaps, nothing outside the die, every sphere at rest on its
// supports, the packing fraction of a random ballistic packing, reproducible from the seed.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>

#include "core/rng.hpp"
#include "powder/ballistic_deposition.hpp"

namespace tamp_tests::unit_ballistic_deposition_test {

using namespace tamp;

namespace {

struct Checked {
  double worst_gap = 1.0; // smallest sphere-sphere, wall or floor gap over the smaller radius
  double bulk_fraction = 0.0;
};

Checked check(const powder::DepositionRegion& region, const std::vector<double>& d,
              const powder::Deposit& out) {
  Checked c;
  const auto& x = out.centres;
  double top = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double ri = 0.5 * d[i];
    c.worst_gap = std::min(c.worst_gap, (x[i].z - ri - region.floor_z) / ri);
    c.worst_gap = std::min(c.worst_gap, (region.radius - ri - std::hypot(x[i].x, x[i].y)) / ri);
    for (std::size_t j = 0; j < i; ++j) {
      const double rj = 0.5 * d[j];
      c.worst_gap = std::min(c.worst_gap, (norm(x[i] - x[j]) - ri - rj) / std::min(ri, rj));
    }
    top = std::max(top, x[i].z);
  }
  // Solid fraction of the bulk: the cylinder 2 d_max in from the wall, the floor and the top,
  // counting the volume of each sphere whose centre lies inside (a smooth estimate for many).
  const double d_max = *std::max_element(d.begin(), d.end());
  const double rho = region.radius - 2 * d_max, z0 = region.floor_z + 2 * d_max,
               z1 = top - 3 * d_max;
  double solid = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (std::hypot(x[i].x, x[i].y) < rho && x[i].z > z0 && x[i].z < z1)
      solid += M_PI / 6.0 * d[i] * d[i] * d[i];
  c.bulk_fraction = solid / (M_PI * rho * rho * (z1 - z0));
  return c;
}

} // namespace

TEST(BallisticDeposition, EqualSpheresPackWithoutOverlapAtTheBallisticDensity) {
  const powder::DepositionRegion region{4e-3, 0.0};
  const std::vector<double> d(3000, 0.5e-3);
  Rng rng(7);
  const auto out = powder::deposit_ballistic(region, d, rng);
  ASSERT_EQ(out.centres.size(), d.size());
  EXPECT_EQ(out.unsettled, 0u);
  const Checked c = check(region, d, out);
  std::printf("equal: bulk %.4f unsettled %zu\n", c.bulk_fraction, out.unsettled);
  EXPECT_GE(c.worst_gap, -1e-9);
  // Random ballistic deposition of equal frictionless spheres packs at about 0.58 (Visscher and
  // Bolsterli 1972), looser than random close packing (0.64), denser than loose packing (0.55).
  EXPECT_GT(c.bulk_fraction, 0.55);
  EXPECT_LT(c.bulk_fraction, 0.61);
  // The first sphere falls on the floor.
  EXPECT_NEAR(out.centres[0].z, 0.25e-3, 1e-15);

  Rng again(7);
  const auto repeat = powder::deposit_ballistic(region, d, again);
  for (std::size_t i = 0; i < d.size(); ++i) ASSERT_EQ(repeat.centres[i], out.centres[i]);
}

TEST(BallisticDeposition, MixedSizesDoNotOverlap) {
  const powder::DepositionRegion region{3e-3, 1e-3};
  std::vector<double> d;
  Rng pick(3);
  for (int i = 0; i < 1500; ++i) d.push_back(pick.uniform() < 0.3 ? 0.6e-3 : 0.2e-3);
  Rng rng(11);
  const auto out = powder::deposit_ballistic(region, d, rng);
  // A few small spheres wedge between a big one and the die wall, where the two contact normals
  // are nearly parallel and the roll is ill-posed: they stay clear of everything (and the fill
  // warns).
  EXPECT_LE(out.unsettled, d.size() / 100);
  const Checked c = check(region, d, out);
  std::printf("mixed: bulk %.4f unsettled %zu\n", c.bulk_fraction, out.unsettled);
  EXPECT_GE(c.worst_gap, -1e-9);
  // Small spheres fill the gaps between big ones: denser than equal spheres.
  EXPECT_GT(c.bulk_fraction, 0.55);
}

} // namespace tamp_tests::unit_ballistic_deposition_test
