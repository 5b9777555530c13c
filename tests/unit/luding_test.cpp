// Luding hysteretic law: branch values (Luding 2008 eqs. 6-8), the adhesive extreme, continuity,
// dissipation, symmetry, probe purity, restitution of the elastic limit.
#include <cmath>
#include <gtest/gtest.h>

#include "contact/effective.hpp"
#include "contact/luding.hpp"

namespace tamp_tests::unit_luding_test {

using namespace tamp;
using contact::Luding;

namespace {

Luding::Params params(double e = 1.0) {
  Luding::Params p;
  p.k1 = 5e3;
  p.k2_max = 2.5e4;
  p.kc = 1e3;
  p.phi_f = 0.05;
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

// Drives the contact along a list of overlap targets in steps of h; returns the final state and
// calls f(delta, force) at every step.
template <class F>
Luding::State drive(const Luding::Params& p, Luding::State s, std::vector<double> targets, double h,
                    F f) {
  double d = 0.0;
  for (const double target : targets) {
    while (std::abs(target - d) > 1e-15) {
      d = target > d ? std::min(target, d + h) : std::max(target, d - h);
      if (d <= 0.0) {
        s = {};
        f(d, 0.0);
        continue;
      }
      const auto [force, next] = contact::evaluate(p, s, kin(d));
      s = next;
      f(d, force.normal);
    }
  }
  return s;
}

double k2_of(const Luding::Params& p, double r_eff, double delta_max) {
  const double star = p.k2_max / (p.k2_max - p.k1) * p.phi_f * 2.0 * r_eff;
  return delta_max >= star ? p.k2_max : p.k1 + (p.k2_max - p.k1) * delta_max / star;
}

} // namespace

TEST(Luding, BranchValuesFollowEquations6To8) {
  const auto p = params();
  const double dmax = 20e-6;
  const auto s = drive(p, {}, {dmax}, 1e-8, [](double, double) {});
  EXPECT_DOUBLE_EQ(s.delta_max, dmax);
  EXPECT_NEAR(contact::evaluate(p, {}, kin(10e-6)).first.normal, p.k1 * 10e-6, 1e-15); // virgin
  const double k2 = k2_of(p, 2.5e-4, dmax);
  const double delta0 = (1.0 - p.k1 / k2) * dmax;
  const double d = 17e-6; // on the unloading branch
  EXPECT_NEAR(contact::evaluate(p, s, kin(d)).first.normal, k2 * (d - delta0), 1e-12);
  EXPECT_NEAR(contact::evaluate(p, s, kin(delta0)).first.normal, 0.0, 1e-15); // unloaded at delta0
  const double d_min = (k2 - p.k1) * dmax / (k2 + p.kc);
  EXPECT_NEAR(contact::evaluate(p, s, kin(0.5 * d_min)).first.normal, -p.kc * 0.5 * d_min, 1e-15);
  // Beyond delta*_max, k2 saturates at k2_max.
  const auto deep = drive(p, {}, {60e-6}, 1e-8, [](double, double) {});
  EXPECT_NEAR(contact::evaluate(p, deep, kin(59e-6)).first.stiffness, p.k2_max, 1e-9);
}

TEST(Luding, AdhesiveExtremeMatchesTheClosedForm) {
  const auto p = params();
  const double dmax = 20e-6;
  const double k2 = k2_of(p, 2.5e-4, dmax);
  double f_min = 1e9, d_at_min = 0.0;
  drive(p, {}, {dmax, 0.0}, 1e-10, [&](double d, double f) {
    if (f < f_min) f_min = f, d_at_min = d;
  });
  const double d_expected = (k2 - p.k1) * dmax / (k2 + p.kc);
  EXPECT_NEAR(d_at_min, d_expected, 2e-10);
  EXPECT_NEAR(f_min, -p.kc * (k2 - p.k1) * dmax / (k2 + p.kc), 1e-5 * std::abs(f_min));
}

TEST(Luding, ForceIsContinuousAcrossBranchSwitches) {
  const auto p = params();
  double last = 0.0, last_d = 0.0;
  bool first = true;
  drive(p, {}, {20e-6, 5e-6, 30e-6, 0.0}, 1e-9, [&](double d, double f) {
    if (!first && d > 0.0 && last_d > 0.0) {
      EXPECT_LE(std::abs(f - last), 1.01 * p.k2_max * 1e-9);
    }
    first = false;
    last = f;
    last_d = d;
  });
}

TEST(Luding, ACycleDissipatesAndTheElasticLimitDoesNot) {
  auto cycle_work = [](const Luding::Params& p) {
    double work = 0.0, last_f = 0.0, last_d = 0.0;
    drive(p, {}, {25e-6, 0.0}, 1e-9, [&](double d, double f) {
      work += 0.5 * (f + last_f) * (d - last_d);
      last_f = f, last_d = d;
    });
    return work;
  };
  EXPECT_GT(cycle_work(params()), 0.0);
  auto elastic = params();
  elastic.k2_max = elastic.k1;
  elastic.kc = 0.0;
  EXPECT_NEAR(cycle_work(elastic), 0.0, 1e-12);
}

TEST(Luding, SymmetryAndProbePurity) {
  const auto p = params(0.5);
  auto k = kin(12e-6, 0.01);
  k.v_tangential = {0.02, 0.0, 0.0};
  const Luding::State s{{1e-7, 0.0, 0.0}, 15e-6};
  const auto a = contact::evaluate(p, s, k);
  const auto b = contact::evaluate(p, s, k);
  EXPECT_EQ(a.first.normal, b.first.normal);
  EXPECT_EQ(a.second.xi, b.second.xi);
  EXPECT_EQ(s.delta_max, 15e-6);
  auto kj = k;
  kj.normal = -k.normal;
  kj.v_tangential = -k.v_tangential;
  const auto c = contact::evaluate(p, Luding::State{-s.xi, s.delta_max}, kj);
  const Vec3 on_j = a.first.normal * k.normal + a.first.tangential;
  const Vec3 on_i = c.first.normal * kj.normal + c.first.tangential;
  EXPECT_NEAR(norm(on_j + on_i), 0.0, 1e-15);
}

TEST(Luding, TheFrictionLimitIsZeroOnTheAdhesiveBranch) {
  const auto p = params();
  const auto s = drive(p, {}, {20e-6}, 1e-8, [](double, double) {});
  auto k = kin(3e-6); // deep on the adhesive branch
  k.v_tangential = {0.1, 0.0, 0.0};
  EXPECT_NEAR(norm(contact::evaluate(p, s, k).first.tangential), 0.0, 1e-15);
  auto kv = kin(10e-6);              // virgin: mu (k1 delta + kc delta)
  kv.v_tangential = {1e4, 0.0, 0.0}; // slides within the step
  EXPECT_NEAR(norm(contact::evaluate(p, {}, kv).first.tangential), 0.5 * (p.k1 + p.kc) * 10e-6,
              1e-12);
}

TEST(Luding, ElasticLimitCollisionGivesTheRestitution) {
  // k2_max = k1, kc = 0: a linear spring-dashpot, for which c = 2|beta| sqrt(m* k) is exact.
  for (const double e : {0.3, 0.7}) {
    auto p = params(e);
    p.k2_max = p.k1;
    p.kc = 0.0;
    const double m = 6.5e-7, dt = 1e-8;
    double d = 0.0, v = 0.1, a = 0.0;
    Luding::State s;
    bool touched = false;
    for (int k = 0; k < 10000000; ++k) {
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
      if (touched && d <= 0) break;
    }
    EXPECT_NEAR(-v / 0.1, e, 1e-3);
  }
}

} // namespace tamp_tests::unit_luding_test
