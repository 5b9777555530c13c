// The fill methods from the case file: a ballistic and a poured fill to a height reach it without
// overlaps and strike off the rest; a ballistic fill of a given mass keeps every class's count;
// a ballistic bed is mechanically stable (a settle barely moves it); fills repeat with the seed.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>
#include <map>
#include <string>

#include "analysis/measurements.hpp"
#include "io/case_file.hpp"
#include "support/die_setup.hpp"

namespace tamp_tests::system_fill_methods_test {

using namespace tamp;
using test::replaced;

namespace {

// small_die.toml (400 spheres of 1 mm in a 7 mm die) with another fill stage; without `count`
// when the fill has a height.
io::Model small_die_fill(const std::string& fill, bool keep_count, const std::string& die_height) {
  std::string text = test::test_data("small_die.toml");
  if (!keep_count) text = replaced(text, "count = 400\n", "");
  text = replaced(text, "height = \"40 mm\"", "height = \"" + die_height + "\"");
  text = replaced(text, "stage = \"fill\"\n", "stage = \"fill\"\n" + fill + "\n");
  return io::parse_case(text, "fill.toml", "");
}

struct Bed {
  double worst_gap = 1.0; // smallest particle-particle or particle-wall gap / smaller radius
  double top = 0.0;       // highest particle top above the lower punch [m]
  double highest_centre = 0.0;
  bool inside = true;
};

Bed inspect(const test::StageRunner& r) {
  Bed b;
  const auto& p = r.world.particles;
  const double floor = r.world.walls[r.die.lower].point.z, radius = r.model.die.radius;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double ri = p.radius[i];
    b.worst_gap = std::min(b.worst_gap, (p.x[i].z - ri - floor) / ri);
    b.worst_gap = std::min(b.worst_gap, (radius - ri - std::hypot(p.x[i].x, p.x[i].y)) / ri);
    for (std::size_t j = 0; j < i; ++j)
      b.worst_gap = std::min(b.worst_gap, (norm(p.x[i] - p.x[j]) - ri - p.radius[j]) /
                                              std::min(ri, p.radius[j]));
    b.top = std::max(b.top, p.x[i].z + ri - floor);
    b.highest_centre = std::max(b.highest_centre, p.x[i].z - floor);
    b.inside = b.inside && std::hypot(p.x[i].x, p.x[i].y) + ri <= radius * (1 + 1e-9);
  }
  return b;
}

double result(const process::Stage& stage, const test::StageRunner& r, const std::string& name) {
  for (const auto& x : stage.results(r.ctx))
    if (x.name == name) return x.value;
  ADD_FAILURE() << "no result " << name;
  return 0.0;
}

void report(const char* what, const test::StageRunner& r, const process::Stage& fill,
            const Bed& b) {
  std::printf("%s: %zu particles (%g struck off), solid fraction %.4f, top %.3f mm, after %.3g "
              "s; %s\n",
              what, r.world.particles.size(), result(fill, r, "struck_off_particles"),
              result(fill, r, "solid_fraction"), b.top * 1e3, r.world.time(),
              fill.ended_by().c_str());
}

} // namespace

TEST(FillMethods, BallisticFillToAHeightIsDenseStableAndFreeOfOverlaps) {
  const io::Model model =
      small_die_fill("method = \"ballistic\"\nheight = \"6 mm\"", false, "40 mm");
  test::StageRunner r(model);
  const auto fill = r.run(0);
  const Bed b = inspect(r);
  report("ballistic to 6 mm", r, *fill, b);
  EXPECT_GE(b.worst_gap, -1e-9);
  EXPECT_TRUE(b.inside);
  EXPECT_LE(b.highest_centre, 6e-3); // struck off at the fill height
  EXPECT_GE(b.top, 6e-3);            // and filled up to it
  EXPECT_GT(result(*fill, r, "struck_off_particles"), 0.0);
  // A ballistic bed in a die only 7 particles wide: looser than the bulk's 0.58 by the wall.
  EXPECT_GT(result(*fill, r, "solid_fraction"), 0.45);
  EXPECT_LT(result(*fill, r, "solid_fraction"), 0.6);

  // Every sphere rests on its supports: under gravity the bed only takes up its contacts' elastic
  // compliance (well below a hundredth of a diameter on average).
  const auto before = r.world.particles.x;
  const auto before_id = r.world.particles.id;
  r.run(1); // settle
  std::map<std::int64_t, double> z0;
  for (std::size_t i = 0; i < before.size(); ++i) z0[before_id[i]] = before[i].z;
  double drop = 0.0;
  const auto& p = r.world.particles;
  for (std::size_t i = 0; i < p.size(); ++i) drop += z0[p.id[i]] - p.x[i].z;
  drop /= static_cast<double>(p.size());
  std::printf("settle after the ballistic fill: mean drop %.3g diameters in %.3g s\n", drop / 1e-3,
              r.world.time());
  EXPECT_LT(std::abs(drop), 0.01e-3);
  EXPECT_LT(r.world.time(), 0.05); // quiet within a few free-fall times over a diameter
}

