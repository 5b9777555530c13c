// When the engine rebuilds its candidate pairs: as soon as the two largest displacements since
// the last build add up to more than the skin (engine/largest_drifts.hpp), and no later: no
// contact is missed. The drift measures the displacements as it moves the particles; with
// attached particles, which move after it, a pass of their own does.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "engine/largest_drifts.hpp"
#include "engine/world.hpp"
#include "support/hertz_mindlin_world.hpp"

namespace tamp_tests::unit_world_rebuild_test {

using namespace tamp;

namespace {

constexpr double kSkin = 1e-4, kDt = 1e-5;

engine::World free_world(double skin = kSkin) {
  engine::EngineSettings s;
  s.dt = kDt;
  s.skin = skin;
  return test::hertz_mindlin_world(s, 0.5);
}

// A speed that covers the skin in 3.5 steps.
constexpr double kFast = kSkin / (3.5 * kDt);

// Two spheres far apart, one of them moving at `speed`: it alone sets the rebuilds.
void add_mover(engine::World& w, double speed) {
  w.add_particle(0, {0.0, 0.0, 0.0}, 1e-4, 2500.0, 0);
  w.add_particle(1, {0.05, 0.0, 0.0}, 1e-4, 2500.0, 0);
  w.particles.v[1] = {0.0, speed, 0.0};
}

} // namespace

TEST(LargestDrifts, KeepsTheTwoLargestInAnyOrder) {
  engine::LargestDrifts a, b;
  for (const double d2 : {1.0, 9.0, 4.0, 9.0, 0.0}) a.add(d2);
  for (const double d2 : {0.0, 9.0, 9.0, 1.0, 4.0}) b.add(d2);
  EXPECT_EQ(a.first, 9.0);
  EXPECT_EQ(a.second, 9.0); // a value twice is both
  EXPECT_EQ(b.first, a.first);
  EXPECT_EQ(b.second, a.second);
  engine::LargestDrifts c, d; // split between two "threads", merged either way
  c.add(4.0), c.add(1.0);
  d.add(2.0), d.add(3.0);
  engine::LargestDrifts cd = c, dc = d;
  cd.merge(d), dc.merge(c);
  EXPECT_EQ(cd.first, 4.0);
  EXPECT_EQ(cd.second, 3.0);
  EXPECT_EQ(dc.first, 4.0);
  EXPECT_EQ(dc.second, 3.0);
  EXPECT_EQ(cd.largest(), 2.0);
}

TEST(LargestDrifts, ExceedTheSkinByTheSumOfTheirLengths) {
  engine::LargestDrifts d;
  d.add(0.36), d.add(0.16); // 0.6 + 0.4
  EXPECT_FALSE(d.exceed(1.0));
  EXPECT_TRUE(d.exceed(0.99));
  engine::LargestDrifts alone; // one particle may go a whole skin
  alone.add(0.81);
  EXPECT_FALSE(alone.exceed(1.0));
  engine::LargestDrifts lost; // a NaN position forces the build that reports it
  lost.add(0.01), lost.add(std::numeric_limits<double>::quiet_NaN()), lost.add(0.02);
  EXPECT_TRUE(lost.exceed(1.0));
}

TEST(WorldRebuild, AfterOneParticleMovedTheSkin) {
  for (const double sign : {1.0, -1.0}) {
    engine::World w = free_world();
    add_mover(w, sign * kFast);
    for (int k = 0; k < 3; ++k) w.step();
    EXPECT_EQ(w.rebuilds(), 1); // the first build only: 3 steps are 0.86 of the skin
    w.step();
    EXPECT_EQ(w.rebuilds(), 2);
    for (int k = 0; k < 36; ++k) w.step();
    EXPECT_EQ(w.rebuilds(), 11);
  }
}

TEST(WorldRebuild, AfterTwoParticlesMovedTheSkinBetweenThem) {
  // The mover as above, and a second at a third of its speed: 0.86 + 0.29 skins after 3 steps.
  engine::World w = free_world();
  add_mover(w, kFast);
  w.particles.v[0] = {0.0, 0.0, -kFast / 3.0};
  for (int k = 0; k < 2; ++k) w.step();
  EXPECT_EQ(w.rebuilds(), 1); // 0.57 + 0.19
  w.step();
  EXPECT_EQ(w.rebuilds(), 2);
  for (int k = 0; k < 36; ++k) w.step();
  EXPECT_EQ(w.rebuilds(), 14); // at steps 3, 6, ..., 39
}

TEST(WorldRebuild, WithAnAttachedParticleTheSameSteps) {
  // An attached particle far from the others, on a wall at rest: the displacements are measured
  // after the drift instead of in it, with the same outcome.
  engine::World w = free_world();
  add_mover(w, kFast);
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

TEST(WorldRebuild, TwoSpheresRushingTogetherMeetOnTime) {
  // Head-on at the speed above each, from a gap of 1.02 skins: left out of the first lists, they
  // close the skin between them in under 2 steps and touch at step 2 (gap 1.02 - 4/3.5 < 0).
  // A world whose skin lists them from the start must see the same contact, step by step.
  const auto run = [](double skin, int steps) {
    engine::World w = free_world(skin);
    const double r = 1e-4, gap = 1.02 * kSkin;
    w.add_particle(0, {0.0, 0.0, 0.0}, r, 2500.0, 0);
    w.add_particle(1, {2.0 * r + gap, 0.0, 0.0}, r, 2500.0, 0);
    w.add_particle(2, {0.05, 0.05, 0.0}, r, 2500.0, 0); // a bystander
    w.particles.v[0] = {kFast, 0.0, 0.0};
    w.particles.v[1] = {-kFast, 0.0, 0.0};
    std::vector<std::size_t> touching;
    std::vector<double> position;
    for (int k = 0; k < steps; ++k) {
      w.step();
      touching.push_back(w.touching_pairs());
      for (std::size_t i = 0; i < w.particles.size(); ++i)
        if (w.particles.id[i] == 0) position.push_back(w.particles.x[i].x);
    }
    return std::pair{touching, position};
  };
  const auto [touching, x0] = run(kSkin, 6);
  const auto [listed_touching, listed_x0] = run(100.0 * kSkin, 6);
  EXPECT_EQ(touching[0], 0u);
  EXPECT_EQ(touching[1], 1u); // in contact at step 2
  EXPECT_EQ(touching, listed_touching);
  for (std::size_t k = 0; k < x0.size(); ++k)
    EXPECT_NEAR(x0[k], listed_x0[k], 1e-15) << "step " << k + 1;
}

TEST(WorldRebuild, ASphereAndARisingFloorMeetOnTime) {
  // The sphere falls at the speed above from 1.02 skins over a floor that rises 0.3 skins a step:
  // left off the floor's first list, it touches at step 2 (gap 1.02 - 2 (0.29 + 0.3) < 0), before
  // either move alone reaches a skin. The floor's list is renewed when the two add up to a skin.
  const auto run = [](double skin) {
    engine::World w = free_world(skin);
    engine::Wall floor;
    floor.name = "floor";
    floor.motion.kind = engine::WallMotion::Kind::velocity;
    floor.motion.velocity = 0.3 * kSkin / kDt;
    w.add_wall(floor);
    const double r = 1e-4;
    w.add_particle(0, {0.0, 0.0, r + 1.02 * kSkin}, r, 2500.0, 0);
    w.add_particle(1, {0.05, 0.05, 0.01}, r, 2500.0, 0); // a bystander
    w.particles.v[0] = {0.0, 0.0, -kFast};
    std::vector<std::size_t> touching;
    for (int k = 0; k < 5; ++k) {
      w.step();
      touching.push_back(w.walls[0].contacts);
    }
    return touching;
  };
  const std::vector<std::size_t> touching = run(kSkin);
  EXPECT_EQ(touching[0], 0u);
  EXPECT_EQ(touching[1], 1u);
  EXPECT_EQ(touching, run(100.0 * kSkin));
}

} // namespace tamp_tests::unit_world_rebuild_test
