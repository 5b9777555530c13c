#pragma once
// The second step of each batch of the batched pair stage (World::compute_pair_forces_batched),
// after the scan has chosen its touching pairs (engine/pair_selection.hpp): both ends' masses,
// velocities and spins into the batch, and for Hertz-Mindlin's kernel each pair's tangential
// spring. It is copies alone, so the same bits either way. With AVX-512 it takes eight pairs at a
// time (each Vec3 loaded whole, eight transposed into vectors, one store per value and eight
// pairs): one at a time it was 17 scalar loads and stores per pair, 40 % of the pair stage's own
// code outside the kernels in a wide size distribution's run. Without AVX-512, one pair at a
// time.
#include <cstddef>
#include <cstdint>

#include "engine/contact_store.hpp"
#include "engine/pair_batch.hpp"
#include "engine/particle_store.hpp"

namespace tamp::engine {

// Pairs slot[0] .. slot[n-1] of c (n <= PairBatch::kCapacity) into batch lanes 0 .. n-1: mi, mj,
// vix .. vjz and wix .. wjz, and with `spring` xix, xiy and xiz (the first three words of each
// pair's State). Lanes n and beyond are left as they are.
void gather_pair_particles(const ContactStore& c, const ParticleStore& p, const std::uint32_t* slot,
                           std::size_t n, bool spring, PairBatch& batch) noexcept;

// The two ways of it, for the tests: one pair at a time, and eight at a time (only where
// avx512_available(), engine/avx512.hpp).
void gather_pair_particles_one_by_one(const ContactStore& c, const ParticleStore& p,
                                      const std::uint32_t* slot, std::size_t n, bool spring,
                                      PairBatch& batch) noexcept;
void gather_pair_particles_by_eight(const ContactStore& c, const ParticleStore& p,
                                    const std::uint32_t* slot, std::size_t n, bool spring,
                                    PairBatch& batch) noexcept;

} // namespace tamp::engine
