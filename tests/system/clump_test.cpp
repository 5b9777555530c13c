// Rigid clumps in the engine: a tilted pair dropped on the punch tips over and comes to rest lying
// flat with its weight on the punch; a bed of clumps from the case file is filled without overlaps,
// settles and is pressed with every clump rigid and no contact inside a clump, its mass per class
// as resolved; a checkpoint of clumps continues bit for bit.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>

#include "analysis/measurements.hpp"
#include "io/case_file.hpp"
#include "support/die_setup.hpp"

namespace tamp_tests::system_clump_test {

using namespace tamp;

namespace {

const std::string kCase = std::string(TAMP_TEST_DATA) + "/clump_die.toml";

} // namespace

TEST(Clumps, ATiltedPairTipsOverAndRestsFlatOnThePunch) {
  const io::Model model = io::load_case(kCase);
  analysis::DieWalls die;
  engine::World world = process::build_world(model, die);
  const auto spec = model.powder.clump_shape.at_size(1e-3);
  // The pair's axis (its first principal axis) tilted 30 degrees from the vertical, its lower
  // sphere just above the punch.
  const engine::Quaternion q = engine::rotation({0.0, 1.0, 0.0}, M_PI / 2 - M_PI / 6);
  const Vec3 axis = engine::rotate(q, {1.0, 0.0, 0.0});
  const double half = norm(spec.offsets[0]), r = spec.radii[0];
  const double rho = model.materials[model.powder.material].elastic.density;
  world.add_clump(1, {0.0, 0.0, r + half * std::abs(axis.z) + 1e-5}, q, spec, rho,
                  model.powder.material);
  ASSERT_EQ(world.particles.size(), 2u);
  ASSERT_EQ(world.bodies().size(), 1u);
  const double separation = norm(world.particles.x[1] - world.particles.x[0]);
  for (int s = 0; s < 120000 && world.time() < 0.3; ++s) world.step();
  const auto& p = world.particles;
  std::printf("tilted pair after %.3g s: member heights %.4g and %.4g mm (radius %.4g mm), "
              "punch force %.5g x weight\n",
              world.time(), p.x[0].z * 1e3, p.x[1].z * 1e3, r * 1e3,
              -world.walls[die.lower].force.z / (rho * spec.volume * 9.81));
  // Both spheres on the punch: lying flat.
  EXPECT_NEAR(p.x[0].z, r, 0.01 * r);
  EXPECT_NEAR(p.x[1].z, r, 0.01 * r);
  // Rigid: the members keep their distance.
  EXPECT_NEAR(norm(p.x[1] - p.x[0]), separation, 1e-9 * separation);
  // At rest, the punch carries the clump's weight (its union's mass, not twice a member's).
  EXPECT_NEAR(-world.walls[die.lower].force.z, rho * spec.volume * 9.81,
              0.01 * rho * spec.volume * 9.81);
  EXPECT_LT(world.kinetic_energy(), 1e-6 * rho * spec.volume * 9.81 * r);
}

TEST(ClumpsSlow, ABedOfClumpsFillsSettlesAndPressesRigidly) {
  const io::Model model = io::load_case(kCase);
  ASSERT_EQ(model.powder.clump.size(), 2u);
  test::StageRunner r(model);
  r.run(0);
  const auto& p = r.world.particles;
  ASSERT_EQ(r.world.bodies().size(), 200u);
  ASSERT_EQ(p.size(), 400u);
  // No two clumps overlap after the fill (their members are clear of each other's).
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j)
      if (p.body[i] != p.body[j]) {
        ASSERT_GE(norm(p.x[j] - p.x[i]), p.radius[i] + p.radius[j]);
      }
  // The solid volume is the clumps' (their overlap counted once), as the case resolved it.
  EXPECT_NEAR(analysis::solid_volume(p) / powder::total_volume(model.powder.classes), 1.0, 1e-9);
  const double separation = 2.0 * norm(model.powder.clump_shape.offsets[0]) * 1e-3;
  r.run(1), r.run(2); // settle, press
  const double upper = r.world.walls[r.die.upper].force.z;
  EXPECT_GT(upper / r.die.punch_area(), 0.29e6);
  const auto& c = r.world.contacts();
  std::size_t inside = 0;
  for (std::size_t k = 0; k < c.size(); ++k) inside += p.body[c.pairs[k].i] == p.body[c.pairs[k].j];
  EXPECT_EQ(inside, 0u); // no candidate pair within a clump
  double worst = 0.0;
  for (std::size_t b = 0; b < r.world.bodies().size(); ++b) {
    const auto& bodies = r.world.bodies();
    const Vec3 a = p.x[bodies.slot[bodies.first[b]]], z = p.x[bodies.slot[bodies.first[b] + 1]];
    worst = std::max(worst, std::abs(norm(z - a) / separation - 1.0));
  }
  EXPECT_LT(worst, 1e-9);
  const analysis::Measurements m = analysis::measure(r.world, r.die, analysis::solid_volume(p));
  std::printf("clump bed at 0.3 MPa: relative density %.4f, coordination %.3f per sphere\n",
              m.relative_density, m.coordination);
  EXPECT_GT(m.relative_density, 0.45);
  EXPECT_LT(m.relative_density, 0.75);
}

TEST(Clumps, ACheckpointOfClumpsContinuesBitForBit) {
  const io::Model model = io::load_case(kCase);
  test::StageRunner a(model);
  a.run(0);
  for (int s = 0; s < 3000; ++s) a.world.step(); // falling, colliding, turning
  BinaryWriter out;
  a.world.save(out);
  analysis::DieWalls die;
  engine::World b = process::build_world(model, die);
  BinaryReader in(out.data(), "clumps");
  b.load(in);
  EXPECT_TRUE(in.at_end());
  for (int s = 0; s < 2000; ++s) a.world.step(), b.step();
  for (std::size_t i = 0; i < b.particles.size(); ++i) {
    ASSERT_EQ(a.world.particles.x[i], b.particles.x[i]) << i;
    ASSERT_EQ(a.world.particles.omega[i], b.particles.omega[i]) << i;
  }
}

} // namespace tamp_tests::system_clump_test
