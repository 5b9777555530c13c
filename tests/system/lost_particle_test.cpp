// A particle outside the die stops the run with a diagnostic, unless the case allows lost
// particles: then it is removed and reported, and the others keep their contact history.
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <map>

#include "core/rng.hpp"
#include "io/case_file.hpp"
#include "process/simulation.hpp"

namespace tamp_tests::system_lost_particle_test {

using namespace tamp;
namespace fs = std::filesystem;

namespace {

// 27 touching spheres on the floor of a 5 mm die, and one (id 99) outside it.
io::Model case_with_stray(bool allow) {
  const fs::path dir = fs::path(testing::TempDir()) / (allow ? "lost_allowed" : "lost_refused");
  fs::create_directories(dir);
  {
    std::ofstream pack(dir / "pack.data");
    int id = 1;
    for (int ix = -1; ix <= 1; ++ix)
      for (int iy = -1; iy <= 1; ++iy)
        for (int iz = 0; iz < 3; ++iz)
          pack << id++ << " 1 0.001 2500 " << ix * 0.000999 << " " << iy * 0.000999 << " "
               << 0.0005 + iz * 0.000999 << "\n";
    pack << "99 1 0.001 2500 0.02 0 0.003\n";
  }
  std::ifstream base(std::string(TAMP_TEST_DATA) + "/small_die.toml");
  std::string text((std::istreambuf_iterator<char>(base)), std::istreambuf_iterator<char>());
  auto replace = [&](const std::string& a, const std::string& b) {
    text.replace(text.find(a), a.size(), b);
  };
  replace("diameter = \"1 mm\"\ncount = 400", "packing_file = \"pack.data\"");
  replace("[[process]]\nstage = \"fill\"\n", "");
  replace("time_step = \"auto\"", std::string("time_step = \"auto\"\nallow_lost_particles = ") +
                                      (allow ? "true" : "false"));
  replace("max_duration = 0.4", "max_duration = 0.01");
  text.erase(text.find("[[process]]\nstage = \"press\""),
             text.find("[output]") - text.find("[[process]]\nstage = \"press\""));
  std::ofstream(dir / "case.toml") << text;
  return io::load_case((dir / "case.toml").string());
}

} // namespace

TEST(LostParticles, AreAnErrorByDefault) {
  const io::Model model = case_with_stray(false);
  process::RunOptions o;
  o.out_dir = (fs::path(testing::TempDir()) / "lost_refused_out").string();
  o.force = true;
  o.progress = false;
  try {
    process::run_case(model, o);
    FAIL() << "the run should have stopped";
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find("particle 99 left the die"), std::string::npos)
        << e.what();
  }
}

TEST(LostParticles, AreRemovedAndReportedWhenAllowed) {
  const io::Model model = case_with_stray(true);
  process::RunOptions o;
  o.out_dir = (fs::path(testing::TempDir()) / "lost_allowed_out").string();
  o.force = true;
  o.progress = false;
  o.threads = 1;
  const auto s = process::run_case(model, o);
  EXPECT_EQ(s.lost_particles, 1u);
  EXPECT_EQ(s.particles, 27u);
  bool reported = false;
  for (const auto& w : s.warnings) reported |= w.find("ids 99") != std::string::npos;
  EXPECT_TRUE(reported);
}

TEST(LostParticles, RemovalKeepsTheOthersHistory) {
  const io::Model model = case_with_stray(true);
  analysis::DieWalls die;
  engine::World w = process::build_world(model, die);
  Rng rng(3);
  for (auto& v : w.particles.v) v = Vec3{rng.uniform(-0.01, 0.01), rng.uniform(-0.01, 0.01), 0.0};
  for (int s = 0; s < 50; ++s) w.step();
  const auto& c = w.contacts();
  // The spring of every closed contact, keyed by the two ids.
  std::map<std::pair<std::int64_t, std::int64_t>, Vec3> before;
  for (std::size_t k = 0; k < c.size(); ++k)
    if (c.touching[k])
      before[{w.particles.id[c.pairs[k].i], w.particles.id[c.pairs[k].j]}] =
          contact::tangential_spring_of(c.state[k]);
  std::size_t slot = 0;
  while (w.particles.id[slot] != 5) ++slot;
  EXPECT_EQ(w.remove_particles({slot}), std::vector<std::int64_t>{5});
  EXPECT_EQ(w.particles.size(), 27u);
  std::size_t kept = 0;
  for (std::size_t k = 0; k < c.size(); ++k) {
    const std::int64_t a = w.particles.id[c.pairs[k].i], b = w.particles.id[c.pairs[k].j];
    EXPECT_NE(a, 5);
    EXPECT_NE(b, 5);
    auto it = before.find({a, b});
    Vec3 expected{};
    if (it == before.end()) {
      it = before.find({b, a}); // the pair's ends swapped: the spring changes sign
      if (it != before.end()) expected = -it->second;
    } else {
      expected = it->second;
    }
    if (it != before.end()) {
      EXPECT_EQ(contact::tangential_spring_of(c.state[k]), expected);
      kept += norm(expected) > 0;
    }
  }
  EXPECT_GT(kept, 5u); // closed contacts with a non-zero spring, carried over
}

} // namespace tamp_tests::system_lost_particle_test
