#pragma once
// Sums that give the same bits on any thread count: partial sums over fixed-size blocks (the
// block boundaries do not depend on the number of threads), then a serial sum of the partials.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace tamp::engine {

inline constexpr std::size_t kSumBlock = 4096;

template <class T, class F> T deterministic_sum(std::size_t n, F term) {
  const std::size_t blocks = (n + kSumBlock - 1) / kSumBlock;
  if (blocks <= 1) { // one block: the same bits without the allocation
    T s{};
    for (std::size_t i = 0; i < n; ++i) s += term(i);
    return T{} + s;
  }
  std::vector<T> partial(blocks, T{});
#pragma omp parallel for schedule(static)
  for (std::size_t b = 0; b < blocks; ++b) {
    T s{};
    const std::size_t end = (b + 1) * kSumBlock < n ? (b + 1) * kSumBlock : n;
    for (std::size_t i = b * kSumBlock; i < end; ++i) s += term(i);
    partial[b] = s;
  }
  T total{};
  for (const T& p : partial) total += p;
  return total;
}

// The same sum as deterministic_sum(n, ...) of the terms of entries, where entry k is item
// indices[k] (increasing) with term(k), and every other item of 0 .. n-1 is exactly zero: the
// same blocks of items, each summed in order; the zeros left out change no bit (a sum that starts
// at +0 never becomes -0).
template <class T, class F>
T deterministic_sum_over(const std::vector<std::uint32_t>& indices, std::size_t n, F term) {
  const std::size_t blocks = (n + kSumBlock - 1) / kSumBlock;
  if (blocks <= 1) {
    T s{};
    for (std::size_t k = 0; k < indices.size(); ++k) s += term(k);
    return T{} + s;
  }
  // Each block's run of entries summed in a register, as deterministic_sum does: adding into
  // partial[block] in memory instead chains every add through a store and a load, which made
  // these sums a tenth of a cohesive bed's step (when such a bed gave every particle an entry).
  std::vector<T> partial(blocks, T{});
  for (std::size_t k = 0; k < indices.size();) {
    const std::size_t block = indices[k] / kSumBlock;
    T s{};
    for (; k < indices.size() && indices[k] / kSumBlock == block; ++k) s += term(k);
    partial[block] = s;
  }
  T total{};
  for (const T& p : partial) total += p;
  return total;
}

} // namespace tamp::engine
