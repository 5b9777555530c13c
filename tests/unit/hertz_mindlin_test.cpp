// Hertz-Mindlin law: analytic values, restitution, static overlap, tangential spring frame
// behaviour, Coulomb limit, i<->j symmetry (physics/contact-laws.md M1 checks and section 9).
#include <cmath>
#include <gtest/gtest.h>

#include "contact/effective.hpp"
#include "contact/hertz_mindlin.hpp"
#include "engine/world.hpp"

namespace tamp_tests::unit_hertz_mindlin_test {

using namespace tamp;
using contact::HertzMindlin;

namespace {

const contact::ElasticMaterial kGlass{1.0e8, 0.3, 2500.0};

HertzMindlin::Params params(double e = 0.5, double mu = 0.5) {
  HertzMindlin::Params p;
  p.e_eff = contact::effective_youngs_modulus(kGlass, kGlass);
  p.g_eff = contact::effective_shear_modulus(kGlass, kGlass);
  p.beta = contact::damping_beta(e);
  p.friction = mu;
  return p;
}

contact::Kinematics at_rest(double overlap, double r_eff = 2.5e-4, double m_eff = 6.5e-7) {
  contact::Kinematics k;
  k.overlap = overlap;
  k.normal = {0.0, 0.0, 1.0};
  k.r_eff = r_eff;
  k.m_eff = m_eff;
  k.dt = 1e-6;
  return k;
}

Vec3 rotate_about_x(const Vec3& v, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {v.x, c * v.y - s * v.z, s * v.y + c * v.z};
}

// A two-particle world without gravity or walls.
engine::World two_body_world(const HertzMindlin::Params& p, double dt) {
  engine::EngineSettings s{dt, {0.0, 0.0, 0.0}, 1e-5};
  return engine::World(s, 1, {contact::ContactModel{p, 0.0}}, {0});
}

} // namespace

TEST(HertzMindlin, ElasticForceAndStiffnessMatchHertz) {
  const auto p = params(1.0); // e = 1: no damping
  for (const double delta : {1e-7, 1e-6, 1e-5, 5e-5}) {
    const auto k = at_rest(delta);
    const auto [f, s] = contact::evaluate(p, {}, k);
    const double expected = 4.0 / 3.0 * p.e_eff * std::sqrt(k.r_eff) * std::pow(delta, 1.5);
    EXPECT_NEAR(f.normal, expected, 1e-12 * expected);
    EXPECT_NEAR(f.stiffness, 2.0 * p.e_eff * std::sqrt(k.r_eff * delta), 1e-9 * f.stiffness);
    // The stiffness is the derivative of the force.
    const double h = 1e-4 * delta;
    const double fp = contact::evaluate(p, {}, at_rest(delta + h)).first.normal;
    const double fm = contact::evaluate(p, {}, at_rest(delta - h)).first.normal;
    EXPECT_NEAR((fp - fm) / (2 * h), f.stiffness, 1e-6 * f.stiffness);
  }
}

TEST(HertzMindlin, EffectivePropertiesFollowEdemFormulas) {
  EXPECT_NEAR(contact::effective_youngs_modulus(kGlass, kGlass), 1e8 / (2 * (1 - 0.09)), 1e-3);
  EXPECT_NEAR(contact::effective_shear_modulus(kGlass, kGlass), 1e8 / (4 * 1.7 * 1.3), 1e-3);
  EXPECT_DOUBLE_EQ(contact::effective_radius(1.0, std::numeric_limits<double>::infinity()), 1.0);
  EXPECT_DOUBLE_EQ(contact::effective_radius(1.0, 1.0), 0.5);
  EXPECT_NEAR(contact::damping_beta(0.5), 0.2154537, 1e-6);
}

class Restitution : public ::testing::TestWithParam<double> {};

TEST_P(Restitution, HeadOnCollisionGivesTheCoefficient) {
  const double e = GetParam();
  auto p = params(e, 0.0);
  const double r = 5e-4, v0 = 0.5;
  // Collision time ~ 2.87 (m*^2 / (R* E*^2 v0))^(1/5); resolve it with ~2000 steps.
  const double m = 2500.0 * 4.0 / 3.0 * M_PI * r * r * r;
  const double tc =
      2.87 * std::pow((0.5 * m) * (0.5 * m) / (0.5 * r * p.e_eff * p.e_eff * 2 * v0), 0.2);
  auto w = two_body_world(p, tc / 2000);
  w.add_particle(1, {0.0, 0.0, 0.0}, r, 2500.0, 0);
  w.add_particle(2, {2 * r + 1e-7, 0.0, 0.0}, r, 2500.0, 0);
  w.particles.v[0] = {v0, 0.0, 0.0};
  w.particles.v[1] = {-v0, 0.0, 0.0};
  bool touched = false;
  for (int s = 0; s < 100000; ++s) {
    w.step();
    if (w.touching_pairs() > 0) touched = true;
    if (touched && w.touching_pairs() == 0) break;
  }
  ASSERT_TRUE(touched);
  ASSERT_EQ(w.touching_pairs(), 0u);
  const double v_after = w.particles.v[1].x - w.particles.v[0].x;
  EXPECT_NEAR(v_after / (2 * v0), e, 1e-3) << "e = " << e;
}

INSTANTIATE_TEST_SUITE_P(Edem, Restitution, ::testing::Values(0.1, 0.3, 0.5, 0.7, 0.9));

TEST(HertzMindlin, SphereOnPlaneRestsAtTheStaticHertzOverlap) {
  auto p = params(0.3, 0.5);
  const double r = 5e-4;
  engine::EngineSettings s{2e-6, {0.0, 0.0, -9.81}, 1e-5};
  engine::World w(s, 1, {contact::ContactModel{p, 0.0}}, {0});
  engine::Wall floor;
  floor.inward = {0.0, 0.0, 1.0};
  floor.set_motion({}, 0.0);
  w.add_wall(floor);
  w.add_particle(1, {0.0, 0.0, r + 1e-5}, r, 2500.0, 0);
  for (int k = 0; k < 200000; ++k) w.step();
  const double mg = w.particles.mass[0] * 9.81;
  // Wall contact: R* = R, E* as for the pair (the wall has the same material here).
  const double expected = std::pow(3.0 * mg / (4.0 * p.e_eff * std::sqrt(r)), 2.0 / 3.0);
  const double overlap = r - w.particles.x[0].z;
  EXPECT_NEAR(overlap, expected, 1e-4 * expected);
  EXPECT_LT(std::abs(w.particles.v[0].z), 1e-7);
  EXPECT_NEAR(w.walls[0].force.z, -mg, 1e-6 * mg);
}

TEST(HertzMindlin, StuckSpringUnderRigidRotationKeepsItsMagnitude) {
  const auto p = params(0.5, 10.0); // no slip
  auto k = at_rest(2e-6);
  HertzMindlin::State s;
  s.xi = {1e-7, 0.0, 0.0};
  const double f0 = norm(contact::evaluate(p, s, k).first.tangential);
  // Rotate the pair rigidly about x in 100 small steps: the normal turns, v_t at the contact is 0.
  for (int step = 1; step <= 100; ++step) {
    k.normal = rotate_about_x({0.0, 0.0, 1.0}, 0.01 * step);
    const auto [f, next] = contact::evaluate(p, s, k);
    EXPECT_NEAR(norm(f.tangential), f0, 1e-12 * f0);
    EXPECT_NEAR(dot(f.tangential, k.normal), 0.0, 1e-12 * f0);
    s = next;
  }
  // A spring rotated out of the y-z plane stays in the tangent plane and keeps its length.
  HertzMindlin::State tilted;
  tilted.xi = {0.0, 1e-7, 0.0};
  k.normal = rotate_about_x({0.0, 0.0, 1.0}, 0.3);
  const auto [f, next] = contact::evaluate(p, tilted, k);
  EXPECT_NEAR(norm(next.xi), 1e-7, 1e-19);
  EXPECT_NEAR(dot(next.xi, k.normal), 0.0, 1e-20);
}

TEST(HertzMindlin, SlidingContactSitsOnTheCoulombLimit) {
  for (const auto mode : {contact::CoulombLimit::total, contact::CoulombLimit::spring}) {
    auto p = params(0.5, 0.4);
    p.coulomb_limit = mode;
    auto k = at_rest(2e-6);
    k.v_tangential = {0.05, 0.0, 0.0};
    HertzMindlin::State s;
    for (int step = 0; step < 2000; ++step) {
      const auto [f, next] = contact::evaluate(p, s, k);
      if (step > 100) {
        EXPECT_NEAR(norm(f.tangential), 0.4 * f.normal, 1e-9 * f.normal);
      }
      if (mode == contact::CoulombLimit::total) {
        EXPECT_LE(norm(f.tangential), 0.4 * f.normal * (1 + 1e-12));
      } else { // LIGGGHTS: the limit caps the spring; damping adds on top until it slides
        const double st = 8.0 * p.g_eff * std::sqrt(k.r_eff * k.overlap);
        EXPECT_LE(st * norm(next.xi), 0.4 * f.normal * (1 + 1e-12));
      }
      EXPECT_LT(f.tangential.x, 0.0); // opposes the sliding of j relative to i
      s = next;
    }
    // The spring was reset to the limit, so reversing the slip unloads it at once.
    const auto [fr, nr] = contact::evaluate(p, s, k);
    EXPECT_NEAR(norm(fr.tangential), 0.4 * fr.normal, 1e-9 * fr.normal);
  }
}

TEST(HertzMindlin, SwappingBodiesGivesEqualAndOppositeForce) {
  const auto p = params(0.5, 0.5);
  auto k = at_rest(3e-6);
  k.normal = Vec3{0.3, -0.4, 0.866}; // not normalised exactly: fine for the symmetry check
  k.normal = k.normal * (1.0 / norm(k.normal));
  k.overlap_rate = 0.01;
  k.v_tangential = Vec3{0.02, 0.01, 0.0} - dot(Vec3{0.02, 0.01, 0.0}, k.normal) * k.normal;
  HertzMindlin::State s;
  s.xi = Vec3{1e-8, -2e-8, 0.0} - dot(Vec3{1e-8, -2e-8, 0.0}, k.normal) * k.normal;
  const auto [fij, sij] = contact::evaluate(p, s, k);
  // Seen from the other body: normal, tangential velocity and spring all flip.
  auto kj = k;
  kj.normal = -k.normal;
  kj.v_tangential = -k.v_tangential;
  HertzMindlin::State sj;
  sj.xi = -s.xi;
  const auto [fji, sji] = contact::evaluate(p, sj, kj);
  const Vec3 on_j = fij.normal * k.normal + fij.tangential;
  const Vec3 on_i = fji.normal * kj.normal + fji.tangential;
  EXPECT_NEAR(norm(on_j + on_i), 0.0, 1e-15 * norm(on_j));
  EXPECT_NEAR(norm(sij.xi + sji.xi), 0.0, 1e-22);
}

TEST(HertzMindlin, EvaluateIsAPureProbe) {
  const auto p = params();
  auto k = at_rest(2e-6);
  k.v_tangential = {0.01, 0.0, 0.0};
  const HertzMindlin::State s{{1e-8, 0.0, 0.0}};
  const auto a = contact::evaluate(p, s, k);
  const auto b = contact::evaluate(p, s, k);
  EXPECT_EQ(a.first.normal, b.first.normal);
  EXPECT_EQ(a.first.tangential, b.first.tangential);
  EXPECT_EQ(a.second.xi, b.second.xi);
  EXPECT_EQ(s.xi, (Vec3{1e-8, 0.0, 0.0}));
}

TEST(HertzMindlin, ClippingKeepsTheNormalForceCompressive) {
  auto p = params(0.1);
  p.clip_tensile = true;
  auto k = at_rest(1e-9);
  k.overlap_rate = -1.0; // separating fast: damping would pull
  EXPECT_EQ(contact::evaluate(p, {}, k).first.normal, 0.0);
  p.clip_tensile = false;
  EXPECT_LT(contact::evaluate(p, {}, k).first.normal, 0.0);
}

TEST(RollingFriction, SphereRollingOnAPlaneStopsWithoutReversing) {
  auto p = params(0.3, 0.8);
  const double r = 5e-4;
  engine::EngineSettings s{2e-6, {0.0, 0.0, -9.81}, 1e-5};
  engine::World w(s, 1, {contact::ContactModel{p, 0.05}}, {0});
  engine::Wall floor;
  floor.inward = {0.0, 0.0, 1.0};
  floor.set_motion({}, 0.0);
  w.add_wall(floor);
  w.add_particle(1, {0.0, 0.0, r - 1.2e-7}, r, 2500.0, 0);
  for (int k = 0; k < 20000; ++k) w.step(); // come to rest on the floor
  w.particles.v[0] = {0.02, 0.0, 0.0};
  w.particles.omega[0] = {0.0, 0.02 / r, 0.0}; // rolling without slip
  double last_v = 0.02;
  bool stopped = false;
  for (int k = 0; k < 400000 && !stopped; ++k) {
    w.step();
    const double v = w.particles.v[0].x;
    EXPECT_GT(v, -1e-9) << "the sphere reversed at step " << k;
    EXPECT_LE(v, last_v + 1e-9);
    last_v = v;
    stopped = v < 1e-6;
  }
  EXPECT_TRUE(stopped);
}

} // namespace tamp_tests::unit_hertz_mindlin_test
