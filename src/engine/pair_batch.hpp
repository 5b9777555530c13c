#pragma once
// Touching particle pairs gathered into a batch, as a structure of arrays, so that the compiler
// evaluates several contacts per instruction (SSE2: 2, AVX2: 4, AVX-512: 8 doubles).
//
// Four kernels: Hertz-Mindlin in full (kinematics, law, spring, torques); the kinematics alone
// for every other law, whose normal force the engine then takes from a batched normal part
// (engine/normal_batch.hpp: Luding, tabulated, EEPA at 3/2, So et al.) or contact by contact
// from the law's own function; the tangential springs, forces and torques of those laws; and the
// rolling torques, for any law. All four are written branch-free:
// every operation is the scalar path's (World::compute_pair_forces, the laws' evaluate(),
// tangential_spring()), in the same order and without contraction into fused multiply-adds, so a
// batch gives the scalar path's bits exactly (tests/unit/ pair_batch_test.cpp, and the die
// benchmark's punch force). The scalar path stays the reference.
#include <cstddef>
#include <cstdint>

#include "contact/hertz_mindlin.hpp"

namespace tamp::engine {

struct PairBatch {
  static constexpr std::size_t kCapacity = 64; // ~30 KiB of arrays: stays in the L1 cache
  std::size_t size = 0;
  // The vectorised loops run over the contacts and the lanes up to the next multiple of the widest
  // vector (AVX-512: 8 doubles): a loop's remainder runs in narrower vectors and scalars, costing
  // as much as the whole vectors before it (Hertz-Mindlin, 23 contacts: 452 ns; 24: 276 ns). Those
  // extra lanes hold what earlier contacts left there, or the zeros the batch is made with (every
  // array below starts zeroed): finite values or, from zeros, NaN, and no floating-point trap is
  // enabled. What they compute is never read; loops that store into the engine (histories, forces)
  // and the laws' scalar loops run over `size` alone.
  static constexpr std::size_t kLanes = 8;
  std::size_t lanes() const noexcept { return (size + kLanes - 1) / kLanes * kLanes; }
  static_assert(kCapacity % kLanes == 0);

  // In, per contact: j's position less i's (nearest image), radii, masses, velocities, spins, and
  // (Hertz-Mindlin) the stored tangential spring.
  alignas(64) double dx[kCapacity]{}, dy[kCapacity]{}, dz[kCapacity]{};
  alignas(64) double ri[kCapacity]{}, rj[kCapacity]{}, mi[kCapacity]{}, mj[kCapacity]{};
  alignas(64) double vix[kCapacity]{}, viy[kCapacity]{}, viz[kCapacity]{};
  alignas(64) double vjx[kCapacity]{}, vjy[kCapacity]{}, vjz[kCapacity]{};
  alignas(64) double wix[kCapacity]{}, wiy[kCapacity]{}, wiz[kCapacity]{};
  alignas(64) double wjx[kCapacity]{}, wjy[kCapacity]{}, wjz[kCapacity]{};
  alignas(64) double xix[kCapacity]{}, xiy[kCapacity]{}, xiz[kCapacity]{};

  // Out of both kernels: overlap / R*, and the arms from each centre to the contact point.
  alignas(64) double overlap_ratio[kCapacity]{};
  alignas(64) double aix[kCapacity]{}, aiy[kCapacity]{}, aiz[kCapacity]{};
  alignas(64) double ajx[kCapacity]{}, ajy[kCapacity]{}, ajz[kCapacity]{};
  // Out of the kinematics kernel: what a law sees (contact/kinematics.hpp).
  alignas(64) double nx[kCapacity]{}, ny[kCapacity]{}, nz[kCapacity]{};
  alignas(64) double overlap[kCapacity]{}, overlap_rate[kCapacity]{};
  alignas(64) double vtx[kCapacity]{}, vty[kCapacity]{}, vtz[kCapacity]{};
  alignas(64) double r_eff[kCapacity]{}, m_eff[kCapacity]{};
  // Out of the Hertz-Mindlin kernel: the force on j, its normal part, the torques on i and j, and
  // the new spring.
  alignas(64) double fx[kCapacity]{}, fy[kCapacity]{}, fz[kCapacity]{}, fn[kCapacity]{};
  alignas(64) double tix[kCapacity]{}, tiy[kCapacity]{}, tiz[kCapacity]{};
  alignas(64) double tjx[kCapacity]{}, tjy[kCapacity]{}, tjz[kCapacity]{};
  alignas(64) double ox[kCapacity]{}, oy[kCapacity]{}, oz[kCapacity]{};
  // In, for finish_tangential_batch: each contact's spring stiffness, damping and Coulomb limit
  // as its law set them (with fn, the law's normal force, and the spring in xi).
  alignas(64) double kt[kCapacity]{}, ct[kCapacity]{}, limit[kCapacity]{};
  // In, for add_rolling_torques_batch: the moments of inertia of i and j.
  alignas(64) double inertia_i[kCapacity]{}, inertia_j[kCapacity]{};
  // In and out of a batched normal part (engine/normal_batch.hpp): the law's own history values
  // (Luding: [0] the largest overlap; the tabulated law: [0] h_max, [1] F0, [2] a0; Storakers:
  // [0] .. [4] its State's five).
  static constexpr std::size_t kHistoryValues = 5;
  alignas(64) double history[kHistoryValues][kCapacity]{};
};

// The calling thread's batch, zeroed once and then reused by the batched pair and wall paths:
// what earlier batches leave in it is what the lanes past `size` may hold anyway (above).
// Zeroing a fresh one on the stack at each call (four times a step in a die) was 1 % of a wide
// size distribution's run.
inline PairBatch& this_threads_batch() noexcept {
  thread_local PairBatch batch;
  return batch;
}

// Hertz-Mindlin for contacts 0 .. batch.size-1 (each with |d| <= R_i + R_j) at time step dt,
// without rolling friction (add_rolling_torques_batch adds it).
void evaluate_hertz_mindlin_batch(const contact::HertzMindlin::Params& params, double dt,
                                  PairBatch& batch) noexcept;

// After the kinematics kernel and a law's normal part (kt, ct, limit, fn): the tangential springs
// (ox, oy, oz), the forces on j (fx, fy, fz) and the torques of the arms (tix .. tjz, without
// rolling friction), as tangential_spring() and the scalar path compute them. With
// `drop_soft_springs` (Storakers' law), a contact whose spring stiffness is not positive gets no
// tangential force and its spring restarts from zero, as the law does it.
void finish_tangential_batch(double dt, contact::CoulombLimit mode, bool drop_soft_springs,
                             PairBatch& batch) noexcept;

// After a kernel that set fn and the arms' torques: rolling friction mu_r > 0 of constant torque
// (contact/rolling/constant_torque.hpp) added to the torques on i and j, from the spins, radii
// and moments of inertia in the batch, as rolling_torque() and the scalar path compute it.
void add_rolling_torques_batch(double mu_r, double dt, PairBatch& batch) noexcept;

// The kinematics of contacts 0 .. batch.size-1, for any law.
void compute_batch_kinematics(PairBatch& batch) noexcept;

} // namespace tamp::engine
