// core/arc_cosine.hpp against libm's acos: within 2 ulp on [0, 1], exact at the ends, continuous
// across its seam at 1/2, and never increasing (the tabulated law's unloading force must be).
#include <cmath>
#include <gtest/gtest.h>

#include "core/arc_cosine.hpp"
#include "core/rng.hpp"

namespace tamp_tests::unit_arc_cosine_test {

using namespace tamp;

namespace {

// |a - b| in units of b's last place.
double ulps(double a, double b) {
  return std::abs(a - b) / (std::nextafter(std::abs(b), INFINITY) - std::abs(b));
}

} // namespace

TEST(ArcCosine, IsWithinTwoUlpOfLibmOnTheUnitInterval) {
  Rng rng(5);
  double worst = 0.0;
  for (int n = 0; n < 200000; ++n) {
    const double r = rng.uniform();
    worst = std::max(worst, ulps(arc_cosine(r), std::acos(r)));
  }
  // near both ends and the seam
  for (int k = 1; k < 60; ++k)
    for (const double r : {std::ldexp(1.0, -k), 1.0 - std::ldexp(1.0, -k),
                           0.5 + std::ldexp(1.0, -k - 1), 0.5 - std::ldexp(1.0, -k - 1)})
      worst = std::max(worst, ulps(arc_cosine(r), std::acos(r)));
  EXPECT_LE(worst, 2.0);
}

TEST(ArcCosine, IsExactAtTheEndsAndNeverIncreases) {
  EXPECT_EQ(arc_cosine(0.0), std::acos(0.0));
  EXPECT_EQ(arc_cosine(1.0), 0.0);
  EXPECT_LE(std::abs(arc_cosine(0.5) - std::acos(0.5)), 2.3e-16); // pi/3, within 1 ulp
  double last = arc_cosine(0.0);
  for (int n = 1; n <= 1 << 20; ++n) {
    const double r = n / static_cast<double>(1 << 20);
    const double a = arc_cosine(r);
    ASSERT_LE(a, last) << "at r = " << r;
    last = a;
  }
  // the doubles on both sides of the seam
  EXPECT_LE(arc_cosine(std::nextafter(0.5, 1.0)), arc_cosine(0.5));
  EXPECT_GE(arc_cosine(std::nextafter(0.5, 0.0)), arc_cosine(0.5));
}

} // namespace tamp_tests::unit_arc_cosine_test
