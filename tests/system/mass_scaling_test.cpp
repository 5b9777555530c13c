// Quasi-static acceleration (seed 004): mass scaling multiplies the particles' inertia but not
// their weight, and scales the automatic time step by its square root; the velocity cap bounds
// every particle's speed; the inertial number of a press is in the time series.
#include <cmath>
#include <gtest/gtest.h>
#include <string>

#include "analysis/measurements.hpp"
#include "io/case_file.hpp"
#include "process/simulation.hpp"
#include "support/die_setup.hpp"

namespace tamp_tests::system_mass_scaling_test {

using namespace tamp;

namespace {

io::Model small_die(const std::string& simulation_extra) {
  std::string text = test::read_text(std::string(TAMP_TEST_DATA) + "/small_die.toml");
  const std::string key = "time_step = \"auto\"";
  text.replace(text.find(key), key.size(), key + "\n" + simulation_extra);
  return io::parse_case(text, "small_die.toml", "");
}

} // namespace

TEST(MassScaling, InertiaScaledWeightRealTimeStepBySquareRoot) {
  const io::Model plain = small_die("");
  const io::Model scaled = small_die("mass_scaling = 1e4");
  EXPECT_NEAR(scaled.simulation.dt / plain.simulation.dt, 100.0, 1e-9);

  analysis::DieWalls die;
  engine::World world = process::build_world(scaled, die);
  const double r = 0.5e-3, rho = scaled.materials[scaled.powder.material].elastic.density;
  const double real_mass = rho * 4.0 / 3.0 * M_PI * r * r * r;
  world.add_particle(1, {0.0, 0.0, 2.0 * r}, r, rho, scaled.powder.material);
  EXPECT_NEAR(world.particles.mass[0], 1e4 * real_mass, 1e-12 * real_mass * 1e4);

  // Free fall: g / 1e4, since gravity pulls on the real mass.
  const double dt = scaled.simulation.dt;
  world.ensure_forces();
  for (int k = 0; k < 10; ++k) world.step();
  EXPECT_NEAR(world.particles.v[0].z, -9.81e-4 * 10.0 * dt, 1e-9 * 9.81e-4 * 10.0 * dt);

  // At rest on the lower punch, the punch carries the real weight.
  for (int k = 0; k < 400000 && std::abs(world.walls[die.lower].force.z) < 1e-30; ++k) world.step();
  for (int k = 0; k < 200000; ++k) world.step();
  EXPECT_NEAR(-world.walls[die.lower].force.z, real_mass * 9.81, 0.02 * real_mass * 9.81);
}

TEST(MassScaling, VelocityCapBoundsEverySpeed) {
  const io::Model model = small_die("velocity_cap = \"0.05 m/s\"");
  analysis::DieWalls die;
  engine::World world = process::build_world(model, die);
  const double rho = model.materials[model.powder.material].elastic.density;
  world.add_particle(1, {0.0, 0.0, 0.02}, 0.5e-3, rho, model.powder.material);
  world.ensure_forces();
  std::size_t capped_steps = 0;
  for (int k = 0; k < 20000; ++k) {
    world.step();
    EXPECT_LE(std::sqrt(norm2(world.particles.v[0])), 0.05 * (1.0 + 1e-12));
    capped_steps += world.capped_particles();
  }
  EXPECT_GT(capped_steps, 0u); // the fall reached the cap (free fall would pass 0.05 m/s in 5 ms)
}

TEST(MassScalingSlow, InertialNumberOfAPressIsSmallAndPositive) {
  const io::Model model = small_die("");
  test::StageRunner r(model);
  const engine::World& world = r.world;
  const analysis::DieWalls& die = r.die;
  analysis::Measurements m;
  r.run(0), r.run(1); // fill, settle
  r.run(2, [&] {      // press
    // Half-way up the press (the punch still moving): 50 mm/s into a ~9 mm bed of 1 mm spheres.
    if (m.time == 0.0 && world.walls[die.upper].force.z / die.punch_area() > 0.15e6)
      m = analysis::measure(world, die, analysis::solid_volume(world.particles));
  });
  ASSERT_GT(m.time, 0.0);
  const double expected = 0.05 / m.bed_height * 1e-3 * std::sqrt(2500.0 / m.upper_pressure);
  EXPECT_NEAR(m.inertial_number, expected, 0.05 * expected);
  EXPECT_LT(m.inertial_number, 1e-2);
}

TEST(AttachedParticles, MoveWithTheirWallAndReportTheBedsForce) {
  // Two touching spheres on the axis; the upper one glued to the upper punch, which rises.
  const io::Model model = small_die("gravity = [0.0, 0.0, 0.0]");
  analysis::DieWalls die;
  engine::World world = process::build_world(model, die);
  const double rho = model.materials[model.powder.material].elastic.density, r = 0.5e-3;
  world.add_particle(1, {0.0, 0.0, r}, r, rho, model.powder.material);
  world.add_particle(2, {0.0, 0.0, 3.0 * r - 1e-6}, r, rho, model.powder.material); // 1 um overlap
  engine::Wall& punch = world.walls[die.upper];
  punch.point.z = 4.0 * r;
  punch.active = false;
  engine::WallMotion up;
  up.kind = engine::WallMotion::Kind::velocity;
  up.velocity = 0.01;
  punch.set_motion(up, 0.0);
  world.attach({1}, die.upper);
  world.ensure_forces();
  // The overlap pushes the glued sphere up: the bed's force on it is +z, the Hertz force.
  EXPECT_GT(world.attached_force(die.upper).z, 0.0);
  const double z0 = world.particles.x[1].z;
  for (int k = 0; k < 100; ++k) world.step();
  EXPECT_NEAR(world.particles.x[1].z - z0, 0.01 * 100 * world.dt(), 1e-12);
  EXPECT_EQ(world.particles.v[1], (Vec3{0.0, 0.0, 0.01}));
  EXPECT_EQ(world.particles.omega[1], Vec3{});
}

} // namespace tamp_tests::system_mass_scaling_test
