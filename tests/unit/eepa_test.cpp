// EEPA: return to f0 at delta_p, reload onto the virgin line without ratcheting, the undamped
// restitution closed form, the linear adhesive extreme, the friction limit, Hertz at n = 3/2
// (physics/contact-laws.md M3 checks 1-5).
#include <cmath>
#include <gtest/gtest.h>

#include "contact/eepa.hpp"
#include "contact/effective.hpp"

namespace tamp_tests::unit_eepa_test {

using namespace tamp;
using contact::Eepa;

namespace {

Eepa::Params params(double n, double lambda, double f0 = 0.0, double k_adh = 0.0, double e = 1.0) {
  Eepa::Params p;
  p.e_eff = 5.5e7;
  p.k1 = n == 1.0 ? 5e3 : 0.0; // n = 1: given; otherwise (4/3) E* R*^(2-n)
  p.n = n;
  p.chi = 1.0;
  p.lambda_p = lambda;
  p.f0 = f0;
  p.k_adh = k_adh;
  p.mt = 2.0 / 7.0;
  p.beta = contact::damping_beta(e);
  p.friction = 0.5;
  return p;
}

contact::Kinematics kin(double delta, double rate = 0.0) {
  contact::Kinematics k;
  k.overlap = delta;
  k.overlap_rate = rate;
  k.normal = {0.0, 0.0, 1.0};
  k.r_eff = 2.5e-4;
  k.m_eff = 6.5e-7;
  k.dt = 1e-6;
  return k;
}

template <class F>
Eepa::State drive(const Eepa::Params& p, Eepa::State s, std::vector<double> targets, double h,
                  F f) {
  double d = 0.0;
  for (const double target : targets) {
    while (std::abs(target - d) > 1e-15) {
      d = target > d ? std::min(target, d + h) : std::max(target, d - h);
      if (d <= 0.0) {
        s = {};
        continue;
      }
      const auto [force, next] = contact::evaluate(p, s, kin(d));
      s = next;
      f(d, force.normal, s);
    }
  }
  return s;
}

const auto kNothing = [](double, double, const Eepa::State&) {};

} // namespace

TEST(Eepa, UnloadingReturnsToF0AtThePlasticOverlap) {
  for (const double n : {1.0, 1.5}) {
    const auto p = params(n, 0.7, -1e-4);
    const double dmax = 20e-6;
    const auto s = drive(p, {}, {dmax}, 1e-9, kNothing);
    EXPECT_NEAR(s.delta_p, std::pow(0.7, 1.0 / n) * dmax, 1e-12 * dmax);
    EXPECT_NEAR(contact::evaluate(p, s, kin(s.delta_p)).first.normal, p.f0, 1e-12) << "n = " << n;
  }
}

TEST(Eepa, ReloadingRejoinsTheVirginLineWithoutRatcheting) {
  const auto p = params(1.5, 0.6, -1e-4);
  const double dmax = 20e-6;
  auto s = drive(p, {}, {dmax}, 1e-9, kNothing);
  const double k1 = p.k1_for(2.5e-4);
  for (int cycle = 0; cycle < 5; ++cycle) s = drive(p, s, {15e-6, dmax}, 1e-9, kNothing);
  // Back at delta_max, on the virgin line, with the same plastic overlap.
  EXPECT_NEAR(contact::evaluate(p, s, kin(dmax)).first.normal, p.f0 + k1 * std::pow(dmax, 1.5),
              1e-9);
  EXPECT_NEAR(s.delta_p, std::pow(0.6, 1.0 / 1.5) * dmax, 1e-15);
}

TEST(Eepa, UndampedCollisionMatchesTheClosedForm) {
  // physics/contact-laws.md M3 check 3 (f0 = k_adh = 0, no damping).
  const struct {
    double lambda, n, cor;
  } cases[] = {{0.9, 1.0, 0.3162}, {0.5, 1.0, 0.7071}, {0.9, 1.5, 0.2903}, {0.5, 1.5, 0.6670}};
  for (const auto& c : cases) {
    const auto p = params(c.n, c.lambda);
    const double m = 6.5e-7, dt = 2e-9;
    double d = 0.0, v = 0.1, a = 0.0;
    Eepa::State s;
    bool touched = false;
    for (int k = 0; k < 100000000; ++k) {
      v += 0.5 * dt * a;
      d += v * dt;
      double f = 0.0;
      if (d > 0) {
        touched = true;
        const auto [force, next] = contact::evaluate(p, s, kin(d, v));
        f = force.normal, s = next;
      }
      a = -f / m;
      v += 0.5 * dt * a;
      if (touched && (d <= 0 || (v < 0 && f <= 0))) break;
    }
    EXPECT_NEAR(-v / 0.1, c.cor, 2e-4) << "lambda " << c.lambda << ", n " << c.n;
  }
}

TEST(Eepa, LinearAdhesiveExtremeMatchesTheClosedForm) {
  const double k_adh = 2.5e3;
  const auto p = params(1.0, 0.5, -1e-4, k_adh);
  const double dmax = 20e-6, k2 = p.k1 / (1.0 - p.lambda_p), dp = 0.5 * dmax;
  double f_min = 1e9, d_min = 0.0;
  drive(p, {}, {dmax, 1e-9}, 1e-10, [&](double d, double f, const Eepa::State&) {
    if (f < f_min) f_min = f, d_min = d;
  });
  EXPECT_NEAR(d_min, k2 * dp / (k2 + k_adh), 2e-10);
  EXPECT_NEAR(f_min, p.f0 - k_adh * k2 * dp / (k2 + k_adh), 1e-6 * std::abs(f_min));
}

TEST(Eepa, FrictionLimitCountsFromTheAdhesiveLine) {
  const double k_adh = 2.5e3;
  const auto p = params(1.0, 0.5, -1e-4, k_adh);
  auto kv = kin(10e-6);
  kv.v_tangential = {100.0, 0.0, 0.0}; // sliding at once
  EXPECT_NEAR(norm(contact::evaluate(p, {}, kv).first.tangential),
              0.5 * (p.k1 * 10e-6 + k_adh * 10e-6), 1e-12); // mu (k1 delta^n + k_adh delta^chi)
  const auto s = drive(p, {}, {20e-6}, 1e-9, kNothing);
  auto ka = kin(4e-6); // on the adhesive branch
  ka.v_tangential = {0.1, 0.0, 0.0};
  EXPECT_EQ(norm(contact::evaluate(p, s, ka).first.tangential), 0.0);
}

TEST(Eepa, NonLinearDefaultStiffnessIsHertz) {
  const auto p = params(1.5, 0.0);
  const double d = 7e-6, r = 2.5e-4;
  const double hertz = 4.0 / 3.0 * p.e_eff * std::sqrt(r) * std::pow(d, 1.5);
  EXPECT_NEAR(contact::evaluate(p, {}, kin(d)).first.normal, hertz, 1e-12 * hertz);
  // lambda_p = 0: elastic, unloading retraces loading.
  const auto s = drive(p, {}, {10e-6}, 1e-9, kNothing);
  EXPECT_NEAR(contact::evaluate(p, s, kin(d)).first.normal, hertz, 1e-12 * hertz);
}

TEST(Eepa, SurfaceEnergyGivesLoadDependentAdhesion) {
  // RECONSTRUCTED rule: f0 - f_min = (3/2) pi dgamma sqrt(R* delta_p), so the pull-off grows with
  // the plastic overlap, linearly in sqrt(delta_p).
  auto p = params(1.0, 0.8, -1e-5);
  p.surface_energy = 0.5;
  auto pull_off = [&](double dmax) {
    double f_min = 1e9;
    drive(p, {}, {dmax, 1e-9}, 1e-10,
          [&](double, double f, const Eepa::State&) { f_min = std::min(f_min, f); });
    return p.f0 - f_min;
  };
  const double a = pull_off(10e-6), b = pull_off(40e-6);
  const double expect_a = 1.5 * M_PI * 0.5 * std::sqrt(2.5e-4 * 0.8 * 10e-6);
  EXPECT_NEAR(a, expect_a, 1e-3 * expect_a);
  EXPECT_NEAR(b / a, 2.0, 1e-3); // sqrt(4)
}

} // namespace tamp_tests::unit_eepa_test
