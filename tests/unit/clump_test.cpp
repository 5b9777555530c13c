// A clump's shape: the volume and principal moments of the union of its spheres against the
// closed forms (touching spheres by the parallel-axis theorem, overlapping ones by the lens), and
// the quaternion algebra the bodies move with.
#include <cmath>
#include <gtest/gtest.h>

#include "engine/rigid_bodies.hpp"
#include "powder/clump.hpp"

namespace tamp_tests::unit_clump_test {

using namespace tamp;

namespace {

constexpr double kPi = 3.14159265358979323846;

double ball(double d) {
  return kPi / 6.0 * d * d * d;
}

} // namespace

TEST(ClumpShape, TouchingPairHasTheParallelAxisMoments) {
  const auto s = powder::clump_shape({{{-0.25, 0.0, 0.0}, 0.5}, {{0.25, 0.0, 0.0}, 0.5}});
  const double v1 = ball(0.5), r = 0.25;
  EXPECT_NEAR(s.volume / (2 * v1), 1.0, 2e-3);
  const double axial = 2 * 0.4 * v1 * r * r;
  const double across = 2 * (0.4 * v1 * r * r + v1 * 0.25 * 0.25);
  EXPECT_NEAR(s.inertia.x / axial, 1.0, 5e-3); // the smallest moment: about the pair's axis
  EXPECT_NEAR(s.inertia.y / across, 1.0, 5e-3);
  EXPECT_NEAR(s.inertia.z / across, 1.0, 5e-3);
  // The members sit on the first principal axis, symmetric about the centroid.
  EXPECT_NEAR(std::abs(s.offsets[0].x), 0.25, 1e-3);
  EXPECT_NEAR(s.offsets[0].x, -s.offsets[1].x, 1e-9);
  EXPECT_NEAR(std::hypot(s.offsets[0].y, s.offsets[0].z), 0.0, 1e-3);
  EXPECT_NEAR(s.bounding_radius, 0.5, 1e-3);
  EXPECT_DOUBLE_EQ(s.shares[0], 0.5);
}

TEST(ClumpShape, OverlapIsCountedOnce) {
  // Two spheres of radius 0.25 with centres 0.4 apart share a lens of pi (4r + s)(2r - s)^2 / 12.
  const auto s = powder::clump_shape({{{-0.2, 0.0, 0.0}, 0.5}, {{0.2, 0.0, 0.0}, 0.5}});
  const double r = 0.25, sep = 0.4;
  const double lens = kPi * (4 * r + sep) * (2 * r - sep) * (2 * r - sep) / 12.0;
  EXPECT_NEAR(s.volume / (2 * ball(0.5) - lens), 1.0, 2e-3);
  EXPECT_NEAR(s.volume_factor(), s.volume / ball(1.0), 1e-12);
  // An unequal pair: the centroid lies towards the bigger sphere.
  const auto u = powder::clump_shape({{{0.0, 0.0, 0.0}, 0.6}, {{0.0, 0.0, 0.45}, 0.3}});
  const double big = ball(0.6), small = ball(0.3);
  // Touching (0.45 = 0.3 + 0.15): the centroid is 0.45 small / (big + small) from the big centre.
  const double expect = 0.45 * small / (big + small);
  EXPECT_NEAR(norm(u.offsets[0]), expect, 3e-3);
}

TEST(ClumpShape, SymmetricEigenFindsAxesAndMoments) {
  // A rotated diagonal matrix diag(1, 2, 3).
  const double c = std::cos(0.3), s = std::sin(0.3);
  const double r[3][3] = {{c, -s, 0}, {s, c, 0}, {0, 0, 1}}, d[3] = {1, 2, 3};
  std::array<std::array<double, 3>, 3> a{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        a[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] += r[i][k] * d[k] * r[j][k];
  std::array<double, 3> values{};
  std::array<Vec3, 3> vectors{};
  powder::symmetric_eigen(a, values, vectors);
  EXPECT_NEAR(values[0], 1.0, 1e-12);
  EXPECT_NEAR(values[1], 2.0, 1e-12);
  EXPECT_NEAR(values[2], 3.0, 1e-12);
  EXPECT_NEAR(std::abs(vectors[0].x), c, 1e-12);
  EXPECT_NEAR(std::abs(vectors[0].y), s, 1e-12);
}

TEST(Quaternion, RotatesAndComposes) {
  const auto quarter = engine::rotation({0.0, 0.0, 1.0}, kPi / 2); // 90 degrees about z
  const Vec3 x = engine::rotate(quarter, {1.0, 0.0, 0.0});
  EXPECT_NEAR(x.x, 0.0, 1e-15);
  EXPECT_NEAR(x.y, 1.0, 1e-15);
  const Vec3 back = engine::rotate_back(quarter, x);
  EXPECT_NEAR(back.x, 1.0, 1e-15);
  const auto half = quarter * quarter; // 180 degrees
  const Vec3 y = engine::rotate(half, {1.0, 0.0, 0.0});
  EXPECT_NEAR(y.x, -1.0, 1e-15);
  EXPECT_NEAR(y.y, 0.0, 1e-15);
}

} // namespace tamp_tests::unit_clump_test
