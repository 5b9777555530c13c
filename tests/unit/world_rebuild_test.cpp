// When the engine rebuilds its candidate pairs: as soon as a particle has moved more than half
// the skin since the last build. The drift measures the displacements as it moves the particles;
// with attached particles, which move after it, a pass of their own does.
#include <gtest/gtest.h>

#include "engine/world.hpp"
#include "support/hertz_mindlin_world.hpp"

namespace tamp_tests::unit_world_rebuild_test {

using namespace tamp;

namespace {

engine::World free_world() {
  engine::EngineSettings s;
  s.dt = 1e-5;
  s.skin = 1e-4;
  return test::hertz_mindlin_world(s, 0.5);
}

// Two spheres far apart, one of them moving at a speed that covers half the skin in 3.5 steps:
// after the first build, a rebuild every 4 steps.
void add_mover(engine::World& w, double speed_sign) {
  w.add_particle(0, {0.0, 0.0, 0.0}, 1e-4, 2500.0, 0);
  w.add_particle(1, {0.05, 0.0, 0.0}, 1e-4, 2500.0, 0);
  const double speed = 0.5 * 1e-4 / (3.5 * 1e-5);
  w.particles.v[1] = {0.0, speed_sign * speed, 0.0};
}

} // namespace

TEST(WorldRebuild, AfterAParticleMovedMoreThanHalfTheSkin) {
  for (const double sign : {1.0, -1.0}) {
    engine::World w = free_world();
    add_mover(w, sign);
    for (int k = 0; k < 3; ++k) w.step();
    EXPECT_EQ(w.rebuilds(), 1); // the first build only: 3 steps are 0.86 of half the skin
    w.step();
    EXPECT_EQ(w.rebuilds(), 2);
    for (int k = 0; k < 36; ++k) w.step();
    EXPECT_EQ(w.rebuilds(), 11);
  }
}

TEST(WorldRebuild, WithAnAttachedParticleTheSameSteps) {
  // An attached particle far from the others, on a wall at rest: the displacements are measured
  // after the drift instead of in it, with the same outcome.
  engine::World w = free_world();
  add_mover(w, 1.0);
  engine::Wall floor;
  floor.name = "floor";
  floor.point = {0.0, 0.0, -1.0};
  floor.motion.base = floor.point; // at rest there
  w.add_wall(floor);
  w.add_particle(2, {-0.05, 0.0, 0.0}, 1e-4, 2500.0, 0);
  w.attach({2}, 0);
  for (int k = 0; k < 3; ++k) w.step();
  EXPECT_EQ(w.rebuilds(), 1);
  w.step();
  EXPECT_EQ(w.rebuilds(), 2);
  for (int k = 0; k < 36; ++k) w.step();
  EXPECT_EQ(w.rebuilds(), 11);
}

} // namespace tamp_tests::unit_world_rebuild_test
