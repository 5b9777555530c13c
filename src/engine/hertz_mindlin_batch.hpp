#pragma once
// Hertz-Mindlin for a batch of touching particle pairs at once, as a structure of arrays, so that
// the compiler evaluates several contacts per instruction (SSE2: 2, AVX2: 4, AVX-512: 8 doubles).
//
// It is the same law as contact/hertz_mindlin.hpp with the engine's kinematics around it, written
// branch-free: every operation is the scalar path's, in the same order and without contraction
// into fused multiply-adds, so a batch gives the scalar path's bits exactly (tested in
// tests/unit/test_hertz_mindlin_batch.cpp, and by the die benchmark's punch force). The scalar path
// stays the reference and serves every other law, rolling friction and cohesion.
#include <cstddef>
#include <cstdint>

#include "contact/hertz_mindlin.hpp"

namespace tamp::engine {

struct HertzMindlinBatch {
  static constexpr std::size_t kCapacity = 64; // ~18 KiB of arrays: stays in the L1 cache
  std::size_t size = 0;

  // In, per contact: j's position less i's (nearest image), radii, masses, velocities, spins, and
  // the stored tangential spring.
  alignas(64) double dx[kCapacity], dy[kCapacity], dz[kCapacity];
  alignas(64) double ri[kCapacity], rj[kCapacity], mi[kCapacity], mj[kCapacity];
  alignas(64) double vix[kCapacity], viy[kCapacity], viz[kCapacity];
  alignas(64) double vjx[kCapacity], vjy[kCapacity], vjz[kCapacity];
  alignas(64) double wix[kCapacity], wiy[kCapacity], wiz[kCapacity];
  alignas(64) double wjx[kCapacity], wjy[kCapacity], wjz[kCapacity];
  alignas(64) double xix[kCapacity], xiy[kCapacity], xiz[kCapacity];

  // Out: the force on j, its normal part, the torques on i and j, the new spring, overlap / R*.
  alignas(64) double fx[kCapacity], fy[kCapacity], fz[kCapacity], fn[kCapacity];
  alignas(64) double tix[kCapacity], tiy[kCapacity], tiz[kCapacity];
  alignas(64) double tjx[kCapacity], tjy[kCapacity], tjz[kCapacity];
  alignas(64) double ox[kCapacity], oy[kCapacity], oz[kCapacity];
  alignas(64) double overlap_ratio[kCapacity];
};

// Evaluates contacts 0 .. batch.size-1 (each with |d| <= R_i + R_j) at time step dt, without
// rolling friction.
void evaluate_hertz_mindlin_batch(const contact::HertzMindlin::Params& params, double dt,
                                  HertzMindlinBatch& batch) noexcept;

} // namespace tamp::engine
