// Quantities with units, and 1-D tables from CSV.
#include <cstdio>
#include <fstream>
#include <gtest/gtest.h>

#include "core/table1d.hpp"
#include "core/units.hpp"

namespace tamp_tests::unit_units_table_test {

using namespace tamp;

TEST(Units, ParsesValuesWithUnits) {
  EXPECT_DOUBLE_EQ(parse_quantity("7 mm", Dimension::length).value, 7e-3);
  EXPECT_DOUBLE_EQ(parse_quantity("7mm", Dimension::length).value, 7e-3);
  EXPECT_DOUBLE_EQ(parse_quantity("1.5 GPa", Dimension::pressure).value, 1.5e9);
  EXPECT_DOUBLE_EQ(parse_quantity("2 g/cm3", Dimension::density).value, 2000.0);
  EXPECT_DOUBLE_EQ(parse_quantity("50 mm/s", Dimension::velocity).value, 0.05);
  EXPECT_DOUBLE_EQ(parse_quantity("3", Dimension::time).value, 3.0);
}

TEST(Units, RejectsWrongOrUnknownUnits) {
  EXPECT_NE(parse_quantity("7 MPa", Dimension::length).error.find("expects a length in m"),
            std::string::npos);
  EXPECT_NE(parse_quantity("7 furlongs", Dimension::length).error.find("unknown unit"),
            std::string::npos);
  EXPECT_FALSE(parse_quantity("seven mm", Dimension::length).error.empty());
  EXPECT_FALSE(parse_quantity("nan mm", Dimension::length).error.empty());
  EXPECT_FALSE(parse_quantity("1e999 mm", Dimension::length).error.empty());
}

TEST(Table1D, InterpolatesLinearlyAndClamps) {
  const Table1D t({0.0, 1.0, 3.0}, {0.0, 2.0, 3.0});
  EXPECT_DOUBLE_EQ(t(0.5), 1.0);
  EXPECT_DOUBLE_EQ(t(2.0), 2.5);
  EXPECT_DOUBLE_EQ(t(-1.0), 0.0);
  EXPECT_DOUBLE_EQ(t(9.0), 3.0);
  EXPECT_DOUBLE_EQ(t.slope(0.5), 2.0);
  EXPECT_DOUBLE_EQ(t.slope(2.0), 0.5);
  EXPECT_DOUBLE_EQ(t.slope(5.0), 0.0);
}

TEST(Table1D, ReadsCsvAndReportsBadRows) {
  const std::string path = testing::TempDir() + "/profile.csv";
  {
    std::ofstream f(path);
    f << "time_s,displacement_m\n0,0\n0.001,1e-4\n0.001,2e-4\nabc,1\n";
  }
  Diagnostics d;
  const Table1D t = Table1D::read_csv(path, d);
  ASSERT_EQ(d.problems().size(), 2u);
  EXPECT_EQ(d.problems()[0].line, 4); // not increasing
  EXPECT_EQ(d.problems()[1].line, 5); // not numbers
  Diagnostics missing;
  Table1D::read_csv(path + ".nope", missing);
  ASSERT_EQ(missing.problems().size(), 1u);
  EXPECT_NE(missing.problems()[0].message.find("cannot open"), std::string::npos);
}

} // namespace tamp_tests::unit_units_table_test
