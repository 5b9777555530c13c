// The die after pressing: die-wall friction makes the lower punch carry less than the upper one,
// ejection brings the whole compact out of the die, and a diametral test of the ejected compact
// finds a peak force followed by a drop (the compact fails).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sstream>
#include <string>
#include <vector>

#include "io/case_file.hpp"
#include "process/simulation.hpp"
#include "process/stage.hpp"
#include "support/die_setup.hpp"

namespace tamp_tests::system_eject_test {

using namespace tamp;
using test::replaced;

namespace {

// small_compact.toml pulled straight from its press: its release replaced by a tensile test
// with the given extra lines.
std::string small_compact_pulled(const std::string& extra = "") {
  std::string text = test::test_data("small_compact.toml");
  const auto from = text.find("[[process]]\nstage = \"release\"");
  text.replace(from, text.find("[output]") - from,
               "[[process]]\nstage = \"tensile\"\nvelocity = \"20 mm/s\"\n" + extra + "\n");
  return text;
}

// Runs the stages of a case in order, as the runner does.

// Lower over upper punch force at the end of a press to 0.3 MPa, with die-wall friction mu, by
// the upper punch (single action) or by both (double action).
double lower_over_upper(double mu, const std::string& punch = "upper") {
  std::string text = test::test_data("small_die.toml");
  // The punches get their own material, so that only the die wall's friction changes.
  text = replaced(text, "[[contacts]]\npair = [\"powder\", \"steel\"]",
                  "[materials.punch]\ndensity = 7850.0\nyoungs_modulus = 2.1e11\npoisson_ratio = "
                  "0.3\n\n[[contacts]]\npair = [\"powder\", \"punch\"]\nnormal = "
                  "\"hertz_mindlin\"\nrestitution = 0.5\nfriction = 0.3\nrolling_friction = "
                  "0.0\n\n[[contacts]]\npair = [\"powder\", \"steel\"]");
  text = replaced(text, "friction = 0.3\nrolling_friction = 0.0\n\n[powder]",
                  "friction = " + std::to_string(mu) + "\nrolling_friction = 0.0\n\n[powder]");
  text = replaced(text, "material = \"steel\"\n\n[[process]]",
                  "material = \"steel\"\npunch_material = \"punch\"\n\n[[process]]");
  if (punch != "upper")
    text = replaced(text, "stage = \"press\"\n", "stage = \"press\"\npunch = \"" + punch + "\"\n");
  const io::Model model = io::parse_case(text, "friction.toml", "");
  test::StageRunner r(model);
  for (std::size_t s = 0; s < 3; ++s) r.run(s); // fill, settle, press
  const double upper = r.world.walls[r.die.upper].force.z;
  const double lower = -r.world.walls[r.die.lower].force.z;
  std::printf("die-wall friction %.2f, %s: upper %.4f N, lower %.4f N, ratio %.4f\n", mu,
              punch.c_str(), upper, lower, lower / upper);
  return lower / upper;
}

} // namespace

TEST(DieWallFrictionSlow, DoubleActionLoadsBothPunchesAlike) {
  // Each punch presses its half of the bed: the wall's friction no longer stands between the
  // moving punch and the other, and the two forces come close (single action: 0.52 at 0.3).
  const double single = lower_over_upper(0.3), both = lower_over_upper(0.3, "both"),
               lower = lower_over_upper(0.3, "lower");
  EXPECT_GT(both, single + 0.2);
  EXPECT_GT(both, 0.8);
  EXPECT_LT(both, 1.25);
  // The lower punch alone: the mirror of single action, the upper punch now the passive one.
  EXPECT_GT(lower, 1.0 / single - 0.4);
}

TEST(DieWallFrictionSlow, LowerPunchCarriesLessAsWallFrictionGrows) {
  const double none = lower_over_upper(0.0), some = lower_over_upper(0.3),
               more = lower_over_upper(0.6);
  EXPECT_GT(none, 0.97); // no wall friction: both punches carry the load (less the bed's weight)
  EXPECT_LT(some, none - 0.02);
  EXPECT_LT(more, some - 0.02);
}

// One run of the whole workflow (fill, settle, press, hold, release, eject, relax, diametral)
// through the runner, checked in its outputs.
TEST(EjectionSlow, CompactLeavesTheDieWholeAndFailsInADiametralTest) {
  const io::Model model =
      io::parse_case(test::test_data("small_compact.toml"), "small_compact.toml", "");
  ASSERT_EQ(model.stages[5].name, "eject");
  process::RunOptions options;
  options.out_dir = testing::TempDir() + "/ejection";
  options.force = true;
  options.progress = false;
  const process::RunSummary s = process::run_case(model, options);
  ASSERT_EQ(s.stages.size(), model.stages.size());
  EXPECT_EQ(s.particles, 400u);
  EXPECT_EQ(s.lost_particles, 0u);
  auto result = [&](std::size_t stage, const std::string& name) {
    for (const auto& r : s.stages[stage].results)
      if (r.name == name) return r.value;
    ADD_FAILURE() << "stage " << stage << " has no result " << name;
    return std::nan("");
  };
  const double weight = 9.81 * s.total_mass;

  // Ejection: every particle above the die's rim, against die-wall friction.
  EXPECT_EQ(result(5, "particles_in_die"), 0.0);
  const double ejection = result(5, "peak_ejection_force_N");
  std::printf("peak ejection force %.4g N (compact weight %.3g N)\n", ejection, weight);
  EXPECT_GT(ejection, 2.0 * weight);

  // Relaxed: at rest, sprung back axially, about as wide as the die.
  const double axial = result(6, "axial_elastic_recovery");
  const double radial = result(6, "radial_elastic_recovery");
  std::printf("after ejection: axial recovery %.4f, radial %.4f\n", axial, radial);
  EXPECT_GT(axial, 0.0);
  EXPECT_LT(std::abs(radial), 0.05);

  // The diametral test: a peak, then the drop of the failure.
  EXPECT_NE(s.stages[7].ended_by.find("failure"), std::string::npos) << s.stages[7].ended_by;
  const double f = result(7, "peak_force_N"), d = result(7, "diameter_m"),
               t = result(7, "thickness_m"), strength = result(7, "tensile_strength_Pa");
  EXPECT_NEAR(strength, 2.0 * f / (M_PI * d * t), 1e-9 * strength);
  EXPECT_NEAR(d, 2.0 * 3.5e-3, 0.35e-3);
  std::printf("diametral: peak %.4g N, tensile strength %.4g Pa (D %.4g m, t %.4g m)\n", f,
              strength, d, t);

  // The time series: every stage starts with a row of its own name; the platen force of the
  // diametral rows rises to a peak and falls to below 60 % of it by the end; the relax stage
  // ends at rest.
  const std::string series = test::read_text(options.out_dir + "/timeseries.csv");
  for (const auto& st : s.stages)
    EXPECT_NE(series.find(fmt::format("\n{:.9g},{},", st.start, st.name)), std::string::npos)
        << st.name << " has no row at its start";
  std::vector<double> platen;
  double relax_kinetic = -1.0;
  std::istringstream rows(series);
  std::string line;
  std::getline(rows, line); // the header: find the columns by name
  auto cells_of = [](const std::string& text) {
    std::vector<std::string> cells;
    std::istringstream cell(text);
    for (std::string c; std::getline(cell, c, ',');) cells.push_back(c);
    return cells;
  };
  const auto header = cells_of(line);
  auto column = [&](const std::string& name) {
    const auto at = std::find(header.begin(), header.end(), name);
    EXPECT_NE(at, header.end()) << name;
    return static_cast<std::size_t>(at - header.begin());
  };
  const std::size_t platen_column = column("platen_force_N"), kinetic = column("kinetic_energy_J");
  while (std::getline(rows, line)) {
    const auto cells = cells_of(line);
    if (cells[1] == "diametral") platen.push_back(std::stod(cells[platen_column]));
    if (cells[1] == "relax") relax_kinetic = std::stod(cells[kinetic]);
  }
  ASSERT_GT(platen.size(), 10u);
  const double peak = *std::max_element(platen.begin(), platen.end());
  EXPECT_GT(peak, 0.0);
  EXPECT_LT(platen.back(), 0.6 * peak) << "no drop after the peak";
  EXPECT_GE(relax_kinetic, 0.0);
  EXPECT_LT(relax_kinetic, 1e-3 * weight * 1e-3) << "the compact still moves after relaxing";

  const std::string json = test::read_text(options.out_dir + "/summary.json");
  for (const char* key : {"\"tensile_strength_Pa\"", "\"peak_ejection_force_N\"",
                          "\"radial_elastic_recovery\"", "\"particles_in_die\""})
    EXPECT_NE(json.find(key), std::string::npos) << key;
}

TEST(TensileSlow, AdhesiveCompactPullsApartAFrictionalOneBarely) {
  // Pressed to 0.3 MPa and pulled apart in the die by the glued punch layers (seed 001's test):
  // the adhesive (JKR) compact pulls; the same powder without adhesion (Hertz-Mindlin) holds a
  // fraction of it (the die wall's friction on the glued layers is not part of the pull).
  // With glue_depth (half a diameter) the glue also holds the face's particles that no longer
  // touch it: more of them, and a compact that pulls as well.
  // One pull of so small a compact is a sample: over the fills of seeds 7-14 the JKR compact
  // holds 59-173 Pa, the frictional one 0-57 Pa. So each compact is pulled from three fills and
  // their medians are compared.
  struct Pull {
    double strength, glued_upper, glued_lower;
  };
  auto tensile = [](const std::string& law, const std::string& glue, int seed) -> Pull {
    std::string text =
        replaced(small_compact_pulled(glue), "seed = 7", "seed = " + std::to_string(seed));
    if (law == "hertz_mindlin")
      text = replaced(text, "normal = \"jkr\"\njkr = { surface_energy = \"0.5 J/m2\" }",
                      "normal = \"hertz_mindlin\"");
    const io::Model model = io::parse_case(text, "tensile.toml", "");
    process::RunOptions options;
    options.out_dir = testing::TempDir() + "/tensile_" + law + (glue.empty() ? "" : "_glue") + "_" +
                      std::to_string(seed);
    options.force = true;
    options.progress = false;
    const process::RunSummary s = process::run_case(model, options);
    const auto& r = s.stages.back().results;
    auto get = [&](const std::string& name) {
      for (const auto& x : r)
        if (x.name == name) return x.value;
      ADD_FAILURE() << name;
      return 0.0;
    };
    EXPECT_GT(get("glued_to_upper_punch"), 5.0);
    EXPECT_GT(get("glued_to_lower_punch"), 5.0);
    EXPECT_NEAR(get("tensile_strength_Pa"), get("peak_tensile_force_N") / (M_PI * 3.5e-3 * 3.5e-3),
                1e-9 * get("tensile_strength_Pa"));
    std::printf("%s%s, fill %d: tensile strength %.4g Pa, glued %g / %g\n", law.c_str(),
                glue.empty() ? "" : " (glue_depth 0.5 mm)", seed, get("tensile_strength_Pa"),
                get("glued_to_upper_punch"), get("glued_to_lower_punch"));
    return {get("tensile_strength_Pa"), get("glued_to_upper_punch"), get("glued_to_lower_punch")};
  };
  constexpr std::array<int, 3> kFills = {7, 8, 9};
  auto median_strength = [&](const std::array<Pull, 3>& pulls) {
    std::array<double, 3> v = {pulls[0].strength, pulls[1].strength, pulls[2].strength};
    std::sort(v.begin(), v.end());
    return v[1];
  };
  std::array<Pull, 3> adhesive{}, frictional{}, deep{};
  for (std::size_t f = 0; f < kFills.size(); ++f) {
    adhesive[f] = tensile("jkr", "", kFills[f]);
    frictional[f] = tensile("hertz_mindlin", "", kFills[f]);
    deep[f] = tensile("jkr", "glue_depth = \"0.5 mm\"\n", kFills[f]);
    // The same compact up to the test, so the deeper glue holds every particle the shallow one
    // does, and more.
    EXPECT_GT(deep[f].glued_upper, adhesive[f].glued_upper);
    EXPECT_GT(deep[f].glued_lower, adhesive[f].glued_lower);
  }
  // One JKR bond's pull-off force, 1.5 pi gamma R* = 0.59 mN, over the punch's area is 15 Pa.
  const double one_bond = 1.5 * M_PI * 0.5 * 0.25e-3 / (M_PI * 3.5e-3 * 3.5e-3);
  EXPECT_GT(median_strength(adhesive), one_bond); // its diametral test gives ~60-120 Pa
  EXPECT_LT(median_strength(frictional), 0.2 * median_strength(adhesive));
  // It pulls too (which of the two glues pulls harder is not a property of three fills).
  EXPECT_GT(median_strength(deep), one_bond);
}

TEST(TensileSlow, NoParticleLeavesThroughAGluedFace) {
  // The fill of seed 9: a particle between the glued ones on the lower punch fell through its
  // face when the punches were taken away for the test; the faces now hold back every particle
  // that is not glued to them. (With max_strain at the former default 0.1 the punch could open
  // that far before the compact's springback was over: no pull at all.)
  const std::string text = replaced(small_compact_pulled(), "seed = 7", "seed = 9");
  const io::Model model = io::parse_case(text, "tensile_seed9.toml", "");
  process::RunOptions options;
  options.out_dir = testing::TempDir() + "/tensile_seed9";
  options.force = true;
  options.progress = false;
  const process::RunSummary s = process::run_case(model, options); // threw "left the die"
  const auto& r = s.stages.back().results;
  const auto strength = std::find_if(r.begin(), r.end(),
                                     [](const auto& x) { return x.name == "tensile_strength_Pa"; });
  ASSERT_NE(strength, r.end());
  EXPECT_GT(strength->value, 0.0);
}

TEST(TensileSlow, APullThatNeverStartedIsNotReportedAsAStrength) {
  // With the punch stopped at 2 % of the height, the compact pulled straight from the press is
  // still springing back (it pulls only after 8-10 %): no pull at all, which the warning says
  // instead of passing 0 off as the strength.
  const std::string text = small_compact_pulled("max_strain = 0.02\n");
  const io::Model model = io::parse_case(text, "tensile_short.toml", "");
  process::RunOptions options;
  options.out_dir = testing::TempDir() + "/tensile_short";
  options.force = true;
  options.progress = false;
  const process::RunSummary s = process::run_case(model, options);
  bool said = false;
  for (const auto& w : s.warnings)
    said |= w.find("never rose above zero") != std::string::npos &&
            w.find("raise max_strain") != std::string::npos;
  EXPECT_TRUE(said);
  EXPECT_EQ(s.stages.back().ended_by, "max_strain");
}

} // namespace tamp_tests::system_eject_test
