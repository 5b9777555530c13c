// The pressure servo: a press that approaches its target under servo control overshoots it by less
// than 2 %, and a pressure-controlled hold keeps the punch pressure within 1 % of its target.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>

#include "io/case_file.hpp"
#include "process/simulation.hpp"
#include "process/stage.hpp"
#include "support/die_setup.hpp"

namespace tamp_tests::system_pressure_servo_test {

using namespace tamp;
using test::replaced;

TEST(PressureServo, ApproachesWithoutOvershootAndHoldsWithinOnePercent) {
  std::string text = replaced(test::test_data("small_die.toml"),
                              "velocity = \"50 mm/s\"\ntarget_pressure = \"0.3 MPa\"",
                              "velocity = \"50 mm/s\"\ntarget_pressure = \"0.3 MPa\"\n"
                              "servo_response_time = \"0.5 ms\"");
  text = replaced(text, "stage = \"hold\"\nduration = \"1 ms\"",
                  "stage = \"hold\"\nduration = \"5 ms\"\ncontrol = \"pressure\"\npressure = "
                  "\"0.3 MPa\"\nmax_speed = \"50 mm/s\"\nresponse_time = \"0.5 ms\"");
  const io::Model model = io::parse_case(text, "servo.toml", "");
  test::StageRunner r(model);
  const double target = 0.3e6, area = r.die.punch_area();
  auto pressure = [&] { return r.world.walls[r.die.upper].force.z / area; };
  double press_peak = 0.0, hold_worst = 0.0, hold_min = 1e300, hold_max = 0.0;
  r.run(0), r.run(1); // fill, settle
  r.run(2, [&] { press_peak = std::max(press_peak, pressure()); });
  const auto hold = r.run(3, [&] {
    if (r.world.time() - r.ctx.stage_start < 1.5e-3) return; // after three response times
    const double p = pressure();
    hold_worst = std::max(hold_worst, std::abs(p / target - 1.0));
    hold_min = std::min(hold_min, p), hold_max = std::max(hold_max, p);
  });
  EXPECT_NE(hold->ended_by().find("held within"), std::string::npos);
  std::printf("servo: press peak %.4f x target; hold %.4f..%.4f x target\n", press_peak / target,
              hold_min / target, hold_max / target);
  EXPECT_GE(press_peak, 0.995 * target);
  EXPECT_LT(press_peak, 1.02 * target); // overshoot below 2 %
  EXPECT_LT(hold_worst, 0.01) << "pressure between " << hold_min << " and " << hold_max << " Pa";
}

TEST(PressureServo, BadServoSettingsAreRefused) {
  const std::string text = test::test_data("small_die.toml");
  try {
    io::parse_case(replaced(text, "stage = \"hold\"\nduration = \"1 ms\"",
                            "stage = \"hold\"\nduration = \"1 ms\"\ncontrol = \"pressure\""),
                   "servo.toml", "");
    FAIL() << "a pressure hold without max_speed and response_time was accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("process[3].max_speed"), std::string::npos) << what;
    EXPECT_NE(what.find("process[3].response_time"), std::string::npos) << what;
  }
  try {
    io::parse_case(replaced(text, "stage = \"hold\"\nduration = \"1 ms\"",
                            "stage = \"hold\"\nduration = \"1 ms\"\npressure = \"1 MPa\""),
                   "servo.toml", "");
    FAIL() << "a pressure on a position hold was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("add control = \"pressure\""), std::string::npos);
  }
}

} // namespace tamp_tests::system_pressure_servo_test
