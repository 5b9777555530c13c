#include "engine/neighbour_search.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <omp.h>

#include "engine/buffer_growth.hpp"

namespace tamp::engine {

std::vector<PairIndex> find_pairs_brute_force(const std::vector<Vec3>& x,
                                              const std::vector<double>& r, double skin,
                                              const PeriodicXY& periodic) {
  std::vector<PairIndex> out;
  const auto n = static_cast<std::uint32_t>(x.size());
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t j = i + 1; j < n; ++j)
      if (centres_within(x[i], x[j], r[i] + r[j] + skin, periodic)) out.push_back({i, j});
  return out;
}

std::vector<PairIndex> find_pairs_cells(const std::vector<Vec3>& x, const std::vector<double>& r,
                                        double skin, const PeriodicXY& periodic) {
  CellSearch search;
  std::vector<PairIndex> out;
  search.find(x, r, skin, periodic, out);
  return out;
}

void CellSearch::find(const std::vector<Vec3>& x, const std::vector<double>& r, double skin,
                      const PeriodicXY& periodic, std::vector<PairIndex>& out) {
  out.clear();
  const std::size_t n = x.size();
  if (n < 2) return;
  Vec3 lo = x[0], hi = x[0];
  double r_max = 0.0, r_min = r[0];
  for (std::size_t i = 0; i < n; ++i) {
    lo = {std::min(lo.x, x[i].x), std::min(lo.y, x[i].y), std::min(lo.z, x[i].z)};
    hi = {std::max(hi.x, x[i].x), std::max(hi.y, x[i].y), std::max(hi.z, x[i].z)};
    r_max = std::max(r_max, r[i]);
    r_min = std::min(r_min, r[i]);
  }
  const bool wrap = periodic.on();
  if (wrap) lo.x = periodic.x0, lo.y = periodic.y0;

  // The size levels: level k holds the radii in [r_min f^k, r_min f^(k+1)), f = kLevelRatio,
  // the last level everything above. Empty levels get no grid.
  std::array<std::size_t, kMaxLevels> grid_of{};
  std::array<double, kMaxLevels> level_r_max{};
  std::array<std::size_t, kMaxLevels> level_count{};
  level_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t k = 0;
    for (double bound = r_min * kLevelRatio; k + 1 < kMaxLevels && r[i] >= bound;
         bound *= kLevelRatio)
      ++k;
    level_[i] = static_cast<std::uint8_t>(k);
    level_r_max[k] = std::max(level_r_max[k], r[i]);
    ++level_count[k];
  }
  std::size_t levels = 0;
  for (std::size_t k = 0; k < kMaxLevels; ++k)
    if (level_count[k] > 0) grid_of[k] = levels++;
  grids_.resize(levels);
  // Which level's particles search for the pairs of two levels: the one with fewer particles,
  // whose reach spans more of the other's cells but which are fewer queries (see below).
  std::array<std::array<bool, kMaxLevels>, kMaxLevels> searches{};
  {
    std::array<std::size_t, kMaxLevels> count{};
    for (std::size_t k = 0; k < kMaxLevels; ++k)
      if (level_count[k] > 0) count[grid_of[k]] = level_count[k];
    for (std::size_t a = 0; a < levels; ++a)
      for (std::size_t b = 0; b < levels; ++b)
        searches[a][b] = a == b || count[a] < count[b] || (count[a] == count[b] && a > b);
  }

  // Cells per axis for an edge of at least `c`; a periodic axis divides its period evenly.
  auto cells = [&](double span, double c, double period) {
    if (period > 0) return std::max(1L, static_cast<long>(period / c));
    return static_cast<long>(span / c) + 1;
  };
  auto dims = [&](double c) {
    return std::array<long, 3>{cells(hi.x - lo.x, c, periodic.lx),
                               cells(hi.y - lo.y, c, periodic.ly), cells(hi.z - lo.z, c, 0.0)};
  };
  // A stray particle far away must not make a grid explode: its cells grow until the grid has at
  // most ~8 cells per particle of the bed.
  const double max_cells = 8.0 * static_cast<double>(n) + 64.0;
  for (std::size_t k = 0; k < kMaxLevels; ++k) {
    if (level_count[k] == 0) continue;
    Grid& g = grids_[grid_of[k]];
    g.r_max = level_r_max[k];
    // The edge is the shortest reach of a particle into this level, r_min + r_max(level) + skin:
    // for equal spheres 2 r + skin, each particle searching its own cell and the 26 around it.
    // Larger particles search as many cells as their reach spans, skipping those wholly beyond
    // it.
    g.cell = r_min + g.r_max + skin;
    auto d = dims(g.cell);
    while (static_cast<double>(d[0]) * static_cast<double>(d[1]) * static_cast<double>(d[2]) >
           max_cells) {
      g.cell *= 1.25;
      d = dims(g.cell);
    }
    g.nx = d[0], g.ny = d[1], g.nz = d[2];
    g.ex = wrap ? periodic.lx / static_cast<double>(g.nx) : g.cell;
    g.ey = wrap ? periodic.ly / static_cast<double>(g.ny) : g.cell;
    // (a product for the quotient in the loops below: it may round the other way only within a
    // few units in the last place of a cell's face, far inside the reach's margin of 1e-9)
    g.per_ex = 1.0 / g.ex;
    g.per_ey = 1.0 / g.ey;
    g.per_cell = 1.0 / g.cell;
    g.cell_start.assign(static_cast<std::size_t>(g.nx * g.ny * g.nz) + 1, 0);
    g.members.resize(level_count[k]);
  }
  own_cell_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    Grid& g = grids_[grid_of[level_[i]]];
    const auto [cx, cy, cz] = g.cell_of(x[i], lo);
    own_cell_[i] = static_cast<std::uint32_t>((cz * g.ny + cy) * g.nx + cx);
    ++g.cell_start[own_cell_[i] + 1];
  }
  for (Grid& g : grids_) {
    for (std::size_t c = 0; c + 1 < g.cell_start.size(); ++c)
      g.cell_start[c + 1] += g.cell_start[c];
    g.fill.assign(g.cell_start.begin(), g.cell_start.end() - 1);
  }
  for (std::size_t i = 0; i < n; ++i) {
    Grid& g = grids_[grid_of[level_[i]]];
    g.members[g.fill[own_cell_[i]]++] = static_cast<std::uint32_t>(i);
  }
  // The neighbouring cell index along an axis of `count` cells, or -1 off a closed axis; with
  // fewer than three cells a periodic axis meets the same cell twice (the pairs are deduplicated).
  auto neighbour = [wrap](long c, long step, long count, bool periodic_axis) {
    const long k = c + step;
    if (periodic_axis && wrap) return ((k % count) + count) % count;
    return k < 0 || k >= count ? -1L : k;
  };

  // Each particle searches its own level's grid for partners j > i, and the grids of the levels
  // that `searches` gives it for all its partners there: a pair of two levels is found once, by
  // the particle of the level with fewer. (For seed 002's PSD 10, most spheres small: 1.3 ms a
  // search where the large spheres search the small ones' fine cells, 1.9 ms the other way, each
  // small sphere visiting the rows of two coarse grids for the few large ones; 2.5 ms with one
  // grid.) A partner j > i goes to i's own list; a partner j < i to the deferred pairs (j, i),
  // which are sorted and merged afterwards. Each
  // thread takes one contiguous range of i (schedule(static)), so concatenating the per-thread
  // lists in thread order keeps the (i, j) order.
  const int nthreads = omp_get_max_threads();
  local_.resize(static_cast<std::size_t>(nthreads));
  deferred_.resize(static_cast<std::size_t>(nthreads));
