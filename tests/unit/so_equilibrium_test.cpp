// So et al. equilibrium-overlap law (physics/contact-laws.md M5 and its Checks 1-7): first yield,
// the rate-independent return mapping, exponential stress relaxation independent of the step,
// fusion bonds that pull and break, the dead band, the consolidation cap, So's restitution.
#include <cmath>
#include <gtest/gtest.h>

#include "contact/effective.hpp"
#include "contact/so_equilibrium.hpp"
#include "support/law_driver.hpp"

namespace tamp_tests::unit_so_equilibrium_test {

using namespace tamp;
using contact::SoEquilibrium;

namespace {

constexpr double kR = 0.25e-6;                     // R* of two 1 um LPS particles [m]
constexpr double kM = 5.2e-16;                     // m* [kg]
constexpr double kDt = 1e-11;                      // [s]
constexpr double kE = 24e9 / (2.0 * (1.0 - 0.09)); // E* of LPS-LPS, 13.19 GPa
constexpr double kH = 1.9e9;                       // hardness of LPS [Pa]

SoEquilibrium::Params params() {
  SoEquilibrium::Params p;
  p.e_eff = kE;
  p.g_eff = 24e9 / (4.0 * 1.7 * 1.3);
  p.hardness = kH;
  p.t_rel = 0.0; // rate-independent plasticity
  p.h_lim = 0.6;
  p.friction = 0.5;
  return p;
}

contact::Kinematics kin(double h = 0.0) {
  return test::kinematics(h, kR, kM, kDt);
}

double hertz(double h) {
  return (4.0 / 3.0) * kE * std::sqrt(kR) * std::pow(h, 1.5);
}

// Loads from 0 to h in small steps and returns the committed state.
SoEquilibrium::State press(const SoEquilibrium::Params& p, double h, SoEquilibrium::State s = {}) {
  return test::drive(p, s, {h}, 1e-4 * kR, kin(), [](double, double, const auto&) {});
}

} // namespace

TEST(SoEquilibrium, FollowsHertzReversiblyUntilFirstYield) {
  const auto p = params();
  const double hy = kR * M_PI * M_PI * kH * kH / (4.0 * kE * kE); // Check 1
  EXPECT_NEAR(hy / kR, 0.0512, 1e-4);
  double max_err = 0.0;
  const auto s = test::drive(p, SoEquilibrium::State{}, {0.99 * hy, 0.2 * hy}, 1e-3 * hy, kin(),
                             [&](double h, double f, const auto& st) {
                               EXPECT_EQ(st.h_eq, 0.0);
                               max_err = std::max(max_err, std::abs(f - hertz(h)) / hertz(h));
                             });
  EXPECT_LT(max_err, 1e-12);
  // Just past yield, h_eq starts to grow.
  EXPECT_GT(press(p, 1.01 * hy, s).h_eq, 0.0);
}

TEST(SoEquilibrium, RateIndependentLimitHoldsTheThreshold) {
  const auto p = params();
  const double h = 0.15 * kR;
  const auto s = press(p, h);
  const auto [f, next] = contact::evaluate(p, s, kin(h));
  const double fth = SoEquilibrium::threshold(p, kR, h, next.h_eq);
  EXPECT_NEAR(f.normal, fth, 1e-12 * fth); // Check 2: F_s = F_th to round-off
  // Unloading is elastic and a non-fused contact lets go at h = h_eq.
  double h_zero = -1.0;
  test::drive(p, s, {0.5 * s.h_eq}, 1e-6 * kR, kin(h), [&](double hh, double ff, const auto& st) {
    EXPECT_EQ(st.h_eq, s.h_eq);
    if (ff == 0.0 && h_zero < 0.0) h_zero = hh;
  });
  EXPECT_NEAR(h_zero, s.h_eq, 1.1e-6 * kR);
}

TEST(SoEquilibrium, FixedPointConvergesWithAreaAndSpringFactors) {
  auto p = params();
  p.c_area = 2.0, p.c_spring = 5.0; // Appendix C.4: one pass leaves ~1e-4; iterate
  const double h = 0.2 * kR;
  const auto s = press(p, h);
  const auto [f, next] = contact::evaluate(p, s, kin(h));
  const double fth = SoEquilibrium::threshold(p, kR, h, next.h_eq);
  EXPECT_NEAR(f.normal, fth, 1e-12 * fth); // Newton to round-off
}

TEST(SoEquilibrium, StressRelaxationIsExponentialAndIndependentOfTheStep) {
  auto p = params();
  p.t_rel = 1e-9;
  const double h = 0.1 * kR, t_end = 3e-9;
  const double f0 = hertz(h), fth = SoEquilibrium::threshold(p, kR, h, 0.0);
  for (const double dt : {1e-11, 5e-12, 1e-10}) {
    auto k = kin(h);
    k.dt = dt;
    SoEquilibrium::State s;
    double f = 0.0;
    const int n = static_cast<int>(std::lround(t_end / dt));
    for (int i = 0; i < n; ++i) {
      const auto r = contact::evaluate(p, s, k);
      f = r.first.normal, s = r.second;
    }
    const double expected = fth + (f0 - fth) * std::exp(-t_end / p.t_rel); // Check 3
    EXPECT_NEAR(f, expected, 1e-12 * f0) << "dt = " << dt;
  }
}

TEST(SoEquilibrium, ViscoelasticModeRelaxesToZeroForce) {
  auto p = params();
  p.mode = contact::SoMode::viscoelastic;
  p.t_rel = 1e-9;
  const double h = 0.01 * kR;
  SoEquilibrium::State s;
  double f = 0.0;
  for (int i = 0; i < 2000; ++i) { // 20 t_rel
    const auto r = contact::evaluate(p, s, kin(h));
    f = r.first.normal, s = r.second;
  }
  EXPECT_NEAR(f, hertz(h) * std::exp(-20.0), 1e-12 * hertz(h));
}

TEST(SoEquilibrium, FusedBondPullsWithTheDerivedMinimum) {
  auto p = params();
  p.fusion = true;
  p.t_rel = 1e30; // detachment suppressed: h_eq frozen (Check 4)
  p.c_spring = 5.0;
  SoEquilibrium::State s;
  s.h_eq = 0.1 * kR;
  s.fused = 1.0;
  double f_min = 0.0, h_at_min = 0.0;
  test::drive(p, s, {1e-9 * kR}, 1e-5 * kR, kin(s.h_eq), [&](double h, double f, const auto&) {
    if (f < f_min) f_min = f, h_at_min = h;
  });
  const double expected = -(2.0 / (3.0 * std::sqrt(3.0))) * (4.0 / 3.0) * kE * std::sqrt(kR) *
                          std::pow(s.h_eq, 1.5) * std::pow(1.0 + 5.0 * 0.1, 1.5);
  EXPECT_NEAR(h_at_min, s.h_eq / 3.0, 2e-5 * kR);
  EXPECT_NEAR(f_min, expected, 1e-6 * std::abs(expected));
}

TEST(SoEquilibrium, DetachmentShrinksTheBondUntilItBreaks) {
  auto p = params();
  p.fusion = true;
  const auto pressed = press(p, 0.15 * kR); // rate-independent: no consolidation left to do
  p.t_rel = 0.1 * kDt;                      // fast relaxation: h_eq tracks F_s = -F_th
  ASSERT_EQ(pressed.fused, 1.0);
  double last = pressed.h_eq;
  bool pulled = false;
  SoEquilibrium::State end = test::drive(p, pressed, {1e-12 * kR}, 1e-4 * kR, kin(0.15 * kR),
                                         [&](double, double f, const auto& st) {
                                           EXPECT_LE(st.h_eq, last); // monotone detachment
                                           last = st.h_eq;
                                           pulled = pulled || f < 0.0;
                                         });
  EXPECT_TRUE(pulled);
  // With the exponential update the bond ends with the contact itself (Appendix C.3).
  EXPECT_LT(end.h_eq, 1e-5 * kR);
  // The explicit update overshoots and can break the bond at h_eq = 0 while the surfaces touch.
  p.update = contact::SoUpdate::explicit_euler;
  p.t_rel = kDt / 1.5;
  SoEquilibrium::State fused;
  fused.h_eq = 0.1 * kR, fused.fused = 1.0;
  const auto [f, broken] = contact::evaluate(p, fused, kin(0.01 * kR));
  EXPECT_EQ(broken.h_eq, 0.0);
  EXPECT_EQ(broken.fused, 0.0);
  EXPECT_GT(f.normal, 0.0); // a broken bond only pushes
}

TEST(SoEquilibrium, DeadBandLeavesTheEquilibriumOverlap) {
  auto p = params();
  p.fusion = true;
  const auto s = press(p, 0.12 * kR);
  // Unloading within |F_s| <= F_th: h_eq does not change, to the bit (Check 5).
  test::drive(p, s, {0.5 * (0.12 * kR + s.h_eq)}, 1e-5 * kR, kin(0.12 * kR),
              [&](double, double, const auto& st) { EXPECT_EQ(st.h_eq, s.h_eq); });
}

TEST(SoEquilibrium, ConsolidationLimitCapsTheEquilibriumOverlap) {
  auto p = params();
  double highest = 0.0;
  test::drive(p, SoEquilibrium::State{}, {0.9 * kR}, 1e-4 * kR, kin(),
              [&](double, double, const auto& st) { highest = std::max(highest, st.h_eq); });
  EXPECT_DOUBLE_EQ(highest, 0.6 * kR); // Check 6
}

TEST(SoEquilibrium, RestitutionWithSosDampingMatchesTheDerivedValues) {
  // Check 7 / Appendix B.1: So's eta with the secant stiffness gives 0.540 for e = 0.5 and 0.346
  // for e = 0.3 (not e itself, documented for parity).
  auto p = params();
  p.hardness = 1e15; // elastic collision
  for (const auto& [e, expected] : {std::pair{0.5, 0.540}, std::pair{0.3, 0.346}}) {
    p.beta = contact::damping_beta(e);
    // v0 such that the peak overlap is ~1e-3 R*; dt ~ 1/2000 of the contact time.
    auto k = kin();
    k.dt = 2e-12;
    EXPECT_NEAR((test::restitution<SoEquilibrium::Params, SoEquilibrium::State>(p, k, 0.05)),
                expected, 1.5e-3)
        << "e = " << e;
  }
}

TEST(SoEquilibrium, CycleDissipatesAndForceIsContinuous) {
  auto p = params();
  p.c_area = 2.0, p.c_spring = 5.0, p.fusion = true;
  double work = 0.0, last_f = 0.0, last_h = 0.0, max_jump = 0.0;
  test::drive(p, SoEquilibrium::State{}, {0.2 * kR, 0.08 * kR, 0.25 * kR, 1e-6 * kR}, 1e-5 * kR,
              kin(), [&](double h, double f, const auto&) {
                work += 0.5 * (f + last_f) * (h - last_h);
                max_jump = std::max(max_jump, std::abs(f - last_f));
                last_f = f, last_h = h;
              });
  EXPECT_GT(work, 0.0);
  // The largest force step stays of the order of stiffness x step (no branch jumps).
  const double k_max = 2.0 * kE * std::sqrt(kR * 0.25 * kR) * std::pow(1.0 + 5.0 * 0.6, 1.5);
  EXPECT_LT(max_jump, k_max * 1e-5 * kR);
}

TEST(SoEquilibrium, HalvingTheStepChangesTheCycleByLessThanAPermille) {
  auto p = params();
  p.t_rel = 2e-10;
  auto cycle = [&](double dt) {
    auto k = kin();
    k.dt = dt;
    // The same overlap path in time: rate 0.05 m/s.
    const double step = 0.05 * dt;
    return test::drive(p, SoEquilibrium::State{}, {0.15 * kR, 0.1 * kR}, step, k,
                       [](double, double, const auto&) {})
        .h_eq;
  };
  const double a = cycle(1e-11), b = cycle(5e-12);
  EXPECT_NEAR(a, b, 1e-3 * b);
}

TEST(SoEquilibrium, SymmetryAndProbePurity) {
  auto p = params();
  p.beta = contact::damping_beta(0.5);
  p.fusion = true;
  auto k = kin(0.12 * kR);
  k.overlap_rate = 0.01;
  k.v_tangential = {0.02, 0.0, 0.0};
  const SoEquilibrium::State s{{1e-10, 0.0, 0.0}, 0.05 * kR, 1.0};
  const auto a = contact::evaluate(p, s, k);
  const auto b = contact::evaluate(p, s, k);
  EXPECT_EQ(a.first.normal, b.first.normal);
  EXPECT_EQ(a.second.h_eq, b.second.h_eq);
  EXPECT_EQ(s.h_eq, 0.05 * kR);
  const auto [residual, force] = test::swap_residual(p, s, k);
  EXPECT_NEAR(residual, 0.0, 1e-15 * force);
}

} // namespace tamp_tests::unit_so_equilibrium_test
