// Small die compactions that assert physics: no particle lost, the bed comes to rest, density
// rises with punch travel, punch force equals the sum of its contact forces, mass is conserved,
// the bed springs back, and the result does not depend on the thread count.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <omp.h>
#include <sstream>

#include "analysis/measurements.hpp"
#include "io/case_file.hpp"
#include "process/simulation.hpp"
#include "process/stage.hpp"
#include "support/die_setup.hpp"

namespace tamp_tests::system_die_compaction_test {

using namespace tamp;
namespace fs = std::filesystem;

namespace {

const std::string kCase = std::string(TAMP_TEST_DATA) + "/small_die.toml";

struct Series {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::size_t col(const std::string& name) const {
    for (std::size_t k = 0; k < header.size(); ++k)
      if (header[k] == name) return k;
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
  double num(std::size_t row, const std::string& name) const {
    return std::stod(rows[row][col(name)]);
  }
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) out.push_back(cell);
  return out;
}

Series read_series(const fs::path& path) {
  std::ifstream in(path);
  Series s;
  std::string line;
  std::getline(in, line);
  s.header = split(line);
  while (std::getline(in, line)) s.rows.push_back(split(line));
  return s;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

} // namespace

// One run of the small case (seconds), checked for every physical property of the process.
TEST(DieCompaction, FullProcessObeysThePhysics) {
  const io::Model model = io::load_case(kCase);
  process::RunOptions o;
  o.out_dir = (fs::path(testing::TempDir()) / "tamp_small_die").string();
  o.force = true;
  o.progress = false;
  const process::RunSummary summary = process::run_case(model, o);
  const Series s = read_series(fs::path(o.out_dir) / "timeseries.csv");

  {
    SCOPED_TRACE("settling loses no particle and reaches rest");
    EXPECT_EQ(summary.particles, 400u);
    ASSERT_GE(summary.stages.size(), 2u);
    EXPECT_EQ(summary.stages[1].name, "settle");
    EXPECT_NE(summary.stages[1].ended_by.find("E_kin/E_pot"), std::string::npos)
        << summary.stages[1].ended_by;
    EXPECT_TRUE(summary.warnings.empty());
  }
  {
    SCOPED_TRACE("mass is conserved");
    const double expected = 400.0 * io::particle_mass(model);
    EXPECT_NEAR(summary.total_mass, expected, 1e-12 * expected);
  }
  {
    SCOPED_TRACE("density rises monotonically with punch travel");
    double last_density = 0.0, last_z = 1e9;
    std::size_t press_rows = 0;
    for (std::size_t r = 0; r < s.rows.size(); ++r) {
      if (s.rows[r][s.col("stage")] != "press") continue;
      const double z = s.num(r, "upper_punch_z_m"), d = s.num(r, "relative_density");
      EXPECT_LE(z, last_z);
      if (s.num(r, "upper_punch_force_N") > 0) {
        EXPECT_GE(d, last_density) << "row " << r;
        last_density = d;
      }
      last_z = z;
      ++press_rows;
    }
    EXPECT_GT(press_rows, 10u);
    EXPECT_GT(summary.max_relative_density, 0.55);
    EXPECT_NEAR(summary.peak_pressure, 0.3e6, 0.05e6);
  }
  {
    SCOPED_TRACE("the bed springs back after release");
    EXPECT_GT(summary.final_bed_height, summary.min_bed_height);
    EXPECT_GT(summary.axial_elastic_recovery, 0.0);
    EXPECT_EQ(s.rows.back()[s.col("stage")], "release");
    EXPECT_EQ(s.num(s.rows.size() - 1, "upper_punch_force_N"), 0.0);
  }
}

// The stage clock of `tamp bench`: off, it counts nothing; on, each stage's time is counted and
// together they stay within the wall time of the steps.
TEST(DieCompactionEngine, StageClockCountsEachStageWithinTheWallTime) {
  const io::Model model = io::load_case(kCase);
  test::StageRunner r(model);
  r.run(0); // fill
  r.world.step();
  EXPECT_EQ(r.world.stage_seconds().pairs, 0.0);
  r.world.time_stages(true);
  const auto t0 = std::chrono::steady_clock::now();
  r.run(1); // settle: its first step builds the lists again
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const engine::StageSeconds& st = r.world.stage_seconds();
  EXPECT_GT(st.neighbours, 0.0);
  EXPECT_GT(st.pairs, 0.0);
  EXPECT_GT(st.walls, 0.0);
  EXPECT_LE(st.neighbours + st.pairs + st.walls, wall);
  // The candidates' scan is part of the pair stage (one law: the batched path).
  EXPECT_GT(st.candidate_scan, 0.0);
  EXPECT_LT(st.candidate_scan, st.pairs);
  r.world.time_stages(false);
  EXPECT_EQ(r.world.stage_seconds().pairs, 0.0);
  EXPECT_EQ(r.world.stage_seconds().candidate_scan, 0.0);
  r.world.step();
  EXPECT_EQ(r.world.stage_seconds().pairs, 0.0);
}

TEST(DieCompactionEngine, PunchForceIsTheSumOfItsContactForces) {
  const io::Model model = io::load_case(kCase);
  test::StageRunner r(model);
  for (std::size_t s = 0; s < 3; ++s) r.run(s); // fill, settle, press
  const engine::World& world = r.world;
  const analysis::DieWalls& die = r.die;
  const engine::Wall& punch = world.walls[die.upper];
  ASSERT_GT(punch.force.z, 1.0);
  // (1) The reported total is the sum of the per-contact forces.
  const auto& wc = world.wall_contacts(die.upper);
  double sum = 0.0, hertz = 0.0;
  std::size_t touching = 0;
  const auto& p = world.particles;
  const auto& hm = std::get<contact::HertzMindlin::Params>(world.model(0, 1).law);
  for (std::size_t e = 0; e < wc.size(); ++e) sum += wc.force_on_wall[e].z;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double overlap = p.radius[i] - (punch.point.z - p.x[i].z);
    if (overlap > 0) {
      ++touching;
      hertz += 4.0 / 3.0 * hm.e_eff * std::sqrt(p.radius[i]) * std::pow(overlap, 1.5);
    }
  }
  EXPECT_NEAR(sum, punch.force.z, 1e-9 * punch.force.z);
  EXPECT_EQ(touching, punch.contacts);
  // (2) Independently from the geometry: the Hertz forces of the particles under the punch
  // (damping at 50 mm/s adds little).
  EXPECT_NEAR(hertz, punch.force.z, 0.03 * punch.force.z);
  // (3) Momentum balance: the walls carry the weight and the particles' net force.
  double fz = 0.0, weight = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) fz += p.force[i].z, weight += p.mass[i] * 9.81;
  double on_walls = 0.0;
  for (const auto& w : world.walls) on_walls += w.force.z;
  EXPECT_NEAR(on_walls + fz, -weight, 1e-9 * punch.force.z);
  // (4) The bed's Love-Weber stress against its boundary: the axial stress is the mean of the
  // punch pressures (the die wall's friction carries their difference, on average half-way up),
  // the lateral one the die-wall pressure (its normal forces at the radius R).
  const analysis::Measurements m = analysis::measure(world, die, analysis::solid_volume(p));
  std::printf("bed stress at %.4g Pa (lower %.4g Pa): szz %.4g Pa, (sxx + syy)/2 %.4g Pa against "
              "the die wall's %.4g Pa, mean %.4g Pa, von Mises %.4g Pa\n",
              m.upper_pressure, m.lower_pressure, m.stress.zz, 0.5 * (m.stress.xx + m.stress.yy),
              m.wall_pressure, m.stress.mean(), m.stress.von_mises());
  EXPECT_NEAR(m.stress.zz / m.mean_pressure, 1.0, 0.1);
  EXPECT_NEAR(0.5 * (m.stress.xx + m.stress.yy) / m.wall_pressure, 1.0, 0.05);
  EXPECT_GT(m.stress.von_mises(), 0.0);
}

