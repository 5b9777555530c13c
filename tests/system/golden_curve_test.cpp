// Golden single-contact curves: the lab's output for each law's example equals the stored curve
// within a relative tolerance of 1e-9 (regenerated only on purpose: scripts/regenerate_golden.sh).
#include <cmath>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>

#include "io/case_file.hpp"
#include "process/contact_lab.hpp"

namespace tamp_tests::system_golden_curve_test {

using namespace tamp;

namespace {

std::vector<std::vector<std::string>> rows_of(std::istream& in) {
  std::vector<std::vector<std::string>> out;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    out.push_back(cells);
  }
  return out;
}

} // namespace

// Outside the anonymous namespace: the test classes derived from it are not in one.
class GoldenCurve : public ::testing::TestWithParam<std::pair<const char*, const char*>> {};

TEST_P(GoldenCurve, LabOutputMatchesTheStoredCurve) {
  const auto [law, example] = GetParam();
  const io::Model model =
      io::load_case(std::string(TAMP_SOURCE_DIR) + "/examples/" + example + ".toml");
  std::stringstream out;
  process::run_contact_lab(model, out);
  std::ifstream golden(std::string(TAMP_SOURCE_DIR) + "/tests/golden/" + law + "_contact.csv");
  ASSERT_TRUE(golden) << "missing golden file for " << law;
  const auto expected = rows_of(golden), actual = rows_of(out);
  ASSERT_EQ(actual.size(), expected.size());
  ASSERT_EQ(actual[0], expected[0]); // the header, state variables by name
  for (std::size_t r = 1; r < expected.size(); ++r) {
    ASSERT_EQ(actual[r].size(), expected[r].size());
    for (std::size_t c = 0; c < expected[r].size(); ++c) {
      const double a = std::stod(actual[r][c]), e = std::stod(expected[r][c]);
      ASSERT_NEAR(a, e, 1e-9 * std::abs(e) + 1e-18)
          << law << " row " << r << " column " << expected[0][c];
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Laws, GoldenCurve,
                         ::testing::Values(std::pair{"hertz_mindlin", "die_compaction"},
                                           std::pair{"luding", "die_luding"},
                                           std::pair{"eepa", "die_eepa"},
                                           std::pair{"jkr", "die_jkr"},
                                           std::pair{"so_equilibrium", "die_so_equilibrium"},
                                           std::pair{"storakers", "die_storakers"},
                                           std::pair{"tabulated", "die_tabulated"}));

} // namespace tamp_tests::system_golden_curve_test