#pragma omp parallel num_threads(nthreads)
  {
    const auto thread = static_cast<std::size_t>(omp_get_thread_num());
    auto& mine = local_[thread];
    auto& later = deferred_[thread];
    mine.clear();
    later.clear();
    // This thread's share of the room of the list: a list that grows a little does not move.
    mine.reserve(out.capacity() / static_cast<std::size_t>(nthreads));
    std::vector<std::uint32_t> js;
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      js.clear();
      const auto own = grid_of[level_[i]];
      for (std::size_t level = 0; level < grids_.size(); ++level) {
        if (!searches[own][level]) continue;
        const Grid& g = grids_[level];
        // How many of the level's cells each way i can reach, and (where the reach spans more
        // than one cell) the distance from i to the cells `steps` away along an axis whose edge
        // is `e`, `u` being i's place in its own cell: cells at or beyond the reach, by a margin
        // above round-off, hold no partner.
        const double reach = r[i] + g.r_max + skin;
        const double reach2 = reach * reach * (1.0 + 1e-9);
        const auto span = [&](double e, double per_e) { // ceil(reach / e), without a libm call
          const auto cells_within = static_cast<long>(reach * per_e);
          return static_cast<double>(cells_within) * e < reach ? cells_within + 1 : cells_within;
        };
        const long sx = span(g.ex, g.per_ex), sy = span(g.ey, g.per_ey),
                   sz = span(g.cell, g.per_cell);
        const bool prune = sx > 1 || sy > 1 || sz > 1;
        const auto [cx, cy, cz] = g.cell_of(x[i], lo);
        const double ux = x[i].x - lo.x - static_cast<double>(cx) * g.ex;
        const double uy = x[i].y - lo.y - static_cast<double>(cy) * g.ey;
        const double uz = x[i].z - lo.z - static_cast<double>(cz) * g.cell;
        const auto gap2 = [](long steps, double e, double u) {
          const double gap = steps > 0   ? static_cast<double>(steps) * e - u
                             : steps < 0 ? u + static_cast<double>(-steps - 1) * e
                                         : 0.0;
          return gap > 0.0 ? gap * gap : 0.0;
        };
        const auto check = [&](std::uint32_t first, std::uint32_t last) {
          if (level == own) {
            for (std::uint32_t k = first; k < last; ++k) {
              const std::uint32_t j = g.members[k];
              if (j > i && centres_within(x[i], x[j], r[i] + r[j] + skin, periodic))
                js.push_back(j);
            }
            return;
          }
          for (std::uint32_t k = first; k < last; ++k) {
            const std::uint32_t j = g.members[k];
            if (!centres_within(x[i], x[j], r[i] + r[j] + skin, periodic)) continue;
            if (j > i)
              js.push_back(j);
            else
              later.push_back({j, static_cast<std::uint32_t>(i)});
          }
        };
        for (long dz = -sz; dz <= sz; ++dz) {
          const long z = neighbour(cz, dz, g.nz, false);
          const double gz = prune ? gap2(dz, g.cell, uz) : 0.0;
          if (z < 0 || gz >= reach2) continue;
          for (long dy = -sy; dy <= sy; ++dy) {
            const long y = neighbour(cy, dy, g.ny, true);
            const double gzy = prune ? gz + gap2(dy, g.ey, uy) : 0.0;
            if (y < 0 || gzy >= reach2) continue;
            const long row = (z * g.ny + y) * g.nx;
            if (!wrap) {
              // The row's cells within reach are neighbours in memory too: their members are
              // one run (a loop per cell cost more than its few members did).
              long first = std::max(0L, cx - sx), last = std::min(g.nx - 1, cx + sx);
              if (prune) {
                const double half = std::sqrt(reach2 - gzy); // of the row's reach along x
                // (truncation for floor, without a libm call: below zero both give `first` 0)
                first = std::max(first, static_cast<long>((x[i].x - lo.x - half) * g.per_ex));
                last = std::min(last, static_cast<long>((x[i].x - lo.x + half) * g.per_ex));
              }
              if (first <= last)
                check(g.cell_start[static_cast<std::size_t>(row + first)],
                      g.cell_start[static_cast<std::size_t>(row + last + 1)]);
              continue;
            }
            for (long dx = -sx; dx <= sx; ++dx) {
              const long xx = neighbour(cx, dx, g.nx, true);
              if (xx < 0 || (prune && gzy + gap2(dx, g.ex, ux) >= reach2)) continue;
              const auto c = static_cast<std::size_t>(row + xx);
              check(g.cell_start[c], g.cell_start[c + 1]);
            }
          }
        }
      }
      std::sort(js.begin(), js.end());
      if (wrap) js.erase(std::unique(js.begin(), js.end()), js.end());
      for (const std::uint32_t j : js) mine.push_back({static_cast<std::uint32_t>(i), j});
    }
  }
  std::size_t total = 0, total_deferred = 0;
  for (const auto& l : local_) total += l.size();
  for (const auto& l : deferred_) total_deferred += l.size();
  reserve_with_headroom(out, total + total_deferred);
  if (total_deferred == 0) { // one level (equal spheres), or no pair across levels
    for (const auto& l : local_) out.insert(out.end(), l.begin(), l.end());
    return;
  }
  // The pairs in order: the threads' own lists are each sorted, and in thread order; the deferred
  // ones, sorted, merge into them.
  direct_.clear();
  for (const auto& l : local_) direct_.insert(direct_.end(), l.begin(), l.end());
  merged_deferred_.clear();
  for (const auto& l : deferred_)
    merged_deferred_.insert(merged_deferred_.end(), l.begin(), l.end());
  std::sort(merged_deferred_.begin(), merged_deferred_.end());
  if (wrap)
    merged_deferred_.erase(std::unique(merged_deferred_.begin(), merged_deferred_.end()),
                           merged_deferred_.end());
  std::merge(direct_.begin(), direct_.end(), merged_deferred_.begin(), merged_deferred_.end(),
             std::back_inserter(out));
}

} // namespace tamp::engine
