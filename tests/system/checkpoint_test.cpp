// A world saved and loaded continues bit for bit, and a damaged checkpoint stream is refused.
#include <gtest/gtest.h>

#include "support/die_setup.hpp"

#include "io/case_file.hpp"
#include "process/simulation.hpp"
#include "process/stage.hpp"

namespace tamp_tests::system_checkpoint_test {

using namespace tamp;

namespace {

const std::string kCase = std::string(TAMP_TEST_DATA) + "/small_die.toml";

engine::World filled_world(const io::Model& model) {
  analysis::DieWalls die;
  engine::World world = test::filled_world(model, die);
  for (int s = 0; s < 3000; ++s) world.step(); // falling, colliding, with rebuilds
  return world;
}

} // namespace

TEST(WorldCheckpoint, SaveAndLoadContinueBitForBit) {
  const io::Model model = io::load_case(kCase);
  engine::World a = filled_world(model);
  BinaryWriter out;
  a.save(out);

  analysis::DieWalls die;
  engine::World b = process::build_world(model, die);
  BinaryReader in(out.data(), "test");
  b.load(in);
  EXPECT_TRUE(in.at_end());
  for (int s = 0; s < 2000; ++s) {
    a.step();
    b.step();
  }
  ASSERT_EQ(a.particles.size(), b.particles.size());
  EXPECT_EQ(a.steps(), b.steps());
  EXPECT_EQ(a.rebuilds(), b.rebuilds());
  for (std::size_t i = 0; i < a.particles.size(); ++i) {
    ASSERT_EQ(a.particles.x[i], b.particles.x[i]) << "particle slot " << i;
    ASSERT_EQ(a.particles.v[i], b.particles.v[i]);
    ASSERT_EQ(a.particles.omega[i], b.particles.omega[i]);
  }
  EXPECT_GT(a.touching_pairs(), 0u);
}

TEST(WorldCheckpoint, TruncatedStreamIsRefused) {
  const io::Model model = io::load_case(kCase);
  engine::World a = filled_world(model);
  BinaryWriter out;
  a.save(out);
  const std::string half = out.data().substr(0, out.data().size() / 2);
  analysis::DieWalls die;
  engine::World b = process::build_world(model, die);
  BinaryReader in(half, "half.bin");
  EXPECT_THROW(b.load(in), RunError);
}

} // namespace tamp_tests::system_checkpoint_test
