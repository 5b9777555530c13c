// A flow-function sweep runs each consolidation stress as its own run, measures the unconfined
// yield strength of each consolidated column, writes the tables and resumes without rerunning
// finished points. (That the strength rises with the consolidation stress is asserted on the
// larger column of examples/flow_function.toml, tests/python/test_workflow_examples.py: a column
// five particles across, as here, crumbles at its top and its strength is mostly noise.)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <gtest/gtest.h>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "io/case_file.hpp"
#include "process/sweep.hpp"
#include "support/die_setup.hpp"

namespace tamp_tests::system_flow_function_test {

using namespace tamp;

namespace {

double result(const process::SweepPoint& p, const std::string& suffix) {
  for (const auto& [name, v] : p.results)
    if (name.ends_with(suffix)) return v;
  ADD_FAILURE() << "no result " << suffix;
  return std::nan("");
}

// small_flow.toml with 150 particles (the mechanics of the sweep, in seconds) and the given
// further edits of its text.
io::Model small_sweep(std::vector<std::pair<std::string, std::string>> edits) {
  const std::string file = std::string(TAMP_TEST_DATA) + "/small_flow.toml";
  std::string text = test::read_text(file);
  edits.insert(edits.begin(),
               {{"count = 400", "count = 150"}, {"radius = \"3.5 mm\"", "radius = \"2.6 mm\""}});
  for (const auto& [from, to] : edits) {
    const auto at = text.find(from);
    if (at == std::string::npos) throw std::runtime_error("small_flow.toml has no " + from);
    text.replace(at, from.size(), to);
  }
  return io::parse_case(text, file, "");
}

process::RunOptions quiet_into(const std::string& name) {
  process::RunOptions options;
  options.out_dir = testing::TempDir() + "/" + name;
  options.force = true;
  options.progress = false;
  return options;
}

} // namespace

TEST(FlowFunctionSlow, SweepRunsEachPointAndWritesTheFlowFunction) {
  const io::Model model = small_sweep({});
  ASSERT_TRUE(model.sweep.has_value());
  process::RunOptions options = quiet_into("flow_function");
  const auto points = process::run_sweep(model, options);
  ASSERT_EQ(points.size(), 2u);
  for (const auto& p : points) {
    const double sigma1 = result(p, "unconfined.consolidation_stress_Pa");
    const double sigma_c = result(p, "unconfined.unconfined_yield_strength_Pa");
    std::printf("consolidation %.4g Pa (target %.4g): unconfined yield strength %.4g Pa, "
                "ffc %.3g, max relative density %.4f\n",
                sigma1, p.value, sigma_c, result(p, "flowability_ffc"), p.max_relative_density);
    EXPECT_NEAR(sigma1, p.value, 0.02 * p.value); // the consolidation reached its target
    EXPECT_GT(sigma_c, 0.0);
    EXPECT_LT(sigma_c, sigma1); // weaker unconfined than the stress that consolidated it
  }
  const std::string table = test::read_text(options.out_dir + "/flow_function.csv");
  EXPECT_EQ(table.rfind("consolidation_stress_Pa,unconfined_yield_strength_Pa", 0), 0u);
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 3); // header and two points
  EXPECT_TRUE(std::filesystem::exists(options.out_dir + "/point_01/summary.json"));

  // A resumed sweep whose points are done reads them back instead of running them again.
  options.resume = true;
  const auto again = process::run_sweep(model, options);
  ASSERT_EQ(again.size(), 2u);
  EXPECT_EQ(result(again[1], "unconfined_yield_strength_Pa"),
            result(points[1], "unconfined_yield_strength_Pa"));
}

// A point that stops with a run error (here a press far beyond the law's range: an instability)
// does not stop the sweep: the other points finish, sweep.csv marks the failed one, the flow
// function leaves it out, and a resumed sweep runs it again but reads the finished ones back.
TEST(FlowFunctionSlow, AFailedPointIsRecordedAndTheOthersFinish) {
  const io::Model model =
      small_sweep({{"values = [\"10 kPa\", \"160 kPa\"]", "values = [\"50 MPa\", \"10 kPa\"]"}});
  process::RunOptions options = quiet_into("sweep_failed_point");
  const auto points = process::run_sweep(model, options);
  ASSERT_EQ(points.size(), 2u);
  EXPECT_NE(points[0].failure.find("instability"), std::string::npos) << points[0].failure;
  EXPECT_TRUE(points[1].failure.empty()) << points[1].failure;
  EXPECT_GT(result(points[1], "unconfined_yield_strength_Pa"), 0.0);
  EXPECT_EQ(test::read_text(options.out_dir + "/point_00/point_failed.txt"),
            points[0].failure + "\n");
  const std::string sweep = test::read_text(options.out_dir + "/sweep.csv");
  EXPECT_NE(sweep.find("_Pa,status,peak_punch_pressure_Pa"), std::string::npos) << sweep;
  EXPECT_NE(sweep.find("\n50000000,failed,,"), std::string::npos) << sweep;
  EXPECT_NE(sweep.find("\n10000,ok,"), std::string::npos) << sweep;
  const std::string table = test::read_text(options.out_dir + "/flow_function.csv");
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 2); // header and the finished point

  options.resume = true;
  const auto again = process::run_sweep(model, options);
  ASSERT_EQ(again.size(), 2u);
  EXPECT_FALSE(again[0].failure.empty()); // run again, and fails again
  EXPECT_EQ(result(again[1], "unconfined_yield_strength_Pa"),
            result(points[1], "unconfined_yield_strength_Pa"));
}

TEST(FlowFunction, BadSweepsAreRefused) {
  const std::string file = std::string(TAMP_TEST_DATA) + "/small_flow.toml";
  const std::string text = test::read_text(file);
  auto refused = [&](const std::string& from, const std::string& to, const std::string& what) {
    std::string t = text;
    t.replace(t.find(from), from.size(), to);
    try {
      io::parse_case(t, "sweep.toml", "");
      ADD_FAILURE() << "accepted: " << to;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  refused("process[2].target_pressure", "process[3].velocity", "cannot be swept");
  refused("process[2].target_pressure", "process[9].target_pressure", "the process has 5 stages");
  refused("process[2].target_pressure", "stage 2", "expected \"process[N].KEY\"");
  refused("process[2].target_pressure", "process[2].target_force", "has no 'target_force'");
  refused("values = [\"10 kPa\", \"160 kPa\"]", "values = [\"20 kPa\", \"80 mm\"]",
          "sweep.values[1]");
}

} // namespace tamp_tests::system_flow_function_test
