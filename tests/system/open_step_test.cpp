// World::advance() leaves a step's closing half kick to the next step's pass over the particles
// (engine/world.hpp): the same bits as step() after step(), whatever is read in between through
// the World's own functions, and the readers that need the closed step refuse an open one.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>

#include <fmt/format.h>
#include <omp.h>

#include "core/binary_stream.hpp"
#include "core/diagnostics.hpp"
#include "engine/world.hpp"
#include "io/case_file.hpp"
#include "support/die_setup.hpp"
#include "support/same_bits.hpp"

namespace tamp_tests::system_open_step_test {

using namespace tamp;

namespace {

constexpr int kSteps = 12000;

// small_die.toml with a velocity cap that the falling fill reaches.
io::Model capped_die() {
  const std::string text = test::replaced(test::test_data("small_die.toml"), "time_step = \"auto\"",
                                          "time_step = \"auto\"\nvelocity_cap = \"0.05 m/s\"");
  return io::parse_case(text, "small_die.toml", "");
}

::testing::AssertionResult same_state(const engine::World& a, const engine::World& b) {
  const auto& p = a.particles;
  const auto& q = b.particles;
  if (p.size() != q.size()) return ::testing::AssertionFailure() << "particle counts differ";
  auto same = [](const Vec3& u, const Vec3& w) {
    return test::same_bits(u.x, w.x) && test::same_bits(u.y, w.y) && test::same_bits(u.z, w.z);
  };
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.id[i] != q.id[i] || !same(p.x[i], q.x[i]) || !same(p.v[i], q.v[i]) ||
        !same(p.omega[i], q.omega[i]) || !same(p.force[i], q.force[i]) ||
        !same(p.torque[i], q.torque[i]))
      return ::testing::AssertionFailure()
             << "particle id " << p.id[i] << " (slot " << i << ") differs";
  return ::testing::AssertionSuccess();
}

} // namespace

TEST(OpenStep, AdvanceGivesTheBitsOfStepWithCapsAndRebuilds) {
  const io::Model model = capped_die();
  test::StageRunner r(model);
  r.run(0); // the fill: the spheres start to fall
  r.world.ensure_forces();
  engine::World stepped = r.world, advanced = r.world;
  std::size_t capped_stepped = 0, capped_advanced = 0;
  for (int k = 1; k <= kSteps; ++k) {
    stepped.step();
    capped_stepped += stepped.capped_particles();
    // Advancing from an open step closes it: its caps (and speed) are then the step before's.
    const bool closes_one = advanced.step_open();
    advanced.advance();
    EXPECT_TRUE(advanced.step_open());
    if (closes_one) capped_advanced += advanced.capped_particles();
    if (k % 2000 == 0) {
      // Read while open: the kinetic energy closes the step on copies of the velocities.
      EXPECT_TRUE(test::same_bits(stepped.kinetic_energy(), advanced.kinetic_energy())) << k;
      EXPECT_THROW((void)advanced.pair_forces(), std::logic_error);
      BinaryWriter out;
      EXPECT_THROW(advanced.save(out), std::logic_error);
    }
    if (k % 4000 == 0) { // closed now and then, as the outputs do, and advanced again
      advanced.finish_step();
      capped_advanced += advanced.capped_particles();
      EXPECT_FALSE(advanced.step_open());
      ASSERT_TRUE(same_state(stepped, advanced)) << "after step " << k;
      EXPECT_EQ(stepped.capped_particles(), advanced.capped_particles());
    }
  }
  EXPECT_GT(stepped.rebuilds(), 21); // the particles were re-ordered between the kicks
  EXPECT_GT(capped_stepped, 100u);   // the cap acted on the fused pass
  EXPECT_EQ(capped_advanced, capped_stepped);
}

TEST(OpenStep, OneAndTwoThreadsGiveTheSameBits) {
  // 600 spheres: above the parallel loops' threshold (engine::kParallelMin), which the 400 of
  // small_die.toml are not.
  const std::string text = test::replaced(
      test::replaced(test::test_data("small_die.toml"), "count = 400", "count = 600"),
      "time_step = \"auto\"", "time_step = \"auto\"\nvelocity_cap = \"0.05 m/s\"");
  const io::Model model = io::parse_case(text, "small_die.toml", "");
  test::StageRunner r(model);
  r.run(0);
  r.world.ensure_forces();
  ASSERT_GT(r.world.particles.size(), engine::kParallelMin);
  engine::World one = r.world, two = r.world;
  const int threads = omp_get_max_threads();
  std::size_t capped_one = 0, capped_two = 0;
  for (int k = 0; k < 3000; ++k) {
    omp_set_num_threads(1);
    one.advance();
    capped_one += one.capped_particles();
    omp_set_num_threads(2);
    two.advance();
    capped_two += two.capped_particles();
  }
  one.finish_step();
  two.finish_step();
  omp_set_num_threads(threads);
  EXPECT_TRUE(same_state(one, two));
  EXPECT_GT(capped_one, 0u);
  EXPECT_EQ(capped_one + one.capped_particles(), capped_two + two.capped_particles());
}

