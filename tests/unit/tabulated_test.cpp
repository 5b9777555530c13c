// FE-tabulated loading with Mesarovic-Johnson unloading and stick-slip friction
// (physics/contact-laws.md M7 and its Checks 1-3): the table nodes exactly, the unloading curve's
// end points and initial stiffness, drift-free cycles, similarity scaling, stick-slip, the reader.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>

#include "contact/tabulated.hpp"
#include "io/contact_table_reader.hpp"
#include "support/law_driver.hpp"

namespace tamp_tests::unit_tabulated_test {

using namespace tamp;
using contact::Tabulated;

namespace {

constexpr double kR = 50e-6;  // R* of the table's pair [m]
constexpr double kE = 3.14e9; // E* of two granules, E = 5.72 GPa, nu = 0.3 [Pa]
constexpr double kP0 = 2.8 * 5.8e6;
constexpr double kM = 1e-8;

// A table of the similarity form of seed 004 eq. 2 (F ~ h, a^2 = 2 c^2 R h), six rows.
std::shared_ptr<contact::ContactTable> table() {
  auto t = std::make_shared<contact::ContactTable>();
  t->table_radius = kR;
  for (const double x : {0.0, 0.01, 0.02, 0.05, 0.1, 0.3}) {
    const double h = x * kR;
    t->overlap.push_back(h);
    t->force.push_back(5.6 * M_PI * 1.43 * 5.8e6 * kR * h * (1.0 + 2.0 * x * x));
    t->radius.push_back(std::sqrt(2.0 * 1.43 * kR * h));
  }
  return t;
}

Tabulated::Params params() {
  Tabulated::Params p;
  p.table = table();
  p.e_eff = kE;
  p.contact_pressure = kP0;
  p.kt = 1e4;
  p.friction = 0.58;
  return p;
}

contact::Kinematics kin(double h = 0.0, double r = kR) {
  return test::kinematics(h, r, kM, 1e-7);
}

Tabulated::State press(const Tabulated::Params& p, double h, double r = kR) {
  return test::drive(p, Tabulated::State{}, {h}, 1e-4 * r, kin(0.0, r),
                     [](double, double, const auto&) {});
}

} // namespace

TEST(Tabulated, LoadingReproducesTheTableNodes) {
  const auto p = params();
  for (std::size_t k = 0; k < p.table->overlap.size(); ++k) {
    const double h = p.table->overlap[k];
    if (h == 0.0) continue;
    const auto [f, s] = contact::evaluate(p, Tabulated::State{}, kin(h));
    EXPECT_EQ(f.normal, p.table->force[k]) << "row " << k;
    EXPECT_EQ(s.a0, p.table->radius[k]);
  }
  // Between nodes: linear, and monotone.
  const double mid = 0.5 * (p.table->overlap[2] + p.table->overlap[3]);
  EXPECT_NEAR(contact::evaluate(p, {}, kin(mid)).first.normal,
              0.5 * (p.table->force[2] + p.table->force[3]), 1e-12 * p.table->force[3]);
}

TEST(Tabulated, UnloadingFollowsMesarovicJohnson) {
  const auto p = params();
  const double hmax = 0.08 * kR;
  const auto s = press(p, hmax);
  const double hu_star = 2.0 * kP0 * s.a0 / kE; // = 4 p0 a0 (1 - nu^2)/E for equal spheres
  // Check 1: F_u(a0) = F0 and F_u -> 0 at the residual overlap h_max - h_u*.
  EXPECT_NEAR(contact::evaluate(p, s, kin(hmax * (1.0 - 1e-14))).first.normal, s.f0, 1e-9 * s.f0);
  EXPECT_NEAR(contact::evaluate(p, s, kin(hmax - 0.999999 * hu_star)).first.normal, 0.0,
              1e-6 * s.f0);
  EXPECT_EQ(contact::evaluate(p, s, kin(hmax - 1.001 * hu_star)).first.normal, 0.0);
  // Initial unloading stiffness 4 F0/(pi h_u*).
  const double eps = 1e-7 * hu_star;
  const double slope = (s.f0 - contact::evaluate(p, s, kin(hmax - eps)).first.normal) / eps;
  EXPECT_NEAR(slope, 4.0 * s.f0 / (M_PI * hu_star), 1e-3 * slope);
  EXPECT_NEAR(contact::evaluate(p, s, kin(hmax - eps)).first.stiffness,
              4.0 * s.f0 / (M_PI * hu_star), 1e-3 * slope);
  // With F0 = pi a0^2 p0 it is the flat-punch stiffness 2 E* a0.
  auto flat = s;
  flat.f0 = M_PI * s.a0 * s.a0 * kP0;
  const double k_flat = contact::evaluate(p, flat, kin(hmax - eps)).first.stiffness;
  EXPECT_NEAR(k_flat, 2.0 * kE * s.a0, 1e-6 * k_flat);
}

TEST(Tabulated, UnloadReloadCyclesDoNotDrift) {
  const auto p = params();
  const double hmax = 0.08 * kR;
  auto s = press(p, hmax);
  const auto start = s;
  for (int c = 0; c < 50; ++c)
    s = test::drive(p, s, {hmax - 0.5 * 2.0 * kP0 * s.a0 / kE, hmax}, 1e-5 * kR, kin(hmax),
                    [](double, double, const auto&) {});
  EXPECT_EQ(s.h_max, start.h_max);
  EXPECT_EQ(s.f0, start.f0);
  EXPECT_EQ(contact::evaluate(p, s, kin(hmax)).first.normal, start.f0); // Check 3
}

TEST(Tabulated, CycleDissipatesEnergy) {
  const auto p = params();
  double work = 0.0, last_f = 0.0, last_h = 0.0;
  test::drive(p, Tabulated::State{}, {0.08 * kR, 0.0}, 1e-5 * kR, kin(),
              [&](double h, double f, const auto&) {
                work += 0.5 * (f + last_f) * (h - last_h);
                last_f = f, last_h = h;
              });
  EXPECT_GT(work, 0.0);
}

TEST(Tabulated, ScalesByGeometricSimilarity) {
  const auto p = params();
  const double h = 0.07 * kR;
  const double f1 = contact::evaluate(p, {}, kin(h)).first.normal;
  const double f2 = contact::evaluate(p, {}, kin(2.0 * h, 2.0 * kR)).first.normal;
  EXPECT_NEAR(f2, 4.0 * f1, 1e-12 * f2);
}

TEST(Tabulated, StickSlipFriction) {
  const auto p = params();
  const auto s = press(p, 0.05 * kR);
  auto k = kin(0.05 * kR);
  k.v_tangential = {1e-3, 0.0, 0.0};
  k.dt = 1e-7; // 1e-10 m per step
  auto st = s;
  double fn = 0.0, ft = 0.0;
  for (int i = 0; i < 10; ++i) {
    const auto r = contact::evaluate(p, st, k);
    st = r.second, fn = r.first.normal, ft = norm(r.first.tangential);
  }
  EXPECT_NEAR(ft, p.kt * 10 * 1e-10, 1e-12); // stick: k_T |d_t| (no damping)
  k.v_tangential = {100.0, 0.0, 0.0};        // slides
  const auto r = contact::evaluate(p, st, k);
  EXPECT_NEAR(norm(r.first.tangential), p.friction * fn, 1e-12 * fn);
}

TEST(Tabulated, SymmetryAndProbePurity) {
  const auto p = params();
  const auto s = press(p, 0.06 * kR);
  auto k = kin(0.055 * kR);
  k.v_tangential = {0.02, 0.0, 0.0};
  const auto a = contact::evaluate(p, s, k);
  const auto b = contact::evaluate(p, s, k);
  EXPECT_EQ(a.first.normal, b.first.normal);
  EXPECT_EQ(a.second.h_max, s.h_max);
  const auto [residual, force] = test::swap_residual(p, s, k);
  EXPECT_NEAR(residual, 0.0, 1e-15 * force);
}

namespace {
std::string write_table(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("tamp_table_" + name + ".csv");
  std::ofstream(path) << text;
  return path.string();
}
} // namespace

TEST(Tabulated, ReaderRefusesBadTables) {
  struct Case {
    const char* name;
    const char* text;
    const char* fragment;
    int line;
  };
  const Case cases[] = {
      {"not_zero", "h,F,a\n1e-6,0.1,1e-6\n2e-6,0.2,2e-6\n", "must start at overlap 0", 2},
      {"decreasing", "h,F,a\n0,0,0\n1e-6,0.2,1e-6\n2e-6,0.1,2e-6\n", "must not decrease", 4},
      {"radius", "0,0,0\n1e-6,0.1,2e-6\n2e-6,0.2,1e-6\n", "contact radius must not", 3},
      {"two_columns", "0,0\n1e-6,0.1\n", "expected 3 finite numbers", 2},
      {"not_increasing", "0,0,0\n1e-6,0.1,1e-6\n1e-6,0.2,2e-6\n", "increase strictly", 3},
  };
  for (const auto& c : cases) {
    Diagnostics d;
    const auto path = write_table(c.name, c.text);
    io::read_contact_table(path, d);
    ASSERT_FALSE(d.ok()) << c.name;
    bool found = false;
    for (const auto& pr : d.problems())
      found = found || (pr.message.find(c.fragment) != std::string::npos && pr.line == c.line &&
                        pr.file == path);
    EXPECT_TRUE(found) << c.name << ": " << d.problems().front().message;
  }
  Diagnostics ok;
  const auto t = io::read_contact_table(
      write_table("good", "overlap_m,force_N,radius_m\n0,0,0\n1e-6,0.1,1e-6\n"), ok);
  EXPECT_TRUE(ok.ok());
  EXPECT_EQ(t.force.back(), 0.1);
}

} // namespace tamp_tests::unit_tabulated_test
