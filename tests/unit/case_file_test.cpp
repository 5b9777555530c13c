// Case-file validation: every problem reported at once, each with file, line, key and unit.
#include <gtest/gtest.h>

#include <cmath>

#include "io/case_file.hpp"

namespace tamp_tests::unit_case_file_test {

using namespace tamp;

namespace {

const char* kGood = R"(
[materials.powder]
density = 2500.0
youngs_modulus = "100 MPa"
poisson_ratio = 0.3
[materials.steel]
density = 7850.0
youngs_modulus = 2.1e11
poisson_ratio = 0.3
[[contacts]]
pair = ["powder", "powder"]
normal = "hertz_mindlin"
restitution = 0.5
friction = 0.5
rolling_friction = 0.0
[[contacts]]
pair = ["powder", "steel"]
normal = "hertz_mindlin"
restitution = 0.5
friction = 0.3
rolling_friction = 0.0
[powder]
material = "powder"
diameter = "1 mm"
count = 100
[die]
radius = "4 mm"
height = "30 mm"
material = "steel"
[[process]]
stage = "fill"
[[process]]
stage = "press"
velocity = 0.05
target_force = "10 N"
)";

std::vector<Problem> problems_of(const std::string& text) {
  try {
    io::parse_case(text, "case.toml", "");
  } catch (const InputError& e) {
    return e.diagnostics().problems();
  }
  return {};
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

bool has(const std::vector<Problem>& ps, const std::string& key, const std::string& fragment,
         int line = -1) {
  for (const auto& p : ps)
    if (p.key == key && p.message.find(fragment) != std::string::npos &&
        (line < 0 || p.line == line) && p.file == "case.toml")
      return true;
  return false;
}

std::string dump(const std::vector<Problem>& ps) {
  std::string s;
  for (const auto& p : ps)
    s += p.file + ":" + std::to_string(p.line) + " " + p.key + ": " + p.message + "\n";
  return s;
}

} // namespace

TEST(CaseFile, GoodCaseResolvesUnitsAndDefaults) {
  const io::Model m = io::parse_case(kGood, "case.toml", "");
  EXPECT_DOUBLE_EQ(m.materials[0].elastic.youngs_modulus, 1e8);
  EXPECT_DOUBLE_EQ(m.powder.diameter, 1e-3);
  EXPECT_DOUBLE_EQ(m.die.radius, 4e-3);
  EXPECT_TRUE(m.simulation.dt_auto);
  EXPECT_GT(m.simulation.dt, 1e-7);
  EXPECT_LT(m.simulation.dt, 1e-5);
  ASSERT_EQ(m.stages.size(), 2u);
  EXPECT_DOUBLE_EQ(*std::get<io::PressStage>(m.stages[1].spec).target_force, 10.0);
  EXPECT_EQ(m.output.dir, "out/case");
  EXPECT_NE(io::describe(m).find("time_step"), std::string::npos);
}

TEST(CaseFile, SyntaxErrorNamesTheLine) {
  const auto ps = problems_of("[materials.powder]\ndensity = = 3\n");
  ASSERT_EQ(ps.size(), 1u);
  EXPECT_EQ(ps[0].line, 2);
  EXPECT_NE(ps[0].message.find("syntax"), std::string::npos);
}

TEST(CaseFile, UnknownKeyGetsASuggestion) {
  const auto ps = problems_of(replace(kGood, "poisson_ratio = 0.3\n[materials.steel]",
                                      "poison_ratio = 0.3\n[materials.steel]"));
  EXPECT_TRUE(has(ps, "materials.powder.poison_ratio", "did you mean 'poisson_ratio'?", 5))
      << dump(ps);
  EXPECT_TRUE(has(ps, "materials.powder.poisson_ratio", "required key is missing")) << dump(ps);
}

TEST(CaseFile, AllProblemsAreReportedAtOnce) {
  std::string t = replace(kGood, "density = 2500.0", "density = -1.0");
  t = replace(t, "poisson_ratio = 0.3\n[materials.steel]",
              "poisson_ratio = 0.5\n[materials.steel]");
  t = replace(t, "restitution = 0.5\nfriction = 0.5", "restitution = 1.5\nfriction = 0.5");
  t = replace(t, "diameter = \"1 mm\"", "diameter = \"1 MPa\"");
  t = replace(t, "count = 100", "count = \"many\"");
  const auto ps = problems_of(t);
  EXPECT_TRUE(has(ps, "materials.powder.density", "must be > 0", 3)) << dump(ps);
  EXPECT_TRUE(has(ps, "materials.powder.poisson_ratio", "in (-1, 0.5)", 5)) << dump(ps);
  EXPECT_TRUE(has(ps, "contacts[0].restitution", "in (0, 1]")) << dump(ps);
  EXPECT_TRUE(has(ps, "powder.diameter", "expects a length in m")) << dump(ps);
  EXPECT_TRUE(has(ps, "powder.count", "expected an integer")) << dump(ps);
}

TEST(CaseFile, MissingSectionsAndKeys) {
  const auto ps = problems_of("[simulation]\nseed = 1\n");
  for (const char* key : {"materials", "contacts", "powder", "die", "process"})
    EXPECT_TRUE(has(ps, key, "required key is missing")) << key << "\n" << dump(ps);
}

TEST(CaseFile, NoSilentDefaultForAMissingPairLaw) {
  const auto ps = problems_of(
      replace(kGood, "pair = [\"powder\", \"steel\"]", "pair = [\"steel\", \"steel\"]"));
  EXPECT_TRUE(has(ps, "contacts", "no [[contacts]] entry for the pair (\"powder\", \"steel\")"))
      << dump(ps);
}

TEST(CaseFile, UnknownNamesGetSuggestions) {
  auto ps = problems_of(replace(kGood, "normal = \"hertz_mindlin\"", "normal = \"hertz_mindin\""));
  EXPECT_TRUE(has(ps, "contacts[0].normal", "did you mean 'hertz_mindlin'?")) << dump(ps);
  ps = problems_of(replace(kGood, "stage = \"press\"", "stage = \"pres\""));
  EXPECT_TRUE(has(ps, "process[1].stage", "did you mean 'press'?")) << dump(ps);
  ps = problems_of(
      replace(kGood, "material = \"powder\"\ndiameter", "material = \"powdr\"\ndiameter"));
  EXPECT_TRUE(has(ps, "powder.material", "did you mean 'powder'?")) << dump(ps);
}

TEST(CaseFile, TimeStepAboveTheStabilityLimitIsRefused) {
  const auto ps = problems_of(std::string("[simulation]\ntime_step = 1e-3\n") + kGood);
  EXPECT_TRUE(has(ps, "simulation.time_step", "above the stability limit", 2)) << dump(ps);
}

TEST(CaseFile, ContradictoryAndImpossibleSettings) {
  auto ps = problems_of(replace(kGood, "velocity = 0.05", "velocity = 0.05\nprofile = \"p.csv\""));
  EXPECT_TRUE(has(ps, "process[1].profile", "not both")) << dump(ps);
  ps = problems_of(replace(kGood, "count = 100", "count = 100\nmass = 1e-3"));
  EXPECT_TRUE(has(ps, "powder.count", "not both")) << dump(ps);
  ps = problems_of(replace(kGood, "count = 100", "count = 100000"));
  EXPECT_TRUE(has(ps, "die.height", "the fill needs a die")) << dump(ps);
  ps = problems_of(replace(kGood, "target_force = \"10 N\"", ""));
  EXPECT_TRUE(has(ps, "process[1].target_pressure", "needs a target")) << dump(ps);
  ps = problems_of(replace(kGood, "stage = \"fill\"", "stage = \"hold\"\nduration = 1e-3"));
  EXPECT_TRUE(has(ps, "process[0].stage", "must be 'fill'")) << dump(ps);
  ps = problems_of(replace(kGood, "velocity = 0.05", "velocity = nan"));
  EXPECT_TRUE(has(ps, "process[1].velocity", "finite")) << dump(ps);
  ps = problems_of(replace(kGood, "radius = \"4 mm\"", "radius = 1e400"));
  EXPECT_FALSE(ps.empty());
}

TEST(CaseFile, MissingFilesAreNamed) {
  auto ps = problems_of(replace(kGood, "velocity = 0.05", "profile = \"no_such_profile.csv\""));
  bool found = false;
  for (const auto& p : ps)
    found |= p.file == "no_such_profile.csv" && p.message.find("cannot open") != std::string::npos;
  EXPECT_TRUE(found) << dump(ps);
  EXPECT_THROW(io::load_case("/nonexistent/case.toml"), InputError);
}

TEST(CaseFile, HystereticLawParametersAreChecked) {
  const std::string luding = replace(
      kGood, "normal = \"hertz_mindlin\"\nrestitution = 0.5\nfriction = 0.5",
      "normal = \"luding\"\nrestitution = 0.5\nfriction = 0.5\nluding = { k1 = \"10 kN/m\", "
      "k2_max = \"5 kN/m\", kc = -1.0, phi_f = 0.05, k3 = 1 }");
  auto ps = problems_of(luding);
  EXPECT_TRUE(has(ps, "contacts[0].luding.k2_max", "must be >= k1")) << dump(ps);
  EXPECT_TRUE(has(ps, "contacts[0].luding.kc", "must be >= 0")) << dump(ps);
  EXPECT_TRUE(has(ps, "contacts[0].luding.k3", "unknown key")) << dump(ps);

  const std::string eepa = replace(
      kGood, "normal = \"hertz_mindlin\"\nrestitution = 0.5\nfriction = 0.5",
      "normal = \"eepa\"\nrestitution = 0.5\nfriction = 0.5\neepa = { slope_exponent = 1.5, "
      "tensile_exponent = 1.5, plasticity_ratio = 1.0, pull_off_force = \"1 mN\", "
      "surface_energy = -1.0, adhesive_stiffness = 10.0, tangential_stiffness_multiplier = 0.3 }");
  ps = problems_of(eepa);
  EXPECT_TRUE(has(ps, "contacts[0].eepa.plasticity_ratio", "in [0, 1)")) << dump(ps);
  EXPECT_TRUE(has(ps, "contacts[0].eepa.pull_off_force", "<= 0")) << dump(ps);
  EXPECT_TRUE(has(ps, "contacts[0].eepa.surface_energy", "must be >= 0")) << dump(ps);
  EXPECT_TRUE(has(ps, "contacts[0].eepa.adhesive_stiffness", "not both")) << dump(ps);

  ps = problems_of(replace(kGood, "normal = \"hertz_mindlin\"\nrestitution = 0.5\nfriction = 0.5",
                           "normal = \"eepa\"\nrestitution = 0.5\nfriction = 0.5"));
  EXPECT_TRUE(has(ps, "contacts[0].eepa", "required key is missing")) << dump(ps);
}

TEST(CaseFile, ContactTestSection) {
  const std::string lab =
      std::string(kGood) +
      "[contact_test]\npair = [\"powder\", \"steel\"]\ngeometry = \"sphere-wall\"\n"
      "path = [ { overlap = \"5 um\", rate = \"1 mm/s\" }, { overlap = 0, rate = 1e-3 } ]\n";
  const io::Model m = io::parse_case(lab, "case.toml", "");
  ASSERT_TRUE(m.contact_test);
  EXPECT_TRUE(m.contact_test->wall);
  ASSERT_EQ(m.contact_test->path.size(), 2u);
  EXPECT_DOUBLE_EQ(m.contact_test->path[0].overlap, 5e-6);
  const auto ps =
      problems_of(std::string(kGood) + "[contact_test]\npair = [\"powder\", \"powder\"]\n");
  EXPECT_TRUE(has(ps, "contact_test.path", "either a 'path'")) << dump(ps);
}

TEST(CaseFile, PlasticLawsDeriveTheirPairParametersFromBothMaterials) {
  // A mixture pair: hardness = min(H_i, H_j), fusion only if both fuse (So et al.); the reference
  // stress of seed 001 eq. 39 (Storakers); p0 = 2.8 min(sigma_Y) (tabulated).
  std::string text =
      replace(kGood, "poisson_ratio = 0.3\n[materials.steel]",
              "poisson_ratio = 0.3\nhardness = \"1.9 GPa\"\nyield_stress = \"50 MPa\"\n"
              "fuses = true\n[materials.steel]");
  text = replace(text, "youngs_modulus = 2.1e11\npoisson_ratio = 0.3",
                 "youngs_modulus = 2.1e11\npoisson_ratio = 0.3\nhardness = \"6 GPa\"\n"
                 "yield_stress = \"1.5 GPa\"");
  const std::string pair_law = "normal = \"hertz_mindlin\"\nrestitution = 0.5\nfriction = 0.3";
  auto with = [&](const std::string& law) { return replace(text, pair_law, law); };
  auto pair_params = [](const io::Model& m) -> const contact::Law& {
    const std::size_t nm = m.materials.size();
    return m.models[static_cast<std::size_t>(m.model_of_pair[0 * nm + 1])].law;
  };

  const auto so = io::parse_case(
      with("normal = \"so_equilibrium\"\nrestitution = 0.5\nfriction = 0.3\nso_equilibrium = { "
           "relaxation_time = \"1 us\", area_factor = 2, spring_factor = 5, consolidation_limit "
           "= 0.6 }"),
      "case.toml", "");
  const auto& sp = std::get<contact::SoEquilibrium::Params>(pair_params(so));
  EXPECT_DOUBLE_EQ(sp.hardness, 1.9e9);
  EXPECT_FALSE(sp.fusion); // steel does not fuse
  EXPECT_DOUBLE_EQ(sp.t_rel, 1e-6);

  const auto st = io::parse_case(
      with("normal = \"storakers\"\nrestitution = 0.5\nfriction = 0.3\nstorakers = { "
           "hardening_exponent = 10, bond_strength_ratio = 0 }"),
      "case.toml", "");
  const auto& tp = std::get<contact::Storakers::Params>(pair_params(st));
  const double ki = 50e6 * std::pow(100e6 / 50e6, 0.1), kj = 1.5e9 * std::pow(2.1e11 / 1.5e9, 0.1);
  EXPECT_NEAR(tp.sigma_ref, std::pow(std::pow(ki, -10.0) + std::pow(kj, -10.0), -0.1), 1e-9 * ki);

  const auto tab = io::parse_case(
      with("normal = \"tabulated\"\nfriction = 0.3\ntabulated = { table = \"" +
           std::string(TAMP_TEST_DATA) +
           "/bad/files/table_good.csv\", table_radius = \"0.25 mm\", tangential_stiffness = "
           "\"10 kN/m\" }"),
      "case.toml", "");
  const auto& bp = std::get<contact::Tabulated::Params>(pair_params(tab));
  EXPECT_DOUBLE_EQ(bp.contact_pressure, 2.8 * 50e6);
  EXPECT_EQ(bp.table->overlap.size(), 3u);
  EXPECT_DOUBLE_EQ(bp.table->table_radius, 0.25e-3);

  // A law that needs a plastic property names the material key when it is missing.
  const auto ps = problems_of(
      replace(kGood, pair_law,
              "normal = \"storakers\"\nrestitution = 0.5\nfriction = 0.3\nstorakers = { "
              "hardening_exponent = 10, bond_strength_ratio = 0 }"));
  EXPECT_TRUE(has(ps, "materials.powder.yield_stress", "required by the 'storakers' law", 2))
      << dump(ps);
  EXPECT_TRUE(has(ps, "materials.steel.yield_stress", "required by the 'storakers' law", 6))
      << dump(ps);
}

TEST(CaseFile, SizeDistributionsResolveToCounts) {
  const std::string mono = "diameter = \"1 mm\"\ncount = 100";
  const auto lognormal = io::parse_case(
      replace(kGood, mono,
              "lognormal = { median = \"1 mm\", geometric_std = 1.2, basis = \"number\", classes "
              "= 7 }\ncount = 200"),
      "case.toml", "");
  ASSERT_EQ(lognormal.powder.classes.size(), 7u);
  EXPECT_EQ(io::particle_count(lognormal), 200);
  EXPECT_NEAR(lognormal.powder.classes[3].diameter, 1e-3, 1e-15); // the middle class: the median
  EXPECT_GT(lognormal.powder.classes[3].count, lognormal.powder.classes[0].count);

  const auto csv = io::parse_case(
      replace(kGood, mono,
              "size_distribution_file = \"psd_q3.csv\"\nfraction_basis = \"volume\"\nmass = "
              "\"0.2 g\""),
      "case.toml", TAMP_TEST_DATA);
  ASSERT_EQ(csv.powder.classes.size(), 3u);
  EXPECT_DOUBLE_EQ(csv.powder.classes[1].mass_fraction, 0.5);
  for (const auto& c : csv.powder.classes) {
    const double m = 2500.0 * M_PI / 6.0 * std::pow(c.diameter, 3);
    EXPECT_LE(std::abs(static_cast<double>(c.count) * m - c.mass_fraction * 0.2e-3), m);
  }
  // The time step follows the smallest class (sqrt(200 um x 100 um)).
  EXPECT_DOUBLE_EQ(csv.powder.classes.front().diameter, std::sqrt(100e-6 * 200e-6));
}

TEST(CaseFile, SetOverridesReplaceAddAndIndexKeys) {
  const io::Model m =
      io::parse_case(kGood, "case.toml", "",
                     {"powder.count=250", "contacts[1].friction=0.2",
                      "process[1].target_force=\"20 N\"", "die.radius=5mm", "simulation.seed=7"});
  EXPECT_EQ(m.powder.count.value_or(0), 250);
  EXPECT_DOUBLE_EQ(m.pairs[1].friction, 0.2);
  EXPECT_DOUBLE_EQ(std::get<io::PressStage>(m.stages[1].spec).target_force.value_or(0), 20.0);
  EXPECT_DOUBLE_EQ(m.die.radius, 5e-3); // a bare word is read as a string: "5mm"
  EXPECT_EQ(m.simulation.seed, 7u);     // [simulation] did not exist: it is created
  ASSERT_EQ(m.overrides.size(), 5u);
}

TEST(CaseFile, BadOverridesNameTheCommandLine) {
  std::vector<Problem> ps;
  try {
    io::parse_case(kGood, "case.toml", "", {"process[5].velocity=1", "nokey", "die..radius=1"});
  } catch (const InputError& e) {
    ps = e.diagnostics().problems();
  }
  ASSERT_EQ(ps.size(), 3u) << dump(ps);
  EXPECT_EQ(ps[0].file, "case.toml, --set process[5].velocity=1");
  EXPECT_NE(ps[0].message.find("has 2 entries"), std::string::npos) << dump(ps);
  EXPECT_NE(ps[1].message.find("KEY=VALUE"), std::string::npos) << dump(ps);
  EXPECT_NE(ps[2].message.find("not a key path"), std::string::npos) << dump(ps);
  // A well-formed override with a bad value: the parser's own message, at the override.
  try {
    io::parse_case(kGood, "case.toml", "", {"contacts[0].friction=-1", "powder.cnt=3"});
    FAIL() << "accepted";
  } catch (const InputError& e) {
    ps = e.diagnostics().problems();
  }
  ASSERT_EQ(ps.size(), 2u) << dump(ps);
  for (const auto& p : ps) EXPECT_EQ(p.file.rfind("case.toml, --set ", 0), 0u) << dump(ps);
}

// [output] packing writes spheres of one material: a bed of clumps is refused at the key.
TEST(CaseFile, PackingOutputOfClumpsIsRefused) {
  try {
    io::load_case(std::string(TAMP_TEST_DATA) + "/clump_die.toml", {"output.packing=true"});
    FAIL() << "a packing of clumps was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("output.packing"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("clumps"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(
      io::load_case(std::string(TAMP_TEST_DATA) + "/small_die.toml", {"output.packing=true"})
          .output.packing);
}

} // namespace tamp_tests::unit_case_file_test
