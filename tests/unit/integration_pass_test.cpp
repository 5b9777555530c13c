// The particles' pass of a step (engine/integration_pass.hpp): eight at a time gives the bits of
// one at a time (positions, velocities, spins and the totals: the two largest displacements, the
// largest closed speed, the capped count) for every start and end modulo 8, with the step closed
// or not, with and without the displacements, with the cap, and with a NaN; with the weights
// (the next force sum's start, m g and a zero torque, set after the kicks) and without (the forces
// left as they were); and it returns with the vector registers' upper halves clean.
#include <cmath>
#include <cstddef>
#include <gtest/gtest.h>
#include <limits>
#include <random>
#include <vector>

#include "engine/avx512.hpp"
#include "engine/integration_pass.hpp"
#include "support/same_bits.hpp"
#include "support/vector_state.hpp"

namespace tamp_tests::unit_integration_pass_test {

using namespace tamp;
using namespace tamp::engine;
using test::same_bits;
using test::upper_vector_state_clean;

namespace {

struct Particles {
  std::vector<Vec3> x, v, omega, force, torque, x_at_build;
  std::vector<double> kick_v, kick_omega, mass, radius;
  std::vector<double> rows; // 4 per particle, a NaN where the pass wrote none

  IntegrationArrays arrays(bool drift, bool weights, bool with_rows) {
    return {x.data(),
            v.data(),
            omega.data(),
            force.data(),
            torque.data(),
            kick_v.data(),
            kick_omega.data(),
            drift ? x_at_build.data() : nullptr,
            weights ? mass.data() : nullptr,
            with_rows ? radius.data() : nullptr,
            with_rows ? rows.data() : nullptr};
  }
};

// n particles with speeds of order 1 m/s (a few of them 5 m/s: over a cap of 3), displacements
// since the build of order 1e-5 m, and kicks of every magnitude a bed has.
Particles draw(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto vec = [&](double scale) {
    return Vec3{scale * u(rng), scale * u(rng), scale * u(rng)};
  };
  Particles p;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 x = vec(1e-2);
    p.x_at_build.push_back(x);
    p.x.push_back(x + vec(1e-5));
    p.v.push_back(vec(i % 13 == 5 ? 5.0 : 1.0));
    p.omega.push_back(vec(1e3));
    p.force.push_back(vec(1e-3));
    p.torque.push_back(vec(1e-7));
    p.kick_v.push_back(std::pow(10.0, 1.0 + 2.0 * u(rng)));
    p.kick_omega.push_back(std::pow(10.0, 5.0 + 2.0 * u(rng)));
    p.mass.push_back(std::pow(10.0, -6.0 + 2.0 * u(rng)));
    p.radius.push_back(1e-4 * (1.5 + u(rng)));
  }
  p.rows.assign(4 * n, std::numeric_limits<double>::quiet_NaN());
  return p;
}

bool same_vec(const Vec3& a, const Vec3& b) {
  return same_bits(a.x, b.x) && same_bits(a.y, b.y) && same_bits(a.z, b.z);
}

void expect_same(const std::vector<Vec3>& a, const std::vector<Vec3>& b, const char* what) {
  for (std::size_t i = 0; i < a.size(); ++i)
    EXPECT_TRUE(same_vec(a[i], b[i])) << what << " of particle " << i;
}

void expect_same(const IntegrationTotals& a, const IntegrationTotals& b) {
  EXPECT_TRUE(same_bits(a.drifts.first, b.drifts.first)) << a.drifts.first << " " << b.drifts.first;
  EXPECT_TRUE(same_bits(a.drifts.second, b.drifts.second))
      << a.drifts.second << " " << b.drifts.second;
  EXPECT_TRUE(same_bits(a.largest_v2, b.largest_v2)) << a.largest_v2 << " " << b.largest_v2;
  EXPECT_EQ(a.capped, b.capped);
}

// Both ways over begin .. end of the same particles; each result compared.
// With `weights`, the forces and torques of begin .. end-1 are then m g and zero, and the others'
// as they were; without, every force and torque is as it was. With `rows`, the rows of begin ..
// end-1 are then the new positions and the radii (as PositionRadiusRows::copy() writes them), the
// others' untouched.
void compare(const Particles& start, std::size_t begin, std::size_t end, const IntegrationStep& s,
             bool drift, bool weights, IntegrationTotals* totals = nullptr, bool rows = true) {
  Particles one = start, eight = start;
  IntegrationTotals t1, t8;
  integrate_particles_one_by_one(one.arrays(drift, weights, rows), s, begin, end, t1);
  integrate_particles_by_eight(eight.arrays(drift, weights, rows), s, begin, end, t8);
  EXPECT_TRUE(upper_vector_state_clean()) << "begin " << begin << " end " << end;
  expect_same(one.x, eight.x, "position");
  expect_same(one.v, eight.v, "velocity");
  expect_same(one.omega, eight.omega, "spin");
  expect_same(one.force, eight.force, "force");
  expect_same(one.torque, eight.torque, "torque");
  expect_same(t1, t8);
  for (std::size_t i = 0; i < start.x.size(); ++i) {
    const bool set = weights && i >= begin && i < end;
    const Vec3 weight{start.mass[i] * s.gravity.x, start.mass[i] * s.gravity.y,
                      start.mass[i] * s.gravity.z};
    EXPECT_TRUE(same_vec(eight.force[i], set ? weight : start.force[i])) << "force of " << i;
    EXPECT_TRUE(same_vec(eight.torque[i], set ? Vec3{} : start.torque[i])) << "torque of " << i;
    for (const Particles* q : {&one, &eight}) {
      const double* row = q->rows.data() + 4 * i;
      if (rows && i >= begin && i < end) {
        EXPECT_TRUE(same_bits(row[0], q->x[i].x) && same_bits(row[1], q->x[i].y) &&
                    same_bits(row[2], q->x[i].z) && same_bits(row[3], q->radius[i]))
            << "row of " << i;
      } else {
        EXPECT_TRUE(std::isnan(row[0]) && std::isnan(row[3])) << "row of " << i << " written";
      }
    }
  }
  if (totals != nullptr) *totals = t1;
}

// A step of 1 us with a gravity that has all three components (a tilted die).
IntegrationStep step_of(double cap, bool closing) {
  IntegrationStep s;
  s.dt = 1e-6;
  s.cap = cap;
  s.closing = closing;
  s.gravity = {0.3, -1.7, -9.81};
  return s;
}

} // namespace

