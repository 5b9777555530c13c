// The failure of a strength test's specimen (process/failure_detector.hpp): the smoothed force
// has fallen to a fraction of its peak, looked for only once armed.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "process/failure_detector.hpp"

namespace tamp_tests::unit_failure_detector_test {

using tamp::process::FailureDetector;

namespace {

constexpr double kStep = 1e-6; // closure per step [m]

// Feeds force(closure) step by step up to `closure_end`; returns the closure at failure, or -1.
template <class Force> double failure_at(FailureDetector& d, Force force, double closure_end) {
  for (int k = 1; k * kStep <= closure_end; ++k) {
    const double closure = k * kStep, f = force(closure);
    if (d.update(f, closure, f > 0.0, kStep)) return closure;
  }
  return -1.0;
}

// A compact pulled straight from the press: a pull of +0.4 N for the first step as the glue takes
// hold, the springback (a compression fading over 0.5 mm of opening), then a pull that rises to
// 2 N at 0.7 mm and falls away (the compact breaks).
double springback_then_pull(double closure) {
  if (closure <= kStep) return 0.4;
  if (closure < 5e-4) return -9.0 * (1.0 - closure / 5e-4);
  const double x = (closure - 5e-4) / 2e-4; // 1 at the peak
  return 2.0 * x * std::exp(1.0 - x);
}

} // namespace

TEST(FailureDetector, FindsTheFallAfterThePeak) {
  // Armed 10 um past first contact, smoothed over 1 um; a force rising to 2 N at 100 um.
  FailureDetector d(1e-6, 1e-5, 0.5);
  const double at = failure_at(
      d, [](double c) { return 2.0 * (c / 1e-4) * std::exp(1 - c / 1e-4); }, 1e-3);
  EXPECT_NEAR(d.peak(), 2.0, 1e-3);
  // 2 x e^(1-x) = 1 past the peak at x = 2.678: failure there (within the smoothing's lag).
  EXPECT_NEAR(at, 2.678e-4, 3e-6);
}

TEST(FailureDetector, ABlipBeforeTheSpringbackIsNoFirstPullWhenArmedOnTheForce) {
  // Smoothed over 0.1 um, armed after 30 um: the pull of the model compact above.
  FailureDetector on_force(1e-7, 3e-5, 0.5, FailureDetector::Arming::positive_force);
  const double at = failure_at(on_force, springback_then_pull, 2e-3);
  EXPECT_NEAR(on_force.peak(), 2.0, 1e-3); // the compact's real pull
  EXPECT_GT(at, 7e-4);                     // past its peak
  // Armed on the first contact, as the platens' tests are, the blip is the first pull: 30 um
  // later the springback's compression is "a fall from the peak", a failure at +0.4 N.
  FailureDetector on_contact(1e-7, 3e-5, 0.5);
  const double early = failure_at(on_contact, springback_then_pull, 2e-3);
  EXPECT_LT(early, 5e-5);
  EXPECT_NEAR(on_contact.peak(), 0.4, 1e-9);
}

TEST(FailureDetector, ArmedOnTheForceNoFailureWhileThePullStaysNegative) {
  FailureDetector d(1e-7, 3e-5, 0.5, FailureDetector::Arming::positive_force);
  EXPECT_LT(failure_at(
                d, [](double c) { return c <= kStep ? 0.4 : -1.0; }, 1e-3),
            0.0);
}

} // namespace tamp_tests::unit_failure_detector_test