// The thread count chosen by timing (engine/thread_count_choice.hpp), here probed at every step
// so that it switches between one and two threads every few steps, on a settled bed under the
// punch (enough candidate pairs for the pair stage's two threads): the same bits as one thread.
TEST(OpenStep, AThreadCountThatChangesBetweenStepsGivesTheSameBits) {
  const std::string text =
      test::replaced(test::test_data("small_die.toml"), "count = 400", "count = 600");
  const io::Model model = io::parse_case(text, "small_die.toml", "");
  test::StageRunner r(model);
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  r.run(0);
  r.run(1);
  auto press = process::make_stage(model.stages[2]);
  r.ctx.stage_start = r.world.time();
  press->begin(r.ctx); // the punch moves: the copies press as it would
  r.world.ensure_forces();
  ASSERT_GT(r.world.contacts().size(), engine::kParallelMin);
  engine::World one = r.world, chosen = r.world;
  engine::ThreadChoiceSettings every_step;
  every_step.window_seconds = 0.0;
  every_step.window_steps = 1;
  every_step.rounds = 1;
  every_step.first_hold_seconds = every_step.longest_hold_seconds = 0.0;
  every_step.hold_per_probe = 0.0;
  chosen.choose_threads(2, every_step);
  const std::int64_t rebuilds_before = one.rebuilds();
  for (int k = 0; k < 4000; ++k) {
    omp_set_num_threads(1);
    one.advance();
    chosen.advance(); // sets its own count
  }
  one.finish_step();
  chosen.finish_step();
  omp_set_num_threads(threads);
  const auto& steps_on = chosen.thread_choice()->steps_on();
  EXPECT_GT(steps_on[0], 1000); // both counts ran, switching all along
  EXPECT_GT(steps_on[1], 1000);
  EXPECT_GT(one.rebuilds() - rebuilds_before, 5); // across new lists and orders too
  EXPECT_GT(one.touching_pairs(), 600u);
  EXPECT_TRUE(same_state(one, chosen));
}

TEST(OpenStep, AddingAParticleClosesTheStepFirst) {
  const io::Model model = capped_die();
  test::StageRunner r(model);
  r.run(0);
  r.world.ensure_forces();
  engine::World stepped = r.world, advanced = r.world;
  const double rho = model.materials[model.powder.material].elastic.density;
  for (int k = 0; k < 200; ++k) stepped.step(), advanced.advance();
  stepped.add_particle(100000, {0.0, 0.0, 0.035}, 0.5e-3, rho, model.powder.material);
  advanced.add_particle(100000, {0.0, 0.0, 0.035}, 0.5e-3, rho, model.powder.material);
  EXPECT_FALSE(advanced.step_open());
  for (int k = 0; k < 200; ++k) stepped.step(), advanced.advance();
  advanced.finish_step();
  EXPECT_TRUE(same_state(stepped, advanced));
}

TEST(OpenStep, ASpeedFailureNamesTheSpeedOfTheStepItReports) {
  // No cap: the fill falls past 5 cm/s. The check sees the step before's speeds (one step late);
  // its message gives the speed at the full step of the time and positions it reports.
  const io::Model model = io::parse_case(test::test_data("small_die.toml"), "small_die.toml", "");
  test::StageRunner r(model);
  r.run(0);
  engine::World& world = r.world;
  world.ensure_forces();
  constexpr double kLimit = 0.05;
  std::string what;
  try {
    for (int k = 0; k < 100000; ++k) {
      world.advance();
      world.check_stability(10.0, kLimit);
    }
  } catch (const RunError& e) {
    what = e.what();
  }
  ASSERT_NE(what.find("simulation.max_speed"), std::string::npos) << what;
  world.finish_step();
  std::size_t fastest = 0;
  for (std::size_t i = 0; i < world.particles.size(); ++i)
    if (norm2(world.particles.v[i]) > norm2(world.particles.v[fastest])) fastest = i;
  const double speed = std::sqrt(norm2(world.particles.v[fastest]));
  EXPECT_GE(speed, kLimit);
  EXPECT_NE(
      what.find(fmt::format("particle {} moves at {:.3g} m/s", world.particles.id[fastest], speed)),
      std::string::npos)
      << what;
}

} // namespace tamp_tests::system_open_step_test
