// The periodic box (seed 000's domain): the bed presses across the periodic sides, both punches
// carry the same force (there is no die wall to take a part of it, unlike the die's 0.52 at a
// wall friction of 0.3), the contacts' Love-Weber stress matches the punch pressure axially and
// gives the lateral pressure, and no particle leaves.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>

#include "analysis/measurements.hpp"
#include "io/case_file.hpp"
#include "support/die_setup.hpp"

namespace tamp_tests::system_periodic_box_test {

using namespace tamp;

TEST(PeriodicBox, PressLoadsBothPunchesAlikeAcrossThePeriodicSides) {
  const io::Model model = io::load_case(std::string(TAMP_TEST_DATA) + "/periodic_box.toml");
  ASSERT_TRUE(model.die.periodic_box);
  test::StageRunner r(model);
  for (std::size_t s = 0; s < 3; ++s) r.run(s); // fill, settle, press
  const engine::World& w = r.world;
  const double upper = w.walls[r.die.upper].force.z, lower = -w.walls[r.die.lower].force.z;
  const double area = r.die.punch_area();
  EXPECT_DOUBLE_EQ(area, 36e-6);
  EXPECT_FALSE(w.walls[r.die.die].active);

  // Contacts across the sides, and every particle between the punches and in the box (wrapped
  // at the last rebuild: within a skin of it).
  const auto& p = w.particles;
  const auto& c = w.contacts();
  const std::vector<Vec3> force_on_j = w.pair_forces().force_on_j;
  std::size_t across = 0;
  double szz = 0.0;
  for (std::size_t k = 0; k < c.size(); ++k) {
    if (!c.touching[k]) continue;
    const Vec3 raw = p.x[c.pairs[k].j] - p.x[c.pairs[k].i];
    across += std::abs(raw.x) > 3e-3 || std::abs(raw.y) > 3e-3;
    szz += force_on_j[k].z * w.settings().periodic.image(raw).z;
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_LE(std::abs(p.x[i].x), 3e-3 + model.simulation.skin);
    EXPECT_LE(std::abs(p.x[i].y), 3e-3 + model.simulation.skin);
  }
  // The punches' contacts close the sum: each pushes its particle over the radius between the
  // contact and the centre.
  for (const std::size_t wall : {r.die.upper, r.die.lower}) {
    const auto& wc = w.wall_contacts(wall);
    for (std::size_t e = 0; e < wc.size(); ++e)
      if (wc.touching[e]) szz += wc.normal_force[e] * p.radius[wc.particle[e]];
  }
  const analysis::Measurements m = analysis::measure(w, r.die, analysis::solid_volume(p));
  szz /= area * m.bed_height;
  std::printf("periodic box at %.4g Pa: lower/upper %.5f, %zu contacts across the sides, "
              "Love-Weber szz %.4g Pa, lateral %.4g Pa (K = %.3f), relative density %.4f\n",
              upper / area, lower / upper, across, szz, m.wall_pressure,
              m.wall_pressure / m.upper_pressure, m.relative_density);
  EXPECT_GT(across, 10u);
  // Both punches alike, up to the bed's weight (0.04 % of the load) and its dynamics.
  EXPECT_NEAR(lower / upper, 1.0, 0.01);
  // The stress of the contacts carries the punch pressure (the bed height is the punch gap up to
  // the punch's overlap with the top layer): the normalisation of the lateral pressure.
  EXPECT_NEAR(szz / m.mean_pressure, 1.0, 0.03);
  // A lateral pressure at rest below the axial one (K0 = 1 - sin(phi) ~ 0.4-0.5 for a frictional
  // granular bed).
  EXPECT_GT(m.wall_pressure / m.upper_pressure, 0.2);
  EXPECT_LT(m.wall_pressure / m.upper_pressure, 0.9);
}

TEST(PeriodicBox, DieStagesAndBadBoxesAreRefused) {
  const std::string text = test::test_data("periodic_box.toml");
  auto refused = [&](const std::string& from, const std::string& to, const std::string& key) {
    try {
      io::parse_case(test::replaced(text, from, to), "box.toml", "");
      ADD_FAILURE() << "accepted: " << to;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  };
  refused("width_x = \"6 mm\"", "width_x = \"3 mm\"", "narrower than 4 particles");
  refused("width_x = \"6 mm\"", "width_x = \"6 mm\"\nradius = \"3 mm\"", "has no radius");
  refused("shape = \"periodic_box\"", "shape = \"square\"", "unknown die shape");
  refused("stage = \"fill\"", "stage = \"fill\"\nmethod = \"ballistic\"", "method = \"random\"");
  refused("stage = \"release\"\nvelocity = \"50 mm/s\"",
          "stage = \"release\"\nvelocity = \"50 mm/s\"\n\n[[process]]\nstage = \"eject\"\nvelocity "
          "= \"0.1 m/s\"",
          "needs the cylindrical die");
}

} // namespace tamp_tests::system_periodic_box_test
