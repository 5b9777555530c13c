// Hertz-Mindlin + JKR (EDEM form): Hertz at gamma = 0, the force at first touch, the stable-branch
// pull-off 3 pi gamma R*, the separation state, the loop's work (physics/contact-laws.md M2 and
// Appendix B.2/C.1).
#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>

#include "contact/effective.hpp"
#include "contact/hertz_mindlin.hpp"
#include "contact/jkr.hpp"
#include "engine/world.hpp"

namespace tamp_tests::unit_jkr_test {

using namespace tamp;
using contact::Jkr;

namespace {

Jkr::Params params(double gamma) {
  Jkr::Params p;
  p.e_eff = 5.5e7;
  p.g_eff = 2.2e7;
  p.gamma = gamma;
  p.beta = 0.0;
  p.friction = 0.5;
  return p;
}

contact::Kinematics kin(double delta, double r_eff = 2.5e-4) {
  contact::Kinematics k;
  k.overlap = delta;
  k.normal = {0.0, 0.0, 1.0};
  k.r_eff = r_eff;
  k.m_eff = 6.5e-7;
  k.dt = 1e-6;
  return k;
}

const Jkr::State kBonded{{}, 1.0, 0.0};

} // namespace

TEST(Jkr, ZeroSurfaceEnergyIsHertzMindlin) {
  auto p = params(0.0);
  p.beta = contact::damping_beta(0.5);
  contact::HertzMindlin::Params hm;
  hm.e_eff = p.e_eff, hm.g_eff = p.g_eff, hm.beta = p.beta, hm.friction = p.friction;
  auto k = kin(3e-6);
  k.overlap_rate = 0.01;
  k.v_tangential = {0.02, 0.0, 0.0};
  const auto a = contact::evaluate(p, {}, k).first;
  const auto b = contact::evaluate(hm, {}, k).first;
  EXPECT_NEAR(a.normal, b.normal, 1e-12 * std::abs(b.normal));
  EXPECT_NEAR(norm(a.tangential - b.tangential), 0.0, 1e-12 * norm(b.tangential));
}

TEST(Jkr, FirstTouchPullsWithEightNinthsOfThePullOff) {
  const auto p = params(1.5);
  const double r = 2.5e-4;
  const auto f = contact::evaluate(p, {}, kin(1e-300, r)).first.normal;
  EXPECT_NEAR(f, -8.0 / 3.0 * M_PI * p.gamma * r, 1e-6 * M_PI * p.gamma * r);
}

TEST(Jkr, StableBranchPullOffIsThreePiGammaR) {
  const auto p = params(1.5);
  const double r = 2.5e-4;
  // The extreme of F(a) is at a^3 = 9 pi gamma R*^2/(4E*); its overlap follows from delta(a).
  const double a = std::cbrt(9.0 * M_PI * p.gamma * r * r / (4.0 * p.e_eff));
  const double delta = a * a / r - std::sqrt(4.0 * M_PI * p.gamma * a / p.e_eff);
  ASSERT_LT(delta, 0.0);
  ASSERT_GT(delta, Jkr::separation(p, r)); // reachable before the bond breaks
  EXPECT_NEAR(Jkr::contact_radius(p, r, delta), a, 1e-9 * a);
  const auto f = contact::evaluate(p, kBonded, kin(delta, r)).first.normal;
  EXPECT_NEAR(f, -3.0 * M_PI * p.gamma * r, 1e-6 * 3.0 * M_PI * p.gamma * r);
  // Nothing on the stable branch pulls harder.
  const double dc = Jkr::separation(p, r);
  for (int k = 0; k <= 2000; ++k) {
    const double d = dc + (2e-6 - dc) * k / 2000.0;
    EXPECT_GE(contact::evaluate(p, kBonded, kin(d, r)).first.normal,
              -3.0 * M_PI * p.gamma * r * (1 + 1e-9));
  }
}

TEST(Jkr, TheBondHoldsUntilTheSeparationDistanceAndThenBreaks) {
  const auto p = params(1.5);
  const double r = 2.5e-4;
  const double dc = Jkr::separation(p, r);
  // Appendix C.1: at delta_c the stable branch has F = -1.8322 pi gamma R*.
  const auto held = contact::evaluate(p, kBonded, kin(dc * (1 - 1e-9), r));
  EXPECT_NEAR(held.first.normal / (M_PI * p.gamma * r), -1.8322, 2e-4);
  EXPECT_EQ(held.second.bonded, 1.0);
  const auto broken = contact::evaluate(p, kBonded, kin(dc * 1.001, r));
  EXPECT_EQ(broken.first.normal, 0.0);
  EXPECT_EQ(broken.second.bonded, 0.0);
  // An approach from apart feels nothing before touching.
  EXPECT_EQ(contact::evaluate(p, {}, kin(0.5 * dc, r)).first.normal, 0.0);
}

TEST(Jkr, LoopWorkMatchesTheRegressionValue) {
  // Work to separate a contact formed at delta = 0, along the stable branch to delta_c:
  // 3.33397 (pi gamma)^(5/3) R*^(4/3) E*^(-2/3) (physics/contact-laws.md Appendix C.1).
  const auto p = params(1.5);
  const double r = 2.5e-4, dc = Jkr::separation(p, r);
  const int n = 200000;
  double work = 0.0;
  for (int k = 0; k < n; ++k) {
    const double d = dc * (k + 0.5) / n; // midpoint rule from 0 to delta_c
    work -= contact::evaluate(p, kBonded, kin(d, r)).first.normal * (dc / n);
  }
  const double unit =
      std::pow(M_PI * p.gamma, 5.0 / 3.0) * std::pow(r, 4.0 / 3.0) * std::pow(p.e_eff, -2.0 / 3.0);
  EXPECT_NEAR(-work / unit, 3.33397, 2e-3); // the force is attractive: negative work on opening
}

TEST(Jkr, EngineKeepsABondedPairBeyondContactUntilItBreaks) {
  auto p = params(1.5);
  engine::EngineSettings s{1e-7, {0.0, 0.0, 0.0}, 1e-5};
  engine::World w(s, 1, {contact::ContactModel{p, 0.0}}, {0});
  const double r = 5e-4;
  w.add_particle(1, {0.0, 0.0, 0.0}, r, 2500.0, 0);
  w.add_particle(2, {2 * r - 1e-7, 0.0, 0.0}, r, 2500.0, 0); // touching: the bond forms
  w.step();
  ASSERT_EQ(w.touching_pairs(), 1u);
  // Pull them apart slowly: the bond holds at negative overlap, then breaks past delta_c.
  const double dc = Jkr::separation(p, 0.5 * r);
  bool held_apart = false;
  for (int k = 0; k < 200000; ++k) {
    w.particles.v[0] = {-0.005, 0.0, 0.0};
    w.particles.v[1] = {0.005, 0.0, 0.0};
    w.step();
    const double gap = norm(w.particles.x[1] - w.particles.x[0]) - 2 * r;
    if (w.touching_pairs() == 1 && gap > 0.0) {
      held_apart = true;
      EXPECT_LT(w.pair_forces().normal_force[0], 0.0); // attractive across the gap
    }
    if (w.touching_pairs() == 0) {
      EXPECT_GT(gap, -dc * 0.99); // broke at the separation distance
      EXPECT_LT(gap, -dc * 1.01 + 1e-9);
      break;
    }
  }
  EXPECT_TRUE(held_apart);
  EXPECT_EQ(w.touching_pairs(), 0u);
}

// A bond to a wall holds beyond the neighbour skin: a bonded particle pulled further than the
// walls' lists reach keeps its entry while the bond holds, and the bond breaks at the separation
// distance as a pair's does.
TEST(Jkr, EngineKeepsAParticleBondedToAWallBeyondTheSkin) {
  auto p = params(1.5);
  const double r = 5e-4, dc = Jkr::separation(p, r); // the wall: R* = R
  engine::EngineSettings s{1e-7, {0.0, 0.0, 0.0}, 0.2 * -dc};
  ASSERT_LT(s.skin, 0.5 * -dc); // the skin alone would lose the bond
  engine::World w(s, 1, {contact::ContactModel{p, 0.0}}, {0});
  engine::Wall floor;
  floor.inward = {0.0, 0.0, 1.0};
  floor.set_motion({}, 0.0);
  w.add_wall(floor);
  w.add_particle(1, {0.0, 0.0, r - 1e-7}, r, 2500.0, 0); // touching: the bond forms
  w.step();
  ASSERT_EQ(w.walls[0].contacts, 1u);
  double largest_held_gap = 0.0;
  for (int k = 0; k < 400000 && w.walls[0].contacts == 1u; ++k) {
    w.particles.v[0] = {0.0, 0.0, 0.005}; // pulled away slowly
    w.step();
    const double gap = w.particles.x[0].z - r;
    if (w.walls[0].contacts == 1u) {
      largest_held_gap = std::max(largest_held_gap, gap);
      if (gap > 0.0) {
        EXPECT_GT(w.walls[0].force.z, 0.0); // the wall pulls the particle down
      }
    }
  }
  EXPECT_EQ(w.walls[0].contacts, 0u);
  EXPECT_GT(largest_held_gap, -dc * 0.99); // held to the separation distance, past the skin
  EXPECT_LT(largest_held_gap, -dc * 1.01 + 1e-9);
}

} // namespace tamp_tests::unit_jkr_test