// One thread, two fixed and two chosen by timing (simulation.adapt_threads): the same output.
TEST(DieCompactionEngineSlow, OneAndTwoThreadsGiveIdenticalOutput) {
  const io::Model model = io::load_case(kCase);
  const int threads_before = omp_get_max_threads();
  struct Run {
    int threads;
    bool fixed;
    std::string name;
  };
  const Run runs[] = {{1, true, "one"}, {2, true, "two"}, {2, false, "chosen"}};
  std::string series[3], snapshot[3];
  for (std::size_t r = 0; r < 3; ++r) {
    process::RunOptions o;
    o.out_dir = (fs::path(testing::TempDir()) / ("tamp_threads_" + runs[r].name)).string();
    o.force = true;
    o.progress = false;
    o.threads = runs[r].threads;
    o.fixed_threads = runs[r].fixed;
    const process::RunSummary s = process::run_case(model, o);
    series[r] = slurp(fs::path(o.out_dir) / "timeseries.csv");
    snapshot[r] = slurp(fs::path(o.out_dir) / "particles_0004.vtp");
    EXPECT_GT(snapshot[r].size(), 1000u);
    EXPECT_EQ(s.threads_most, runs[r].threads) << runs[r].name;
    EXPECT_EQ(s.threads_adapted, !runs[r].fixed) << runs[r].name;
    EXPECT_EQ(omp_get_max_threads(), threads_before) << "the run left its own count behind";
    if (!runs[r].fixed) { // its steps on each count tried: one and two, every step counted
      ASSERT_EQ(s.steps_on_threads.size(), 2u);
      EXPECT_EQ(s.steps_on_threads[0].first, 1);
      EXPECT_EQ(s.steps_on_threads[1].first, 2);
      EXPECT_GT(s.steps_on_threads[0].second, 0);
      EXPECT_GT(s.steps_on_threads[1].second, 0);
      EXPECT_EQ(s.steps_on_threads[0].second + s.steps_on_threads[1].second, s.steps);
    } else {
      EXPECT_TRUE(s.steps_on_threads.empty());
    }
  }
  ASSERT_GT(series[0].size(), 1000u);
  for (std::size_t r = 1; r < 3; ++r) {
    EXPECT_TRUE(series[0] == series[r]) << "timeseries.csv differs: " << runs[r].name;
    // The last snapshots too: positions and velocities to the last digit written.
    EXPECT_TRUE(snapshot[0] == snapshot[r]) << "particles_0004.vtp differs: " << runs[r].name;
  }
}

