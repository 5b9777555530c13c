#pragma once
// Candidate pairs for contacts: every pair (i < j) whose surfaces are closer than `skin`.
// The linked-cell search is the engine's; the brute-force search is its test oracle.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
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
  friend bool operator==(const PeriodicXY&, const PeriodicXY&) = default;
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

// Whether the centres at a and b are closer than `reach` (the nearest image): the one test of
// every search here, so that each gives the same pairs to the bit. (Symmetric to the bit: b - a is
// a - b negated, and its square the same.)
[[gnu::always_inline]] inline bool centres_within(const Vec3& a, const Vec3& b, double reach,
                                                  const PeriodicXY& periodic) {
  return norm2(periodic.image(b - a)) < reach * reach;
}

// Linked cells over the particles' bounding box (in x and y the box, when periodic: positions must
// be wrapped into it). For a wide size distribution, one grid per size level: the particles whose
// radii lie within a factor kLevelRatio of each other share a grid whose cells are as large as
// the shortest reach into it, r_min + r_max(level) + skin. Each particle searches its own level's
// grid, and for the pairs of two levels the particles of the level with fewer search the other's
// grid, the cells within their reach into it, r_i + r_max(level) + skin. Equal spheres have one
// level of cells 2 r + skin, each particle searching the 27 around its own. The result is sorted by
// (i, j), whatever the thread count or the levels. The search keeps its cells and per-thread lists
// from one call to the next, and writes into the caller's vector: once they have reached their
// size, a search allocates nothing.
class CellSearch {
public:
  // Radii within this factor share a level. A small sphere among large ones then meets, in its
  // own level's fine cells, only the small spheres it can reach, and the few large ones in their
  // coarse cells (seed 002's PSD 10, 81 % of its spheres in the smallest class: see
  // docs/performance.md).
  static constexpr double kLevelRatio = 2.0;
  static constexpr std::size_t kMaxLevels = 8; // the last takes every larger radius

  void find(const std::vector<Vec3>& x, const std::vector<double>& r, double skin,
            const PeriodicXY& periodic, std::vector<PairIndex>& out);

private:
  struct Grid {
    double r_max = 0.0;                                // the level's largest radius [m]
    double cell = 0.0, ex = 0.0, ey = 0.0;             // edges along z, x and y [m]
    double per_ex = 0.0, per_ey = 0.0, per_cell = 0.0; // their inverses
    long nx = 0, ny = 0, nz = 0;                       // cells per axis
    std::vector<std::uint32_t> cell_start, fill;       // by flat cell (z, y, x)
    std::vector<std::uint32_t> members;                // the level's particles, by cell

    // The cell holding point p (clamped into the grid; lo is the grid's corner).
    std::array<long, 3> cell_of(const Vec3& p, const Vec3& lo) const noexcept {
      return {std::clamp(static_cast<long>((p.x - lo.x) * per_ex), 0L, nx - 1),
              std::clamp(static_cast<long>((p.y - lo.y) * per_ey), 0L, ny - 1),
              std::min(nz - 1, static_cast<long>((p.z - lo.z) * per_cell))};
    }
  };
  std::vector<Grid> grids_;                      // one per non-empty level
  std::vector<std::uint8_t> level_;              // each particle's level
  std::vector<std::uint32_t> own_cell_;          // each particle's flat cell in its level's grid
  std::vector<std::vector<PairIndex>> local_;    // per thread: pairs (i, j > i) found by i
  std::vector<std::vector<PairIndex>> deferred_; // per thread: pairs (j, i) found by i > j
  std::vector<PairIndex> direct_, merged_deferred_;
};

// One search, with buffers of its own.
std::vector<PairIndex> find_pairs_cells(const std::vector<Vec3>& x, const std::vector<double>& r,
                                        double skin, const PeriodicXY& periodic = {});

// O(N^2) reference.
std::vector<PairIndex> find_pairs_brute_force(const std::vector<Vec3>& x,
                                              const std::vector<double>& r, double skin,
                                              const PeriodicXY& periodic = {});

} // namespace tamp::engine
