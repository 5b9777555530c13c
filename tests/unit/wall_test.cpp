// Wall geometry and motion: plane and die-cylinder gaps, punch discs, velocity and table motion.
#include <cmath>
#include <gtest/gtest.h>

#include "engine/wall.hpp"

namespace tamp_tests::unit_wall_test {

using namespace tamp;
using engine::Wall;
using engine::WallMotion;

TEST(Wall, PlaneGapAndNormal) {
  Wall punch;
  punch.point = {0.0, 0.0, 1e-2};
  punch.inward = {0.0, 0.0, -1.0}; // particles below
  const auto g = engine::wall_gap(punch, {1e-3, 0.0, 1e-2 - 4e-4}, 5e-4);
  EXPECT_TRUE(g.touching);
  EXPECT_NEAR(g.overlap, 1e-4, 1e-15);
  EXPECT_EQ(g.normal, (Vec3{0.0, 0.0, 1.0})); // from the particle towards the wall
  EXPECT_FALSE(engine::wall_gap(punch, {0.0, 0.0, 1e-2 - 6e-4}, 5e-4).touching);
  // A punch is a disc of the die radius: nothing beyond it.
  punch.disc_radius = 5e-3;
  EXPECT_FALSE(engine::wall_gap(punch, {6e-3, 0.0, 1e-2 - 4e-4}, 5e-4).touching);
  EXPECT_TRUE(engine::wall_gap(punch, {4e-3, 0.0, 1e-2 - 4e-4}, 5e-4).touching);
}

TEST(Wall, DieCylinderGapAndNormal) {
  Wall die;
  die.shape = engine::WallShape::cylinder_inner;
  die.radius = 5e-3;
  const auto g = engine::wall_gap(die, {0.0, 4.6e-3, 1.0}, 5e-4);
  EXPECT_TRUE(g.touching);
  EXPECT_NEAR(g.overlap, 1e-4, 1e-15);
  EXPECT_NEAR(g.normal.y, 1.0, 1e-15); // outward, towards the wall
  EXPECT_FALSE(engine::wall_gap(die, {0.0, 4.4e-3, 0.0}, 5e-4).touching);
}

TEST(Wall, VelocityAndTableMotion) {
  Wall w;
  w.point.z = 0.02;
  WallMotion v;
  v.kind = WallMotion::Kind::velocity;
  v.velocity = -0.05;
  w.set_motion(v, 1.0);
  w.move_to(1.1);
  EXPECT_NEAR(w.point.z, 0.02 - 0.005, 1e-15);
  EXPECT_DOUBLE_EQ(w.speed, -0.05);

  WallMotion t;
  t.kind = WallMotion::Kind::table;
  t.table = Table1D({0.0, 0.01, 0.02}, {0.0, -1e-3, -1.5e-3});
  w.set_motion(t, 2.0);
  const double z0 = w.point.z;
  w.move_to(2.005);
  EXPECT_NEAR(w.point.z, z0 - 0.5e-3, 1e-15);
  EXPECT_NEAR(w.speed, -0.1, 1e-12);
  w.move_to(2.015);
  EXPECT_NEAR(w.point.z, z0 - 1.25e-3, 1e-15);
  EXPECT_NEAR(w.speed, -0.05, 1e-12);
  w.move_to(3.0); // past the table: stays at its last position
  EXPECT_NEAR(w.point.z, z0 - 1.5e-3, 1e-15);
  EXPECT_EQ(w.speed, 0.0);
}

TEST(Wall, DieRimIsACircleAboveTheTop) {
  Wall die;
  die.shape = engine::WallShape::cylinder_inner;
  die.radius = 5e-3;
  die.top = 0.01;
  const double r = 5e-4;
  // Below the rim: the cylinder.
  const auto inside = engine::wall_gap(die, {0.0, 4.6e-3, 0.01 - 1e-6}, r);
  EXPECT_NEAR(inside.overlap, 1e-4, 1e-12);
  // Just above it: the rim circle, continuous with the cylinder at the top.
  const auto just_above = engine::wall_gap(die, {0.0, 4.6e-3, 0.01 + 1e-9}, r);
  EXPECT_NEAR(just_above.overlap, 1e-4, 1e-9);
  // Higher: the distance to the rim point (0, R, top), along the line from the centre to it.
  const auto above = engine::wall_gap(die, {0.0, 4.6e-3, 0.01 + 2e-4}, r);
  const double dist = std::hypot(4e-4, 2e-4);
  EXPECT_TRUE(above.touching);
  EXPECT_NEAR(above.overlap, r - dist, 1e-15);
  EXPECT_NEAR(above.normal.y, 4e-4 / dist, 1e-12);
  EXPECT_NEAR(above.normal.z, -2e-4 / dist, 1e-12);
  // Out of the die, wider than it, clear of the rim: no contact; nor far above it.
  EXPECT_FALSE(engine::wall_gap(die, {0.0, 6e-3, 0.01 + 6e-4}, r).touching);
  EXPECT_FALSE(engine::wall_gap(die, {0.0, 4.6e-3, 0.02}, r).touching);
}

TEST(Wall, MovesAlongItsAxis) {
  // A platen of a diametral test: a plane facing -x that moves along x.
  Wall platen;
  platen.point = {4e-3, 1e-3, 2e-3};
  platen.inward = {-1.0, 0.0, 0.0};
  platen.axis = {1.0, 0.0, 0.0};
  WallMotion v;
  v.kind = WallMotion::Kind::velocity;
  v.velocity = -0.02;
  platen.set_motion(v, 0.5);
  platen.move_to(0.55);
  EXPECT_NEAR(platen.point.x, 4e-3 - 1e-3, 1e-15);
  EXPECT_EQ(platen.point.y, 1e-3); // the other coordinates stay
  EXPECT_EQ(platen.point.z, 2e-3);
  EXPECT_EQ(platen.velocity(), (Vec3{-0.02, 0.0, 0.0}));
  const auto g = engine::wall_gap(platen, {2.6e-3, 0.0, 0.0}, 5e-4);
  EXPECT_NEAR(g.overlap, 1e-4, 1e-15);
  EXPECT_EQ(g.normal, (Vec3{1.0, 0.0, 0.0}));
}

} // namespace tamp_tests::unit_wall_test