TEST(DieCompactionEngine, AnExistingOutputDirectoryIsNotOverwritten) {
  const io::Model model = io::load_case(kCase);
  const fs::path dir = fs::path(testing::TempDir()) / "tamp_existing";
  fs::create_directories(dir);
  { std::ofstream(dir / "precious.txt") << "results of last night"; }
  process::RunOptions o;
  o.out_dir = dir.string();
  o.progress = false;
  EXPECT_THROW(process::run_case(model, o), RunError);
  EXPECT_TRUE(fs::exists(dir / "precious.txt"));
}

// The engine's fast paths (batched pairs, the walls' reach lists, the threads adding forces as
// they go) against its scalar reference loops on one thread: fill, settle and press must end with
// the same bits.
void expect_fast_paths_give_the_reference_bits(const io::Model& model) {
  test::StageRunner fast(model), reference(model);
  reference.world.use_reference_paths(true);
  const int threads = omp_get_max_threads();
  for (std::size_t s = 0; s < 3; ++s) {
    omp_set_num_threads(2);
    fast.run(s);
    omp_set_num_threads(1);
    reference.run(s);
  }
  omp_set_num_threads(threads);
  const auto& a = fast.world.particles;
  const auto& b = reference.world.particles;
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(fast.world.touching_pairs(), a.size());
  EXPECT_EQ(fast.world.touching_pairs(), reference.world.touching_pairs());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    differ += !(a.x[i] == b.x[i] && a.v[i] == b.v[i] && a.omega[i] == b.omega[i] &&
                a.force[i] == b.force[i] && a.torque[i] == b.torque[i]);
  EXPECT_EQ(differ, 0u) << "particles whose state differs";
  for (std::size_t w = 0; w < fast.world.walls.size(); ++w) {
    EXPECT_EQ(fast.world.walls[w].force, reference.world.walls[w].force) << w;
    EXPECT_EQ(fast.world.walls[w].contacts, reference.world.walls[w].contacts) << w;
  }
}

// Hertz-Mindlin without rolling friction: the whole-law kernel. (Release only, for CI time: the
// sanitizer build runs the fast paths in every other die test.)
TEST(DieCompactionEngineSlow, FastPathsGiveTheReferenceBits) {
  expect_fast_paths_give_the_reference_bits(io::load_case(kCase));
}

