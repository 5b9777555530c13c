#pragma once
// The particles' pass of a velocity-Verlet step (World::advance): the closing half kick of the
// step before, where it was left open (v += dt/2 F/m, omega += dt/2 T/I, the velocity cap), this
// step's opening half kick with the same forces, the drift x += dt v, and the two largest
// displacements since the last neighbour-list build. With AVX-512 it takes eight particles at a
// time, with the same operations in the same order on each component, so the same bits: the pass
// was scalar, about 50 floating-point operations per particle, and a sixth of a wide size
// distribution's press (which holds 0.56 contacts per particle). Eight particles whose closed
// speed is NaN or over the cap are taken one at a time, as are the last n mod 8.
//
// With `mass`, the pass also sets each particle's force to its weight, m g, and its torque to
// zero, once its kicks have read them: the start of the next force sum, which the batched pair
// stage would otherwise set in a pass of its own over the particles (World::forces_preset_).
#include <cmath>
#include <cstddef>

#include "core/vec3.hpp"
#include "engine/largest_drifts.hpp"

namespace tamp::engine {

// The closing half kick of a particle and the velocity cap; returns |v|^2 before the cap (NaN for
// a runaway). Every closing of a step takes it from here: the pass, World::finish_step() and the
// copies of World::full_step_velocities().
inline double close_half_kick(Vec3& v, Vec3& omega, double kick_v, double kick_omega,
                              const Vec3& force, const Vec3& torque, double cap,
                              std::size_t& capped) noexcept {
  v += kick_v * force;
  omega += kick_omega * torque;
  const double v2 = norm2(v);
  if (cap > 0.0 && v2 > cap * cap) {
    v *= cap / std::sqrt(v2);
    ++capped;
  }
  return v2;
}

// The largest |v|^2 so far, folded one particle at a time: NaN compares false, so a NaN is taken.
inline double fold_speed2(double largest, double v2) noexcept {
  return !(v2 <= largest) ? v2 : largest;
}

struct IntegrationArrays {
  Vec3* x = nullptr;
  Vec3* v = nullptr;
  Vec3* omega = nullptr;
  Vec3* force = nullptr;              // read by the kicks; with `mass`, then set to m g
  Vec3* torque = nullptr;             // read by the kicks; with `mass`, then set to zero
  const double* kick_v = nullptr;     // dt/2 / m per particle
  const double* kick_omega = nullptr; // dt/2 / I per particle
  const Vec3* x_at_build = nullptr;   // null: no displacement measured
  const double* mass = nullptr;       // null: the forces and torques are left as they are
  // With `rows`, the pass also writes each particle's new position and its radius as its row of
  // the pair stage's scan (engine/position_radius_rows.hpp: x, y, z, r at rows + 4 i), which the
  // pair stage would otherwise copy in a pass of its own (3 % of a 200k bed's step) behind a
  // barrier.
  const double* radius = nullptr;
  double* rows = nullptr;
};

struct IntegrationStep {
  double dt = 0.0;
  double cap = 0.0;     // the velocity cap [m/s]; 0: none
  bool closing = false; // the step before was left open: close it first
  Vec3 gravity;         // g of the weights m g (with IntegrationArrays::mass)
};

struct IntegrationTotals {
  LargestDrifts drifts;    // of the displacements since the build (with x_at_build)
  double largest_v2 = 0.0; // fold_speed2 of the closed speeds (with closing)
  std::size_t capped = 0;  // particles the cap slowed
};

// Particles begin .. end-1: the best way this processor has.
void integrate_particles(const IntegrationArrays& a, const IntegrationStep& s, std::size_t begin,
                         std::size_t end, IntegrationTotals& out) noexcept;

// The two ways of it, for the tests: one particle at a time, and eight at a time (only where
// avx512_available(), engine/avx512.hpp).
void integrate_particles_one_by_one(const IntegrationArrays& a, const IntegrationStep& s,
                                    std::size_t begin, std::size_t end,
                                    IntegrationTotals& out) noexcept;
void integrate_particles_by_eight(const IntegrationArrays& a, const IntegrationStep& s,
                                  std::size_t begin, std::size_t end,
                                  IntegrationTotals& out) noexcept;

} // namespace tamp::engine
