#pragma once
// Candidate pairs for contacts: every pair (i < j) whose surfaces are closer than `skin`.
// The linked-cell search is the engine's; the brute-force search is its test oracle.
#include <cstdint>
#include <vector>

#include "core/vec3.hpp"

namespace tamp::engine {

struct PairIndex {
  std::uint32_t i, j; // canonical: i < j
  friend bool operator==(const PairIndex&, const PairIndex&) = default;
  friend bool operator<(const PairIndex& a, const PairIndex& b) {
    return a.i != b.i ? a.i < b.i : a.j < b.j;
  }
};

// Linked cells of edge >= 2 r_max + skin over the particles' bounding box. The result is sorted
// by (i, j), whatever the thread count.
std::vector<PairIndex> find_pairs_cells(const std::vector<Vec3>& x, const std::vector<double>& r,
                                        double skin);

// O(N^2) reference.
std::vector<PairIndex> find_pairs_brute_force(const std::vector<Vec3>& x,
                                              const std::vector<double>& r, double skin);

} // namespace tamp::engine
