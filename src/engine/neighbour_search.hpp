#pragma once
// Candidate pairs for contacts: every pair (i < j) whose surfaces are closer than `skin`.
// The linked-cell search is the engine's; the brute-force search is its test oracle.
#include <cmath>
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

// Periodic boundaries in x and y (a periodic box, seed 000): the box [x0, x0 + lx) x [y0, y0 + ly)
// repeats in both directions; lx = 0 means not periodic. Pairs are found across its sides, and
// distances are those of the nearest image.
struct PeriodicXY {
  double x0 = 0.0, y0 = 0.0, lx = 0.0, ly = 0.0; // [m]
  bool on() const noexcept { return lx > 0.0; }
  // The shortest of d's images (d a difference of positions).
  Vec3 image(Vec3 d) const noexcept {
    if (!on()) return d;
    d.x -= lx * std::round(d.x / lx);
    d.y -= ly * std::round(d.y / ly);
    return d;
  }
  // x moved into the box by whole periods.
  Vec3 wrapped(Vec3 x) const noexcept {
    if (!on()) return x;
    x.x -= lx * std::floor((x.x - x0) / lx);
    x.y -= ly * std::floor((x.y - y0) / ly);
    return x;
  }
};

// Linked cells over the particles' bounding box (in x and y the box, when periodic: positions must
// be wrapped into it), of edge 2 r_max + skin, or half of it for a wide size distribution, where
// each particle searches the cells within its own reach r_i + r_max + skin. The result is sorted
// by (i, j), whatever the thread count. The search keeps its cells and per-thread lists from one
// call to the next, and writes into the caller's vector: once they have reached their size, a
// search allocates nothing.
class CellSearch {
public:
  void find(const std::vector<Vec3>& x, const std::vector<double>& r, double skin,
            const PeriodicXY& periodic, std::vector<PairIndex>& out);

private:
  std::vector<std::int32_t> cx_, cy_, cz_; // each particle's cell
  std::vector<std::uint32_t> cell_start_, members_, fill_;
  std::vector<std::vector<PairIndex>> local_; // per thread
};

// One search, with buffers of its own.
std::vector<PairIndex> find_pairs_cells(const std::vector<Vec3>& x, const std::vector<double>& r,
                                        double skin, const PeriodicXY& periodic = {});

// O(N^2) reference.
std::vector<PairIndex> find_pairs_brute_force(const std::vector<Vec3>& x,
                                              const std::vector<double>& r, double skin,
                                              const PeriodicXY& periodic = {});

} // namespace tamp::engine