// The test case with 200 particles and the particles' pair law replaced by `law` (the lines from
// `normal =` on), the powder's material given the lines `material` too, the walls' law (the
// powder-steel pair's) replaced by `wall_law` and the steel given the lines `steel`, written to
// `name` in the test folder.
io::Model case_with_pair_law(const std::string& law, const std::string& name,
                             const std::string& material = "", const std::string& wall_law = "",
                             const std::string& steel = "") {
  std::string text = test::read_text(kCase);
  if (!steel.empty())
    text = test::replaced(text, "poisson_ratio = 0.3\n\n[[contacts]]",
                          "poisson_ratio = 0.3\n" + steel + "\n\n[[contacts]]");
  if (!wall_law.empty()) // the powder-steel contacts (the walls')
    text = test::replaced(
        text,
        "normal = \"hertz_mindlin\"\nrestitution = 0.5\nfriction = 0.3\nrolling_friction = 0.0",
        wall_law);
  text = test::replaced(text, "count = 400", "count = 200");
  if (!material.empty())
    text = test::replaced(text, "poisson_ratio = 0.3\n\n[materials.steel]",
                          "poisson_ratio = 0.3\n" + material + "\n\n[materials.steel]");
  text = test::replaced(
      text, "normal = \"hertz_mindlin\"\nrestitution = 0.5\nfriction = 0.5\nrolling_friction = 0.0",
      law);
  const fs::path file = fs::path(testing::TempDir()) / name;
  std::ofstream(file) << text;
  return io::load_case(file.string());
}

// Hertz-Mindlin with rolling friction, at the walls too: the whole-law kernel, the rolling torques
// added after it; the walls' batches. (Release only, for CI time.)
TEST(DieCompactionEngineSlow, FastPathsGiveTheReferenceBitsWithRollingFriction) {
  expect_fast_paths_give_the_reference_bits(case_with_pair_law(
      "normal = \"hertz_mindlin\"\nrestitution = 0.5\nfriction = 0.5\nrolling_friction = 0.01",
      "tamp_fast_rolling.toml", "",
      "normal = \"hertz_mindlin\"\nrestitution = 0.5\nfriction = 0.3\nrolling_friction = 0.02"));
}

// A cohesive law with rolling friction, at the walls too: the kinematics kernel, contacts held
// apart (the walls' batches hold theirs), no reach lists. (Release only, for CI time.)
TEST(DieCompactionEngineSlow, FastPathsGiveTheReferenceBitsForACohesiveLaw) {
  expect_fast_paths_give_the_reference_bits(case_with_pair_law(
      "normal = \"jkr\"\nrestitution = 0.5\nfriction = 0.5\nrolling_friction = 0.01\n"
      "jkr = { surface_energy = \"0.005 J/m2\" }",
      "tamp_fast_jkr.toml", "",
      "normal = \"jkr\"\nrestitution = 0.5\nfriction = 0.3\nrolling_friction = 0.02\n"
      "jkr = { surface_energy = \"0.005 J/m2\" }"));
}

// An elasto-plastic adhesive law without rolling friction: its normal part contact by contact,
// with its exponents known at compile time (3/2 here, 1 in the next case), its tangential springs
// batched (finish_tangential_batch). (Release only, for CI time.)
TEST(DieCompactionEngineSlow, FastPathsGiveTheReferenceBitsForEepa) {
  expect_fast_paths_give_the_reference_bits(case_with_pair_law(
      "normal = \"eepa\"\nrestitution = 0.5\nfriction = 0.5\nrolling_friction = 0.0\n"
      "eepa = { slope_exponent = 1.5, tensile_exponent = 1.5, plasticity_ratio = 0.5, "
      "pull_off_force = \"-5 uN\", surface_energy = \"0.05 J/m2\", "
      "tangential_stiffness_multiplier = 0.2857 }",
      "tamp_fast_eepa.toml"));
}

// Luding's law in its batched normal part (engine/normal_batch.hpp), adhesive, with the branch's
// damping and a constant cohesion, without rolling friction. (Release only, for CI time.)
TEST(DieCompactionEngineSlow, FastPathsGiveTheReferenceBitsForLuding) {
  expect_fast_paths_give_the_reference_bits(case_with_pair_law(
      "normal = \"luding\"\nrestitution = 0.5\nfriction = 0.5\nrolling_friction = 0.0\n"
      "luding = { k1 = \"10 kN/m\", k2_max = \"50 kN/m\", kc = \"2 kN/m\", phi_f = 0.05, "
      "f0 = \"-1 uN\", damping = \"branch\" }",
      "tamp_fast_luding.toml"));
}

