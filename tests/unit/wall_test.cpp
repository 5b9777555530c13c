// Wall geometry and motion: plane and die-cylinder gaps, punch discs, velocity and table motion.
#include <gtest/gtest.h>

#include "engine/wall.hpp"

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
  EXPECT_DOUBLE_EQ(w.vz, -0.05);

  WallMotion t;
  t.kind = WallMotion::Kind::table;
  t.table = Table1D({0.0, 0.01, 0.02}, {0.0, -1e-3, -1.5e-3});
  w.set_motion(t, 2.0);
  const double z0 = w.point.z;
  w.move_to(2.005);
  EXPECT_NEAR(w.point.z, z0 - 0.5e-3, 1e-15);
  EXPECT_NEAR(w.vz, -0.1, 1e-12);
  w.move_to(2.015);
  EXPECT_NEAR(w.point.z, z0 - 1.25e-3, 1e-15);
  EXPECT_NEAR(w.vz, -0.05, 1e-12);
  w.move_to(3.0); // past the table: stays at its last position
  EXPECT_NEAR(w.point.z, z0 - 1.5e-3, 1e-15);
  EXPECT_EQ(w.vz, 0.0);
}
