// The compaction equations recover the parameters of curves made from them, fit only the asked
// pressure range, and say why they cannot fit.
#include <cmath>
#include <gtest/gtest.h>

#include "analysis/compaction_fits.hpp"

namespace tamp_tests::unit_compaction_fits_test {

using namespace tamp;

TEST(CompactionFits, HeckelRecoversTheSlopeAboveTheRearrangement) {
  // ln(1/(1-D)) = K P + A above 20 MPa, with a steeper rearrangement below it.
  const double K = 1.0 / 80e6, A = 0.6;
  std::vector<analysis::LoadingPoint> loading;
  for (int k = 1; k <= 100; ++k) {
    const double p = 1e6 * k;
    const double y = p >= 20e6 ? K * p + A : A + K * 20e6 - 3.0 * K * (20e6 - p);
    loading.push_back({p, 1.0 - std::exp(-y), 0.0});
  }
  std::string error;
  const auto f = analysis::fit_heckel(loading, 0.2, 1.0, error);
  EXPECT_TRUE(error.empty()) << error;
  EXPECT_NEAR(f.line.slope / K, 1.0, 1e-9);
  EXPECT_NEAR(f.line.intercept, A, 1e-9);
  EXPECT_NEAR(f.yield_pressure(), 80e6, 1e-3);
  EXPECT_NEAR(f.line.r2, 1.0, 1e-12);
  EXPECT_EQ(f.line.points, 81u);
  EXPECT_DOUBLE_EQ(f.line.from, 20e6);
  // Fitting from the start bends the line: a worse fit and another slope.
  const auto all = analysis::fit_heckel(loading, 0.0, 1.0, error);
  EXPECT_LT(all.line.r2, f.line.r2);
}

TEST(CompactionFits, KawakitaRecoversAAndB) {
  // C = a b P / (1 + b P): the Kawakita line P/C = P/a + 1/(a b).
  const double a = 0.45, b = 1.0 / 5e6, h0 = 10e-3;
  std::vector<analysis::LoadingPoint> loading;
  for (int k = 1; k <= 50; ++k) {
    const double p = 2e6 * k, c = a * b * p / (1.0 + b * p);
    loading.push_back({p, 0.0, h0 * (1.0 - c)});
  }
  std::string error;
  const auto f = analysis::fit_kawakita(loading, h0, 0.0, 1.0, error);
  EXPECT_TRUE(error.empty()) << error;
  EXPECT_NEAR(f.a(), a, 1e-9);
  EXPECT_NEAR(f.b() / b, 1.0, 1e-9);
}

TEST(CompactionFits, TooFewPointsOrAFullyDenseBedAreReported) {
  std::string error;
  analysis::fit_heckel({{1e6, 0.5, 0.0}, {2e6, 0.6, 0.0}}, 0.0, 1.0, error);
  EXPECT_NE(error.find("three"), std::string::npos) << error;
  error.clear();
  analysis::fit_heckel({{1e6, 0.5, 0.0}, {2e6, 0.6, 0.0}, {3e6, 1.0, 0.0}}, 0.0, 1.0, error);
  EXPECT_NE(error.find(">= 1"), std::string::npos) << error;
}

} // namespace tamp_tests::unit_compaction_fits_test