// Storakers' law with bonds (yield at E/100), at the walls too: the similarity branch, the
// elastic unloading and the bonds, whose springs are dropped (finish_tangential_batch's
// drop_soft_springs); the walls' batches hold their bonded contacts apart. (Release only.)
TEST(DieCompactionEngineSlow, FastPathsGiveTheReferenceBitsForStorakers) {
  io::Model model = case_with_pair_law(
      "normal = \"storakers\"\nrestitution = 0.5\nfriction = 0.5\nrolling_friction = 0.0\n"
      "storakers = { hardening_exponent = 10, bond_strength_ratio = 0.02, bond_length = 0.005 }",
      "tamp_fast_storakers.toml", "yield_stress = \"1 MPa\"",
      "normal = \"storakers\"\nrestitution = 0.5\nfriction = 0.3\nrolling_friction = 0.0\n"
      "storakers = { hardening_exponent = 10, bond_strength_ratio = 0.02, bond_length = 0.005 }",
      "yield_stress = \"1 GPa\"");
  // With bonds at the walls the bed never falls below the settle's kinetic energy ratio: settle
  // for a fifth of the case's 0.4 s, for CI time.
  std::get<io::SettleStage>(model.stages.at(1).spec).max_duration = 0.08;
  expect_fast_paths_give_the_reference_bits(model);
}

// The FE-tabulated law in its batched normal part (the table's search, Mesarovic-Johnson
// unloading): a linear table of 5 kN/m at R* = 0.25 mm, 41 rows, and a yield stress that gives an
// unloading range h_u* of about half the overlap. (Release only, for CI time.)
TEST(DieCompactionEngineSlow, FastPathsGiveTheReferenceBitsForTabulated) {
  const fs::path table = fs::path(testing::TempDir()) / "tamp_fast_table.csv";
  {
    std::ofstream out(table);
    out << "overlap_m,force_N,contact_radius_m\n";
    for (int k = 0; k <= 40; ++k) {
      const double h = 2.5e-6 * k;
      out << h << "," << 5e3 * h << "," << std::sqrt(2.0 * 1.43 * 2.5e-4 * h) << "\n";
    }
  }
  expect_fast_paths_give_the_reference_bits(case_with_pair_law(
      "normal = \"tabulated\"\nfriction = 0.5\nrolling_friction = 0.0\n"
      "tabulated = { table = \"" +
          table.string() + "\", table_radius = \"0.25 mm\", tangential_stiffness = \"2 kN/m\" }",
      "tamp_fast_tabulated.toml", "yield_stress = \"0.2 MPa\""));
}

// So et al.'s law in its batched normal part (engine/normal_batch.hpp), with the area and spring
// factors (the update's Newton iterations) and fusion bonds, yielding at about 0.1 R*. (Release
// only, for CI time.)
TEST(DieCompactionEngineSlow, FastPathsGiveTheReferenceBitsForSoEquilibrium) {
  expect_fast_paths_give_the_reference_bits(case_with_pair_law(
      "normal = \"so_equilibrium\"\nrestitution = 0.5\nfriction = 0.5\nrolling_friction = 0.0\n"
      "so_equilibrium = { relaxation_time = \"2 us\", area_factor = 2, spring_factor = 5, "
      "consolidation_limit = 0.6 }",
      "tamp_fast_so_equilibrium.toml", "hardness = \"10 MPa\"\nfuses = true"));
}

// EEPA in seed 003's linear form: k1 and a constant k_adh given, the adhesive branch reached.
TEST(DieCompactionEngineSlow, FastPathsGiveTheReferenceBitsForLinearEepa) {
  expect_fast_paths_give_the_reference_bits(case_with_pair_law(
      "normal = \"eepa\"\nrestitution = 0.5\nfriction = 0.5\nrolling_friction = 0.0\n"
      "eepa = { slope_exponent = 1.0, tensile_exponent = 1.0, loading_stiffness = 2.0e3, "
      "plasticity_ratio = 0.8, adhesive_stiffness = 1.0e3, pull_off_force = \"-5 uN\", "
      "tangential_stiffness_multiplier = 0.2857 }",
      "tamp_fast_eepa_linear.toml"));
}

} // namespace tamp_tests::system_die_compaction_test
