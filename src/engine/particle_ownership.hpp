#pragma once
// Which thread works on which particles where a stage must split them by particle: the shared
// sums of the pair stage and the walls' entries that follow them in the same parallel region
// (World::compute_pair_forces_batched), with no barrier between.
//
// Each thread owns one contiguous range of particles, the one its range of the pair stage's
// batches starts (World::mark_shared_particles). A thread sums the shared particles it owns, then
// meets every wall with the entries of its own particles, wall after wall: each particle gets its
// walls' forces in the fixed wall order, by one thread, after its pair forces, without a barrier
// per wall (an OpenMP barrier of two threads costs 1.3 us on a host whose cores are 440 ns apart,
// and a small bed's step holds a dozen).
//
// Any split gives the same bits: every stage's work on a particle is its own, in the same order.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace tamp::engine {

struct ParticleRange {
  std::size_t begin = 0, end = 0;
};

class ParticleOwnership {
public:
  // Thread t of `threads` owns the particles from the first particle i of its first pair on
  // (pairs[first_batch[t] * batch_size].i, the pairs being in increasing i), rounded down to a
  // multiple of eight, as the equal split of of() and the particles' pass take whole eights.
  template <class Pairs>
  void split_like_pairs(const Pairs& pairs, const std::vector<std::size_t>& first_batch,
                        std::size_t batch_size, std::size_t n_particles) {
    const std::size_t threads = first_batch.size() - 1;
    first_.assign(threads + 1, n_particles);
    first_[0] = 0;
    for (std::size_t t = 1; t < threads; ++t) {
      const std::size_t k = first_batch[t] * batch_size;
      // (A thread without pairs owns nothing.)
      const std::size_t i = k < pairs.size() ? pairs[k].i / 8 * 8 : n_particles;
      first_[t] = std::clamp(i, first_[t - 1], n_particles);
    }
  }

  // The particles of thread t of `threads` (of n): the split above where it was made for these,
  // else equal ranges of whole eights.
  ParticleRange of(std::size_t t, std::size_t threads, std::size_t n) const noexcept {
    if (first_.size() == threads + 1 && first_.back() == n) return {first_[t], first_[t + 1]};
    const std::size_t eights = (n + 7) / 8;
    return {std::min(n, eights * t / threads * 8), std::min(n, eights * (t + 1) / threads * 8)};
  }

  // Forgets the split (the particles were re-numbered, added or removed).
  void reset() noexcept { first_.clear(); }

private:
  std::vector<std::size_t> first_; // thread t owns [t] .. [t + 1] - 1
};

// The part of the increasing `list` (particle indices) that falls in `range`: positions b .. e-1.
inline ParticleRange part_in(const std::vector<std::uint32_t>& list, ParticleRange range) {
  const auto lo = std::lower_bound(list.begin(), list.end(), range.begin);
  const auto hi = std::lower_bound(lo, list.end(), range.end);
  return {static_cast<std::size_t>(lo - list.begin()), static_cast<std::size_t>(hi - list.begin())};
}

} // namespace tamp::engine
