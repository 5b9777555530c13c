// tamp export-lammps: the die deck's stages (motion, the conditions that end them, the run
// length), its refusals, and the pair_style line's overrides. The decks themselves are run against
// tamp's engine in tests/lammps/ (CI's lammps preset).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "core/diagnostics.hpp"
#include "io/case_file.hpp"
#include "io/lammps_export.hpp"

namespace tamp_tests::unit_lammps_export_test {

using namespace tamp;

namespace {

// The materials and laws of the system tests' small die, with this test's powder (a packing) and
// die; the time step of 1 us (simulation.time_step below) makes the run lengths round numbers.
std::string head() {
  std::ifstream in(std::string(TAMP_TEST_DATA) + "/small_die.toml");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return text.substr(0, text.find("[powder]")) + R"(
[powder]
material = "powder"
packing_file = "packing.data"
[die]
radius = "4 mm"
height = "30 mm"
material = "steel"
)";
}

class LammpsExport : public ::testing::Test {
protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("tamp_lammps_export_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    std::ofstream(dir_ / "packing.data") << "two spheres\n\n2 atoms\n1 atom types\n\n"
                                            "-0.005 0.005 xlo xhi\n-0.005 0.005 ylo yhi\n"
                                            "0 0.03 zlo zhi\n\nAtoms\n\n"
                                            "1 1 0.001 2500 0 0 0.0005\n"
                                            "2 1 0.001 2500 0 0 0.0015\n";
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  io::Model model(const std::string& process, const std::vector<std::string>& sets = {}) {
    std::vector<std::string> all = sets;
    all.push_back("simulation.time_step=\"1 us\"");
    return io::parse_case(head() + process, (dir_ / "case.toml").string(), dir_.string(), all);
  }
  std::string deck(const std::string& process, const std::vector<std::string>& sets = {}) {
    return io::lammps_die_deck(model(process, sets), (dir_ / "case.toml").string(), sets,
                               "table.csv");
  }
  std::filesystem::path dir_;
};

// A press to 10 N, and the release after it: the start of most of the processes below.
constexpr const char* kPress = R"(
[[process]]
stage = "press"
velocity = "50 mm/s"
target_force = "10 N"
)";
constexpr const char* kPressAndRelease = R"(
[[process]]
stage = "press"
velocity = "50 mm/s"
target_force = "10 N"
[[process]]
stage = "release"
velocity = "20 mm/s"
)";

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST_F(LammpsExport, PressHoldReleaseBecomeMotionsHaltsAndRuns) {
  const std::string d = deck(R"(
[[process]]
stage = "press"
velocity = "50 mm/s"
target_force = "10 N"
servo_response_time = "0.2 ms"
start_gap = "0.1 mm"
max_duration = "0.5 s"
[[process]]
stage = "hold"
duration = "2 ms"
control = "pressure"
max_speed = "10 mm/s"
response_time = "0.1 ms"
[[process]]
stage = "release"
velocity = "20 mm/s"
unloaded_time = "0.3 ms"
max_duration = "0.1 s"
)");
  // The walls and the carried forces are defined once, for the whole deck.
  EXPECT_TRUE(has(d, "fix upper all tamp/wall steel plane 0.0299999"));
  EXPECT_TRUE(has(d, "fix carry all tamp/carry\n"));
  EXPECT_LT(d.find("fix carry"), d.find("# stage 1"));
  // press: from just above the bed at the speed, the servo at the target, ended at 99.5 % of it.
  EXPECT_TRUE(has(d, "fix_modify upper start_above_bed 0.0001"));
  EXPECT_TRUE(has(d, "fix_modify upper velocity -0.05"));
  EXPECT_TRUE(has(d, "fix_modify upper servo 10 0.05"));
  EXPECT_TRUE(has(d, "fix_modify upper stop_if fz >= 9.9499999"));
  EXPECT_TRUE(has(d, "run 500000 post no\n"));
  // hold: the servo keeps the force at the end of the press.
  EXPECT_TRUE(has(d, "variable stage string hold\nfix_modify upper hold\n"
                     "fix_modify upper servo $(f_upper[3]:%.17g) 0.01"));
  EXPECT_TRUE(has(d, "run 2000 post no\n"));
  // release: up at its speed until the punch has touched nothing for unloaded_time.
  EXPECT_TRUE(has(d, "fix_modify upper velocity 0.02"));
  EXPECT_TRUE(has(d, "fix_modify upper stop_if free_time >= 0.0002999"));
  EXPECT_TRUE(has(d, "run 100000 post no\n"));
}

TEST_F(LammpsExport, EjectRisesToTheRimAndRelaxHoldsBothPunches) {
  const std::string d = deck(std::string(kPressAndRelease) + R"(
[[process]]
stage = "eject"
velocity = "0.2 m/s"
upper_velocity = "0.4 m/s"
stop_deceleration = "5 m/s2"
[[process]]
stage = "relax"
duration = "5 ms"
)");
  // To the rim at 30 mm, slowing at 5 m/s^2, within 1e-4 of the 4 mm radius; the upper punch away.
  EXPECT_TRUE(has(d, "fix_modify upper velocity 0.4"));
  EXPECT_TRUE(has(d, "fix_modify lower rise_to 0.0299999"));
  EXPECT_TRUE(has(d, " 0.20000000000000001 5 4.0000000000000003e-07\n")) << d;
  // At most twice (30 mm at 0.2 m/s + twice 0.2/5 s) = 0.46 s of 1 us steps.
  EXPECT_TRUE(has(d, "run 460000 post no\n"));
  EXPECT_TRUE(has(d, "variable stage string relax\nfix_modify upper hold\nfix_modify lower hold\n"
                     "run 5000 post no\n"));
}

TEST_F(LammpsExport, PressureTargetsAreForcesOnThePunchFace) {
  const std::string d = deck(R"(
[[process]]
stage = "press"
velocity = "50 mm/s"
target_pressure = "1 MPa"
)");
  // 1 MPa on a punch of 4 mm radius: 50.265 N.
  EXPECT_TRUE(has(d, "stop_if fz >= 50.265"));
}

TEST_F(LammpsExport, StagesItCannotRunAreRefusedByName) {
  try {
    deck(std::string(kPressAndRelease) + R"(
[[process]]
stage = "eject"
velocity = "10 mm/s"
[[process]]
stage = "diametral"
velocity = "20 mm/s"
)");
    FAIL() << "a diametral test was exported";
  } catch (const RunError& e) {
    EXPECT_TRUE(has(e.what(), "stage 4 (diametral")) << e.what();
  }
  try {
    deck(R"(
[[process]]
stage = "press"
punch = "lower"
velocity = "50 mm/s"
target_force = "10 N"
)");
    FAIL() << "a lower-punch press was exported";
  } catch (const RunError& e) {
    EXPECT_TRUE(has(e.what(), "lower punch")) << e.what();
  }
}

TEST_F(LammpsExport, OverridesReachPairStyleAsSingleArguments) {
  const std::string d = deck(std::string(kPress) + R"(
)",
                             {"contacts[0].friction=0.4", "die.radius=\"5 mm\""});
  EXPECT_TRUE(has(d, "case.toml contacts[0].friction=0.4 'die.radius=\"5 mm\"'\n")) << d;
  // The override is the deck's case too: the die of 5 mm.
  EXPECT_TRUE(has(d, "cylinder 0.00500000"));
}

} // namespace

} // namespace tamp_tests::unit_lammps_export_test