TEST(IntegrationPass, EightAtATimeGivesTheBitsOfOneAtATime) {
  if (!avx512_available()) GTEST_SKIP() << "no AVX-512 on this machine";
  const Particles p = draw(75, 1);
  std::size_t capped = 0;
  for (const bool closing : {false, true})
    for (const bool drift : {false, true})
      for (const double cap : {0.0, 3.0})
        for (std::size_t begin = 0; begin < 9; ++begin)
          for (std::size_t end = 60; end <= 75; ++end) {
            IntegrationTotals t;
            compare(p, begin, end, step_of(cap, closing), drift, (begin + end) % 2 == 0, &t,
                    (begin + end) % 3 != 0);
            capped += t.capped;
            EXPECT_TRUE(!drift || t.drifts.second > 0.0);
            EXPECT_TRUE(!closing || t.largest_v2 > 0.0);
          }
  EXPECT_GT(capped, 100u) << "the cap was met: the eights taken one at a time were compared";
}

TEST(IntegrationPass, ANaNForceGivesTheBitsOfOneAtATime) {
  if (!avx512_available()) GTEST_SKIP() << "no AVX-512 on this machine";
  Particles p = draw(40, 2);
  p.force[19].y = std::numeric_limits<double>::quiet_NaN(); // a runaway
  IntegrationTotals t;
  for (const bool closing : {true, false}) { // taken one at a time, and eight at a time
    for (const bool weights : {false, true})
      compare(p, 0, 40, step_of(0.0, closing), true, weights, &t);
    EXPECT_TRUE(std::isnan(t.drifts.first)) << "the NaN position reaches the drift test";
  }
  // With the closing kick the NaN speed is folded in, and later particles' speeds follow it.
  compare(p, 0, 20, step_of(0.0, true), true, true, &t);
  EXPECT_TRUE(std::isnan(t.largest_v2));
}

TEST(IntegrationPass, TheLargestDisplacementsAreFoundInAnyLane) {
  if (!avx512_available()) GTEST_SKIP() << "no AVX-512 on this machine";
  // Each particle in turn has the largest displacement, and the next one the second: every lane
  // of an eight, and two in one eight.
  for (std::size_t far = 0; far + 1 < 32; ++far) {
    Particles p = draw(32, 3);
    p.x[far] = p.x_at_build[far] + Vec3{3e-4, 0.0, 0.0};
    p.x[far + 1] = p.x_at_build[far + 1] + Vec3{0.0, -2e-4, 0.0};
    IntegrationTotals t;
    compare(p, 0, 32, step_of(0.0, false), true, false, &t);
    EXPECT_NEAR(std::sqrt(t.drifts.first), 3e-4, 1e-5) << far;
    EXPECT_NEAR(std::sqrt(t.drifts.second), 2e-4, 1e-5) << far;
  }
}

} // namespace tamp_tests::unit_integration_pass_test
