// Hertz -> Storakers similarity -> bonding (physics/contact-laws.md M6 and its Checks 1-5, with
// Appendix B.4 and C.5): the transition of seed 001's MCC, force continuity, the alpha limits,
// elastic unloading, the bond's pull-off, step independence, symmetry and probe purity.
#include <cmath>
#include <gtest/gtest.h>

#include "contact/effective.hpp"
#include "contact/storakers.hpp"
#include "support/law_driver.hpp"

namespace tamp_tests::unit_storakers_test {

using namespace tamp;
using contact::Storakers;

namespace {

// Seed 001, Table 1: Avicel PH102, d = 100 um, E = 4300 MPa, sigma_y = 47.5 MPa, nu = 0.3.
constexpr double kR = 25e-6; // R* of two equal particles [m]
constexpr double kYoung = 4.3e9, kYield = 47.5e6;
constexpr double kE = kYoung / (2.0 * (1.0 - 0.09));
constexpr double kM = 3.4e-10; // m* [kg]

Storakers::Params params(double alpha = 10.0, double bond = 0.0) {
  Storakers::Params p;
  p.e_eff = kE;
  p.g_eff = kYoung / (4.0 * 1.7 * 1.3);
  p.alpha = alpha;
  p.sigma_ref = contact::storakers_reference_stress(alpha, kYoung, kYield, kYoung, kYield);
  p.bond_ratio = bond;
  p.bond_length = 0.01;
  p.friction = 0.5;
  p.derive();
  return p;
}

contact::Kinematics kin(double d = 0.0) {
  return test::kinematics(d, kR, kM, 1e-8);
}

double hertz(double d) {
  return (4.0 / 3.0) * kE * std::sqrt(kR) * std::pow(d, 1.5);
}

Storakers::State press(const Storakers::Params& p, double d, double step = 1e-4 * kR) {
  return test::drive(p, Storakers::State{}, {d}, step, kin(), [](double, double, const auto&) {});
}

} // namespace

TEST(Storakers, TransitionOfSeed001MatchesAppendixB4) {
  const auto p = params();
  const double de = p.delta_e_ratio * kR;
  EXPECT_NEAR(de, 1.79e-6, 0.01e-6);
  EXPECT_NEAR(hertz(de), 0.0378, 0.0002);
  // Check 1: force continuity at delta_e to round-off.
  const double below = Storakers::loading(p, kR, de * (1.0 - 1e-13)).force;
  const double above = Storakers::loading(p, kR, de).force;
  EXPECT_NEAR(below, above, 1e-11 * above);
}

TEST(Storakers, AlphaOneIsHertz) {
  const auto p = params(1.0);
  EXPECT_TRUE(std::isinf(p.delta_e_ratio));
  for (const double d : {1e-8, 1e-6, 2e-6, 5e-6})
    EXPECT_NEAR(Storakers::loading(p, kR, d).force, hertz(d), 1e-13 * hertz(d));
  // Check 2: the similarity branch itself at alpha = 1 is Hertz within 5.3 %.
  auto forced = p;
  forced.delta_e_ratio = 0.0;
  const double ratio = Storakers::loading(forced, kR, 2e-6).force / hertz(2e-6);
  // pi B k sigma with sigma = E/2, against (4/3) E* with E* = E/(2(1 - nu^2)).
  EXPECT_NEAR(ratio, 1.543 * 0.5 / (4.0 / 3.0 / (2.0 * (1.0 - 0.09))), 2e-3);
}

TEST(Storakers, IdealPlasticLimitIsLinear) {
  const auto p = params(1e4); // Check 3: alpha -> infinity, F ~ delta
  const double d = 50.0 * p.delta_e_ratio * kR + 1e-6;
  const double ratio =
      Storakers::loading(p, kR, 2.0 * d).force / Storakers::loading(p, kR, d).force;
  EXPECT_NEAR(ratio, 2.0, 1e-3);
}

TEST(Storakers, ElasticContactRetracesItsLoading) {
  const auto p = params();
  const double d = 0.5 * p.delta_e_ratio * kR; // never yields (Check 4)
  const auto s = press(p, d);
  EXPECT_NEAR(s.delta_el, s.delta_max, 1e-12 * d);
  for (const double x : {0.9 * d, 0.5 * d, 0.1 * d})
    EXPECT_NEAR(contact::evaluate(p, s, kin(x)).first.normal, hertz(x), 1e-9 * hertz(x));
}

TEST(Storakers, UnloadingIsHertzInTheShiftedOverlap) {
  const auto p = params();
  const double d = 8e-6;
  const auto s = press(p, d);
  const double fmax = Storakers::loading(p, kR, d).force;
  EXPECT_NEAR(s.force_max, fmax, 1e-12 * fmax);
  EXPECT_NEAR(s.delta_el, kR * std::pow(3.0 * fmax / (4.0 * kE * kR * kR), 2.0 / 3.0), 1e-15);
  const double residual = d - s.delta_el;
  EXPECT_GT(residual, 0.0);
  const double x = residual + 0.4 * s.delta_el;
  EXPECT_NEAR(contact::evaluate(p, s, kin(x)).first.normal, hertz(x - residual), 1e-9 * fmax);
  EXPECT_EQ(contact::evaluate(p, s, kin(0.9 * residual)).first.normal, 0.0); // no bond: c_b = 0
  // Unload-reload cycles return to (delta_max, F_max) without drift, then loading goes on.
  auto st = s;
  for (int c = 0; c < 20; ++c)
    st = test::drive(p, st, {residual + 0.1 * s.delta_el, d}, 1e-3 * kR, kin(d),
                     [](double, double, const auto&) {});
  EXPECT_EQ(st.delta_max, d);
  EXPECT_NEAR(contact::evaluate(p, st, kin(d)).first.normal, fmax, 1e-12 * fmax);
}

TEST(Storakers, BondPullOffIsPiRSquaredTimesStrength) {
  const double cb = 0.05;
  const auto p = params(10.0, cb);
  double pull[2], p0[2];
  int i = 0;
  for (const double d : {6e-6, 10e-6}) {
    const auto s = press(p, d);
    const double residual = d - s.delta_el;
    double f_min = 0.0, x_at_min = 0.0;
    test::drive(
        p, s, {residual - 0.05 * kR}, 1e-5 * kR, kin(d),
        [&](double x, double f, const auto&) {
          if (f < f_min) f_min = f, x_at_min = x;
        },
        true);
    EXPECT_NEAR((x_at_min - residual) / kR, -p.bond_length, 1e-4); // peak at d~ = -x_c R
    pull[i] = -f_min, p0[i] = s.p0;
    EXPECT_NEAR(-f_min, M_PI * kR * kR * cb * s.p0, 1e-6 * (-f_min)); // Check 5
    ++i;
  }
  EXPECT_GT(p0[1], p0[0]); // the similarity branch's pressure rises with compaction (C.5)
  EXPECT_NEAR(pull[1] / pull[0], p0[1] / p0[0], 1e-6);
}

// bond_area = "contact": the bond acts on the contact area pi a_max^2 reached at delta_max, so its
// pull-off is c_b pi a^2 p0 = c_b F_max on the similarity branch (p0 = F/(pi a^2)) and grows with
// the compaction in proportion to the force, not to the slowly rising pressure.
TEST(Storakers, ContactAreaBondPullsCbTimesTheLoadingForce) {
  const double cb = 0.05;
  auto p = params(10.0, cb);
  p.bond_area = contact::BondArea::contact;
  double pull[2], fmax[2];
  int i = 0;
  for (const double d : {6e-6, 10e-6}) {
    const auto s = press(p, d);
    double f_min = 0.0;
    test::drive(
        p, s, {d - s.delta_el - 0.05 * kR}, 1e-5 * kR, kin(d),
        [&](double, double f, const auto&) { f_min = std::min(f_min, f); }, true);
    pull[i] = -f_min, fmax[i] = s.force_max;
    EXPECT_NEAR(-f_min, cb * s.force_max, 1e-6 * cb * s.force_max) << d;
    const double a2 = 2.0 * p.c2 * kR * d;
    EXPECT_NEAR(-f_min, M_PI * a2 * cb * s.p0, 1e-6 * (-f_min)) << d;
    ++i;
  }
  EXPECT_NEAR(pull[1] / pull[0], fmax[1] / fmax[0], 1e-6);
  EXPECT_GT(pull[1] / pull[0], 1.6); // the force grows about as d^1.05; p0 only as d^0.05
  // The bond's area uses the loading law's own contact radius, on both branches, to the bit.
  for (const double d : {0.5 * p.delta_e_ratio * kR, 6e-6})
    EXPECT_EQ(Storakers::loading_radius(p, kR, d), Storakers::loading(p, kR, d).radius) << d;
  // The reported stiffness is still the slope |dF/d(delta)| of the bond.
  const auto s = press(p, 6e-6);
  const double x = 6e-6 - s.delta_el - 0.3 * p.bond_length * kR, h = 1e-6 * p.bond_length * kR;
  const double slope = (contact::evaluate(p, s, kin(x + h)).first.normal -
                        contact::evaluate(p, s, kin(x - h)).first.normal) /
                       (2.0 * h);
  const double k = contact::evaluate(p, s, kin(x)).first.stiffness;
  EXPECT_NEAR(k, std::abs(slope), 1e-5 * k);
  // ... and the time step still bounds it: critical_dt at 0.1 R* uses that contact's area.
  EXPECT_GT(Storakers::critical_dt(p, kM, kR, 0.1 * kR),
            Storakers::critical_dt(params(10.0, cb), kM, kR, 0.1 * kR));
}

TEST(Storakers, BondBreaksBeyondItsCutoffAndIsContinuousAtZero) {
  const auto p = params(10.0, 0.05);
  const double d = 6e-6;
  const auto s = press(p, d);
  const double residual = d - s.delta_el;
  // e(0) = 0: the tensile branch starts from zero force.
  EXPECT_NEAR(contact::evaluate(p, s, kin(residual * (1.0 - 1e-12))).first.normal, 0.0, 1e-9);
  EXPECT_EQ(s.bonded, 1.0);
  const auto end = test::drive(
      p, s, {residual - 1.01 * p.bond_cutoff * p.bond_length * kR}, 1e-4 * kR, kin(d),
      [](double, double, const auto&) {}, true);
  EXPECT_EQ(end.bonded, 0.0);
  EXPECT_EQ(contact::evaluate(p, end, kin(residual - 0.5 * p.bond_length * kR)).first.normal, 0.0);
  EXPECT_LE(Storakers::range(p, kR), p.bond_cutoff * p.bond_length * kR);
}

TEST(Storakers, HistoryMaxPressureFreezesAtTheHertzPeak) {
  auto p = params(10.0, 0.05);
  p.bond_pressure = contact::BondPressure::history_max;
  const auto a = press(p, 6e-6), b = press(p, 10e-6);
  EXPECT_DOUBLE_EQ(a.p0, b.p0); // Appendix C.5: frozen below delta_e ...
  p.bond_pressure = contact::BondPressure::branch;
  EXPECT_LT(press(p, 6e-6).p0, a.p0); // ... 1.5 x 2c^2 above the similarity pressure
}

TEST(Storakers, CycleDissipatesAndHalvingTheStepChangesLittle) {
  const auto p = params(10.0, 0.05);
  auto cycle = [&](double step) {
    double work = 0.0, last_f = 0.0, last_d = 0.0;
    test::drive(
        p, Storakers::State{}, {10e-6, 3e-6, 12e-6, -0.1 * kR}, step, kin(),
        [&](double d, double f, const auto&) {
          work += 0.5 * (f + last_f) * (d - last_d);
          last_f = f, last_d = d;
        },
        true);
    return work;
  };
  const double w = cycle(1e-9), w2 = cycle(0.5e-9);
  EXPECT_GT(w, 0.0);
  EXPECT_NEAR(w, w2, 1e-3 * w);
}

TEST(Storakers, SymmetryAndProbePurity) {
  auto p = params(10.0, 0.05);
  p.beta = contact::damping_beta(0.5);
  const auto s = press(p, 5e-6);
  auto k = kin(4.5e-6);
  k.overlap_rate = -0.01;
  k.v_tangential = {0.02, 0.0, 0.0};
  const auto a = contact::evaluate(p, s, k);
  const auto b = contact::evaluate(p, s, k);
  EXPECT_EQ(a.first.normal, b.first.normal);
  EXPECT_EQ(a.second.delta_max, b.second.delta_max);
  const auto [residual, force] = test::swap_residual(p, s, k);
  EXPECT_NEAR(residual, 0.0, 1e-15 * force);
}

TEST(Storakers, BondStiffnessIsTheSlopeAndBoundsTheTimeStep) {
  const double cb = 0.2;
  auto p = params(10.0, cb);
  const double d = 6e-6;
  const auto s = press(p, d);
  const double residual = d - s.delta_el;
  // In the bond: the reported stiffness is |dF/d(delta)| (central difference), pi R s0 e/x_c at
  // the bond's start, zero at its pull-off peak (x_c deep).
  const double k0 = contact::evaluate(p, s, kin(residual - 1e-9 * kR)).first.stiffness;
  EXPECT_NEAR(k0, M_PI * kR * cb * s.p0 * M_E / p.bond_length, 1e-6 * k0);
  for (const double depth : {0.2, 1.0, 2.5}) {
    const double x = residual - depth * p.bond_length * kR, h = 1e-6 * p.bond_length * kR;
    const double slope = (contact::evaluate(p, s, kin(x + h)).first.normal -
                          contact::evaluate(p, s, kin(x - h)).first.normal) /
                         (2.0 * h);
    const double k = contact::evaluate(p, s, kin(x)).first.stiffness;
    EXPECT_NEAR(k, std::abs(slope), 1e-5 * k0) << depth;
  }
  // With damping, the bond is damped like the other branches.
  p.beta = contact::damping_beta(0.5);
  auto moving = kin(residual - 0.5 * p.bond_length * kR);
  moving.overlap_rate = -0.01;
  const double still =
      contact::evaluate(p, s, kin(residual - 0.5 * p.bond_length * kR)).first.normal;
  EXPECT_LT(contact::evaluate(p, s, moving).first.normal, still);
  // The critical step counts the bond at its steepest, for a contact loaded to the overlap.
  const double hertz_dt = 2.0 * std::sqrt(kM / (2.0 * kE * std::sqrt(kR * 0.1 * kR)));
  const double s0 = cb * Storakers::loading(p, kR, 0.1 * kR).pressure;
  const double bond_dt = 2.0 * std::sqrt(kM / (M_PI * kR * s0 * M_E / p.bond_length));
  EXPECT_NEAR(Storakers::critical_dt(p, kM, kR, 0.1 * kR), std::min(hertz_dt, bond_dt),
              1e-12 * hertz_dt);
  EXPECT_LT(bond_dt, hertz_dt); // this strong, short bond is the stiffer
}

} // namespace tamp_tests::unit_storakers_test
