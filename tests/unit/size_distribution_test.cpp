// Size distributions: number <-> mass bases, lognormal classes, cumulative curves, integer counts
// (exact total for a count, each class within one particle's mass for a mass).
#include <cmath>
#include <gtest/gtest.h>

#include "powder/size_distribution.hpp"

namespace tamp_tests::unit_size_distribution_test {

using namespace tamp;
using powder::Basis;

namespace {
// Seed 002 (Table 1): ten measured size classes [um], diameters scaled x3 in its DEM.
const std::vector<double> kSeed002 = {101e-6, 227e-6, 280e-6, 323e-6, 362e-6,
                                      402e-6, 446e-6, 498e-6, 571e-6, 683e-6};
double ball(double d) {
  return M_PI / 6.0 * d * d * d;
}
} // namespace

TEST(SizeDistribution, NumberAndMassBasesConvert) {
  const std::vector<double> d = {1e-3, 2e-3};
  const auto by_number = powder::classes_from_fractions(d, {0.5, 0.5}, Basis::number);
  EXPECT_NEAR(by_number[0].mass_fraction, 1.0 / 9.0, 1e-15); // d^3: 1 and 8
  EXPECT_NEAR(by_number[1].mass_fraction, 8.0 / 9.0, 1e-15);
  const auto by_mass = powder::classes_from_fractions(d, {1.0 / 9.0, 8.0 / 9.0}, Basis::mass);
  EXPECT_NEAR(by_mass[0].number_fraction, 0.5, 1e-15);
  EXPECT_NEAR(by_mass[1].number_fraction, 0.5, 1e-15);
}

TEST(SizeDistribution, CountsSumExactlyToTheTotal) {
  std::vector<double> f(10, 0.1);
  auto c = powder::classes_from_fractions(kSeed002, f, Basis::mass);
  powder::assign_counts(c, 26632); // seed 002's PSD 10 count
  EXPECT_EQ(powder::total_count(c), 26632);
  for (const auto& k : c)
    EXPECT_LE(std::abs(static_cast<double>(k.count) - k.number_fraction * 26632.0), 1.0);
}

TEST(SizeDistribution, MassPerClassIsWithinOneParticle) {
  std::vector<double> f(10, 0.1);
  auto c = powder::classes_from_fractions(kSeed002, f, Basis::mass);
  const double rho = 1300.0, total = 1.23e-3; // seed 002: 1.23 g, 1300 kg/m^3
  for (auto& k : c) k.density = rho;
  powder::assign_counts_by_mass(c, total);
  for (const auto& k : c) {
    const double m = rho * ball(k.diameter);
    EXPECT_LE(std::abs(static_cast<double>(k.count) * m - 0.1 * total), m) << k.diameter;
  }
  EXPECT_NEAR(rho * powder::total_volume(c), total, 10.0 * rho * ball(kSeed002.back()));
}

TEST(SizeDistribution, LognormalClassesHoldTheMedian) {
  const auto c = powder::lognormal_classes(400e-6, 1.4, Basis::mass, 20, 3.0);
  double sum = 0.0, below = 0.0;
  for (const auto& k : c) {
    sum += k.mass_fraction;
    if (k.diameter < 400e-6) below += k.mass_fraction;
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_NEAR(below, 0.5, 1e-12); // symmetric in ln d about the median, 20 classes
  EXPECT_NEAR(c.front().diameter * c.back().diameter, 400e-6 * 400e-6, 1e-18);
  // The number basis puts more weight on the small classes.
  EXPECT_GT(c.front().number_fraction, c.front().mass_fraction);
}

TEST(SizeDistribution, CumulativeCurveGivesOneClassPerInterval) {
  const auto c = powder::classes_from_cumulative({100e-6, 200e-6, 400e-6, 800e-6},
                                                 {0.0, 0.25, 0.25, 1.0}, Basis::mass);
  ASSERT_EQ(c.size(), 2u); // the empty interval is dropped
  EXPECT_NEAR(c[0].diameter, std::sqrt(100e-6 * 200e-6), 1e-18);
  EXPECT_DOUBLE_EQ(c[0].mass_fraction, 0.25);
  EXPECT_DOUBLE_EQ(c[1].mass_fraction, 0.75);
}

TEST(SizeDistribution, DiametersAreLargestFirst) {
  auto c = powder::classes_from_fractions({1e-3, 2e-3}, {0.5, 0.5}, Basis::number);
  powder::assign_counts(c, 5);
  const auto d = powder::particle_list(c);
  ASSERT_EQ(d.size(), 5u);
  EXPECT_EQ(d.front().diameter, 2e-3);
  EXPECT_EQ(d.back().diameter, 1e-3);
}

TEST(SizeDistribution, MixtureByMassFraction) {
  // Seed 000's composite cathode, scaled: 70 wt% active material (dense, large) and 30 wt% solid
  // electrolyte (light, small).
  powder::Component am{powder::classes_from_fractions({12e-6}, {1.0}, Basis::number), 0.7, 0,
                       4700.0};
  powder::Component se{powder::classes_from_fractions({3e-6, 5e-6}, {0.5, 0.5}, Basis::mass), 0.3,
                       1, 1900.0};
  auto c = powder::mix({am, se});
  ASSERT_EQ(c.size(), 3u);
  EXPECT_DOUBLE_EQ(c[0].mass_fraction, 0.7);
  EXPECT_DOUBLE_EQ(c[1].mass_fraction, 0.15);
  EXPECT_EQ(c[1].material, 1);
  double q0 = 0.0;
  for (const auto& k : c) q0 += k.number_fraction;
  EXPECT_NEAR(q0, 1.0, 1e-12);
  // Number per mass share: q0 ~ q3 / (rho d^3).
  EXPECT_NEAR(c[1].number_fraction / c[0].number_fraction,
              (0.15 / (1900.0 * 27.0)) / (0.7 / (4700.0 * 1728.0)), 1e-9);
  const double total = 2e-9; // 2 ug
  powder::assign_counts_by_mass(c, total);
  for (const auto& k : c) {
    const double m = k.density * ball(k.diameter);
    EXPECT_LE(std::abs(static_cast<double>(k.count) * m - k.mass_fraction * total), 0.5 * m);
  }
  EXPECT_NEAR(powder::total_mass(c), total, 0.01 * total);
  // Largest first; the small classes keep their material.
  const auto list = powder::particle_list(c);
  EXPECT_EQ(list.front().material, 0);
  EXPECT_EQ(list.back().material, 1);
  EXPECT_EQ(list.back().density, 1900.0);
}

} // namespace tamp_tests::unit_size_distribution_test
