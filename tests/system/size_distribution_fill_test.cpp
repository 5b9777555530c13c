// A polydisperse fill from the case file: every class gets its count (its mass within one particle
// of its share), no two spheres overlap and none crosses a wall, and the fill is reproducible from
// the seed.
#include <cmath>
#include <fstream>
#include <gtest/gtest.h>
#include <map>
#include <sstream>

#include "io/case_file.hpp"
#include "support/die_setup.hpp"

namespace tamp_tests::system_size_distribution_fill_test {

using namespace tamp;

namespace {

// The example's classes, filled by random insertion: what is tested here is the size
// distribution's resolution into counts, not the fill (the ballistic one is tested on its own,
// and takes 30 s under the sanitizers for these 3,255 spheres).
io::Model psd_case() {
  return io::parse_case(test::read_text(std::string(TAMP_SOURCE_DIR) + "/examples/die_psd.toml"),
                        "die_psd.toml", std::string(TAMP_SOURCE_DIR) + "/examples",
                        {"process[0].method=\"random\"", "process[0].packing_fraction=0.4"});
}

} // namespace

TEST(SizeDistributionFill, ClassesMassesAndNoOverlaps) {
  const io::Model model = psd_case();
  ASSERT_EQ(model.powder.classes.size(), 10u);
  const double rho = model.materials[model.powder.material].elastic.density;
  analysis::DieWalls die;
  const engine::World world = test::filled_world(model, die);
  const auto& p = world.particles;
  ASSERT_EQ(static_cast<std::int64_t>(p.size()), io::particle_count(model));

  // Each class's count is in the world, and its mass is within one particle of 10 % of 0.5 g.
  std::map<double, std::int64_t> by_diameter;
  for (std::size_t i = 0; i < p.size(); ++i) ++by_diameter[2.0 * p.radius[i]];
  for (const auto& c : model.powder.classes) {
    std::int64_t n = 0;
    for (const auto& [d, count] : by_diameter)
      if (std::abs(d - c.diameter) < 1e-12) n = count;
    EXPECT_EQ(n, c.count) << c.diameter;
    const double m = rho * M_PI / 6.0 * std::pow(c.diameter, 3);
    EXPECT_LE(std::abs(static_cast<double>(n) * m - 0.1 * 0.5e-3), m) << c.diameter;
  }

  // No overlaps between spheres, none outside the die.
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double rr = std::hypot(p.x[i].x, p.x[i].y);
    EXPECT_LE(rr + p.radius[i], model.die.radius * (1.0 + 1e-12));
    EXPECT_GE(p.x[i].z - p.radius[i], -1e-12);
    for (std::size_t j = i + 1; j < p.size(); ++j)
      ASSERT_GE(norm(p.x[j] - p.x[i]), p.radius[i] + p.radius[j]) << i << " " << j;
  }

  // Reproducible from the seed.
  analysis::DieWalls die2;
  const engine::World again = test::filled_world(model, die2);
  for (std::size_t i = 0; i < p.size(); ++i) ASSERT_EQ(again.particles.x[i], p.x[i]);
}

TEST(SizeDistributionFill, MixtureByMassFraction) {
  // examples/mixture_blend.toml: 70 wt% excipient of one size and 30 wt% drug of three classes.
  const io::Model model =
      io::parse_case(test::read_text(std::string(TAMP_SOURCE_DIR) + "/examples/mixture_blend.toml"),
                     "mixture_blend.toml", std::string(TAMP_SOURCE_DIR) + "/examples");
  ASSERT_EQ(model.powder.components, 2u);
  ASSERT_EQ(model.powder.classes.size(), 4u);
  analysis::DieWalls die;
  const engine::World world = test::filled_world(model, die);
  const auto& p = world.particles;
  ASSERT_EQ(static_cast<std::int64_t>(p.size()), io::particle_count(model));

  // Each material's mass is its share of the 0.6 g within one particle of its largest class; every
  // particle has its class's material and density.
  std::map<std::uint16_t, double> mass_of;
  std::map<std::uint16_t, double> largest;
  for (std::size_t i = 0; i < p.size(); ++i) {
    mass_of[p.material[i]] += p.mass[i];
    largest[p.material[i]] = std::max(largest[p.material[i]], p.mass[i]);
    const double rho = model.materials[p.material[i]].elastic.density;
    EXPECT_NEAR(p.mass[i], rho * 4.0 / 3.0 * M_PI * std::pow(p.radius[i], 3), 1e-12 * p.mass[i]);
  }
  const std::uint16_t excipient = model.powder.classes.front().material;
  const std::uint16_t drug = model.powder.classes.back().material;
  ASSERT_NE(excipient, drug);
  EXPECT_LE(std::abs(mass_of[excipient] - 0.42e-3), largest[excipient]);
  EXPECT_LE(std::abs(mass_of[drug] - 0.18e-3), 3.0 * largest[drug]); // three classes
  for (const auto& c : model.powder.classes) {
    std::int64_t n = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      n += p.material[i] == c.material && std::abs(2.0 * p.radius[i] - c.diameter) < 1e-12;
    EXPECT_EQ(n, c.count) << c.diameter;
  }
  // No overlaps.
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j)
      ASSERT_GE(norm(p.x[j] - p.x[i]), p.radius[i] + p.radius[j]) << i << " " << j;
}

} // namespace tamp_tests::system_size_distribution_fill_test
