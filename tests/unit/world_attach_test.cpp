// Particles glued to a wall (World::attach, the tensile test's layers): they move with the wall
// and no longer meet it, while the wall goes on holding back every other particle.
#include <gtest/gtest.h>

#include "engine/world.hpp"
#include "support/hertz_mindlin_world.hpp"

namespace tamp_tests::unit_world_attach_test {

using namespace tamp;

namespace {

constexpr double kRadius = 5e-4;

engine::World world_with_a_floor() {
  engine::EngineSettings s;
  s.dt = 2e-6;
  s.skin = 1e-4;
  s.gravity = {0.0, 0.0, -9.81};
  engine::World w = test::hertz_mindlin_world(s, 0.3);
  engine::Wall floor; // z = 0, the particles above
  floor.name = "floor";
  floor.motion.base = floor.point;
  w.add_wall(floor);
  return w;
}

} // namespace

TEST(WorldAttach, AGluedParticleNoLongerMeetsItsWall) {
  engine::World w = world_with_a_floor();
  w.add_particle(0, {0.0, 0.0, 0.9 * kRadius}, kRadius, 2500.0, 0); // pressed into the floor
  w.step();
  ASSERT_EQ(w.walls[0].contacts, 1u);
  w.attach({0}, 0);
  const double glued_at = w.particles.x[0].z;
  for (int k = 0; k < 10; ++k) w.step();
  EXPECT_EQ(w.walls[0].contacts, 0u);
  EXPECT_EQ(w.walls[0].force.z, 0.0);
  EXPECT_EQ(w.particles.x[0].z, glued_at); // moves with the floor, at rest
}

TEST(WorldAttach, TheWallStillHoldsBackTheOthers) {
  // A free sphere falls onto the floor beside a glued one: it lands on the floor, which it
  // pushes, and comes to rest on it instead of passing through.
  engine::World w = world_with_a_floor();
  w.add_particle(0, {0.0, 0.0, kRadius}, kRadius, 2500.0, 0);
  w.add_particle(1, {4.0 * kRadius, 0.0, 1.05 * kRadius}, kRadius, 2500.0, 0);
  w.attach({0}, 0);
  for (int k = 0; k < 50000; ++k) w.step(); // 0.1 s
  EXPECT_GT(w.particles.x[1].z, 0.95 * kRadius);
  EXPECT_LT(w.particles.x[1].z, kRadius);
  EXPECT_EQ(w.walls[0].contacts, 1u);
  EXPECT_LT(w.walls[0].force.z, 0.0); // the free sphere's weight on the floor (force on the wall)
}

} // namespace tamp_tests::unit_world_attach_test