TEST(FillMethods, BallisticFillOfAMixtureKeepsEveryClassAndRepeats) {
  const std::string path = std::string(TAMP_SOURCE_DIR) + "/examples/mixture_blend.toml";
  std::string text = test::read_text(path);
  text = replaced(text, "stage = \"fill\"\n", "stage = \"fill\"\nmethod = \"ballistic\"\n");
  const auto at = text.find("packing_fraction");
  if (at != std::string::npos) text.erase(at, text.find('\n', at) - at);
  const io::Model model =
      io::parse_case(text, "blend.toml", std::string(TAMP_SOURCE_DIR) + "/examples");
  test::StageRunner r(model);
  const auto fill = r.run(0);
  EXPECT_EQ(result(*fill, r, "unsettled_particles"), 0.0);
  const Bed b = inspect(r);
  EXPECT_GE(b.worst_gap, -1e-9);
  EXPECT_TRUE(b.inside);
  // Every class is there with its count (no strike-off without a height).
  std::map<std::pair<double, int>, std::int64_t> by_class;
  const auto& p = r.world.particles;
  for (std::size_t i = 0; i < p.size(); ++i) ++by_class[{2.0 * p.radius[i], p.material[i]}];
  for (const auto& c : model.powder.classes)
    EXPECT_EQ((by_class[{c.diameter, c.material}]), c.count) << c.diameter;

  test::StageRunner again(model);
  again.run(0);
  ASSERT_EQ(again.world.particles.size(), p.size());
  for (std::size_t i = 0; i < p.size(); ++i) ASSERT_EQ(again.world.particles.x[i], p.x[i]);
}

TEST(FillMethods, PourFillsTheDieToAHeightAndComesToRest) {
  // A 14 mm die: the layers fall about 8 mm.
  const io::Model model = small_die_fill("method = \"pour\"\nheight = \"4 mm\"", false, "14 mm");
  test::StageRunner r(model);
  const auto fill = r.run(0);
  const Bed b = inspect(r);
  report("pour to 4 mm", r, *fill, b);
  EXPECT_NE(fill->ended_by().find("struck off"), std::string::npos);
  // Contacts with each other and the die wall under the bed's weight, nothing like popcorn.
  EXPECT_GE(b.worst_gap, -0.02);
  EXPECT_LE(b.highest_centre, 4e-3);
  EXPECT_GE(b.top, 4e-3);
  EXPECT_GT(result(*fill, r, "solid_fraction"), 0.4);
  const double pe = analysis::potential_energy(r.world, r.world.walls[r.die.lower].point.z);
  // At rest (below 1e-4 before the strike-off took away a third of the potential energy).
  EXPECT_LT(r.world.kinetic_energy() / pe, 2e-4);
}

TEST(FillMethodsSlow, PourResumesFromACheckpointBitForBit) {
  const io::Model model = small_die_fill("method = \"pour\"\nheight = \"4 mm\"", false, "14 mm");
  test::StageRunner a(model);
  auto pour = process::make_stage(model.stages[0]);
  pour->begin(a.ctx);
  a.world.ensure_forces();
  // Part-way: some layers in, more to come.
  while (a.world.time() < 0.03) {
    ASSERT_FALSE(pour->done(a.ctx));
    a.world.step();
  }
  ASSERT_GT(a.world.particles.size(), 0u);
  BinaryWriter out;
  a.world.save(out);
  pour->save(out);

  test::StageRunner b(model);
  BinaryReader in(out.data(), "pour checkpoint");
  b.world.load(in);
  auto resumed = process::make_stage(model.stages[0]);
  resumed->load(in);
  EXPECT_TRUE(in.at_end());
  b.rng.set_state(a.rng.state());
  while (!pour->done(a.ctx)) a.world.step();
  while (!resumed->done(b.ctx)) b.world.step();
  ASSERT_EQ(a.world.particles.size(), b.world.particles.size());
  EXPECT_EQ(a.world.steps(), b.world.steps());
  for (std::size_t i = 0; i < a.world.particles.size(); ++i)
    ASSERT_EQ(a.world.particles.x[i], b.world.particles.x[i]) << i;
}

} // namespace tamp_tests::system_fill_methods_test
