#include "engine/neighbour_search.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <omp.h>

#include "engine/buffer_growth.hpp"

namespace tamp::engine {

namespace {

bool near(const Vec3& a, const Vec3& b, double reach, const PeriodicXY& periodic) {
  return norm2(periodic.image(b - a)) < reach * reach;
}

} // namespace

std::vector<PairIndex> find_pairs_brute_force(const std::vector<Vec3>& x,
                                              const std::vector<double>& r, double skin,
                                              const PeriodicXY& periodic) {
  std::vector<PairIndex> out;
  const auto n = static_cast<std::uint32_t>(x.size());
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t j = i + 1; j < n; ++j)
      if (near(x[i], x[j], r[i] + r[j] + skin, periodic)) out.push_back({i, j});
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
  // Cells per axis for an edge of at least `c`; a periodic axis divides its period evenly.
  auto cells = [&](double span, double c, double period) {
    if (period > 0) return std::max(1L, static_cast<long>(period / c));
    return static_cast<long>(span / c) + 1;
  };
  // Cells of the largest reach, 2 r_max + skin, for equal spheres: each particle searches its own
  // and the 26 around it. In a wide size distribution most particles are small, and such cells
  // would hold many times the candidates a small sphere can reach: where the smallest reach is at
  // most half the largest, the edge is half the largest reach, and each particle searches the
  // cells within its own reach r_i + r_max + skin, skipping those wholly beyond it. The pairs, and
  // so their order, are the same. (Seed 002's PSD 10, 3,255 particles: 2.4 ms a search against
  // 5.0; a third of the reach gave 3.1 ms, its stencil's rows costing more than the candidates
  // they saved.)
  const double largest_reach = 2.0 * r_max + skin;
  const long subdivisions =
      std::clamp(static_cast<long>(largest_reach / (2.0 * r_min + skin)), 1L, 2L);
  double cell = largest_reach / static_cast<double>(subdivisions);
  auto dims = [&](double c) {
    return std::array<long, 3>{cells(hi.x - lo.x, c, periodic.lx),
                               cells(hi.y - lo.y, c, periodic.ly), cells(hi.z - lo.z, c, 0.0)};
  };
  auto d = dims(cell);
  // A stray particle far away must not make the grid explode: grow the cells until the grid has
  // at most ~4 cells per particle.
  const double max_cells = 4.0 * static_cast<double>(n) + 64.0;
  while (static_cast<double>(d[0]) * static_cast<double>(d[1]) * static_cast<double>(d[2]) >
         max_cells) {
    cell *= 1.25;
    d = dims(cell);
  }
  const long nx = d[0], ny = d[1], nz = d[2];
  const double ex = wrap ? periodic.lx / static_cast<double>(nx) : cell;
  const double ey = wrap ? periodic.ly / static_cast<double>(ny) : cell;
  const std::size_t ncell = static_cast<std::size_t>(nx * ny * nz);
  // (a product for the quotient in the loops below: it may round the other way only within a few
  // units in the last place of a cell's face, far inside the reach's margin of 1e-9)
  const double per_ex = 1.0 / ex;
  cx_.resize(n), cy_.resize(n), cz_.resize(n), members_.resize(n);
  cell_start_.assign(ncell + 1, 0);
  auto flat = [&](std::size_t i) {
    return static_cast<std::size_t>((static_cast<long>(cz_[i]) * ny + cy_[i]) * nx + cx_[i]);
  };
  for (std::size_t i = 0; i < n; ++i) {
    cx_[i] =
        static_cast<std::int32_t>(std::clamp(static_cast<long>((x[i].x - lo.x) / ex), 0L, nx - 1));
    cy_[i] =
        static_cast<std::int32_t>(std::clamp(static_cast<long>((x[i].y - lo.y) / ey), 0L, ny - 1));
    cz_[i] = static_cast<std::int32_t>(std::min(nz - 1, static_cast<long>((x[i].z - lo.z) / cell)));
    ++cell_start_[flat(i) + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
  fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) members_[fill_[flat(i)]++] = static_cast<std::uint32_t>(i);
  // The neighbouring cell index along an axis of `count` cells, or -1 off a closed axis; with
  // fewer than three cells a periodic axis meets the same cell twice (the pairs are deduplicated).
  auto neighbour = [wrap](long c, long step, long count, bool periodic_axis) {
    const long k = c + step;
    if (periodic_axis && wrap) return ((k % count) + count) % count;
    return k < 0 || k >= count ? -1L : k;
  };

  // Each thread takes one contiguous range of i (schedule(static)), so concatenating the
  // per-thread lists in thread order keeps the (i, j) order.
  const int nthreads = omp_get_max_threads();
  local_.resize(static_cast<std::size_t>(nthreads));
#pragma omp parallel num_threads(nthreads)
  {
    auto& mine = local_[static_cast<std::size_t>(omp_get_thread_num())];
    mine.clear();
    // This thread's share of the room of the list: a list that grows a little does not move.
    mine.reserve(out.capacity() / static_cast<std::size_t>(nthreads));
    std::vector<std::uint32_t> js;
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      js.clear();
      // How many cells each way i can reach, and (cells finer than the largest reach) the
      // distance from i to the cells `steps` away along an axis whose edge is `e`, `u` being i's
      // place in its own cell: cells at or beyond the reach, by a margin above round-off, hold no
      // partner.
      const double reach = r[i] + r_max + skin;
      const double reach2 = reach * reach * (1.0 + 1e-9);
      const auto span = [&](double e) { // ceil(reach / e), without a libm call
        const auto cells_within = static_cast<long>(reach / e);
        return static_cast<double>(cells_within) * e < reach ? cells_within + 1 : cells_within;
      };
      const long sx = span(ex), sy = span(ey), sz = span(cell);
      const double ux = x[i].x - lo.x - static_cast<double>(cx_[i]) * ex;
      const double uy = x[i].y - lo.y - static_cast<double>(cy_[i]) * ey;
      const double uz = x[i].z - lo.z - static_cast<double>(cz_[i]) * cell;
      const auto gap2 = [](long steps, double e, double u) {
        const double g = steps > 0   ? static_cast<double>(steps) * e - u
                         : steps < 0 ? u + static_cast<double>(-steps - 1) * e
                                     : 0.0;
        return g > 0.0 ? g * g : 0.0;
      };
      const auto check = [&](std::uint32_t first, std::uint32_t last) {
        for (std::uint32_t k = first; k < last; ++k) {
          const std::uint32_t j = members_[k];
          if (j > i && near(x[i], x[j], r[i] + r[j] + skin, periodic)) js.push_back(j);
        }
      };
      for (long dz = -sz; dz <= sz; ++dz) {
        const long z = neighbour(cz_[i], dz, nz, false);
        const double gz = subdivisions > 1 ? gap2(dz, cell, uz) : 0.0;
        if (z < 0 || gz >= reach2) continue;
        for (long dy = -sy; dy <= sy; ++dy) {
          const long y = neighbour(cy_[i], dy, ny, true);
          const double gzy = subdivisions > 1 ? gz + gap2(dy, ey, uy) : 0.0;
          if (y < 0 || gzy >= reach2) continue;
          const long row = (z * ny + y) * nx;
          if (!wrap) {
            // The row's cells within reach are neighbours in memory too: their members are one
            // run (a loop per cell cost more than its few members did).
            long first = std::max(0L, cx_[i] - sx), last = std::min(nx - 1, cx_[i] + sx);
            if (subdivisions > 1) {
              const double half = std::sqrt(reach2 - gzy); // of the row's reach along x
              // (truncation for floor, without a libm call: below zero both give `first` 0)
              first = std::max(first, static_cast<long>((x[i].x - lo.x - half) * per_ex));
              last = std::min(last, static_cast<long>((x[i].x - lo.x + half) * per_ex));
            }
            if (first <= last)
              check(cell_start_[static_cast<std::size_t>(row + first)],
                    cell_start_[static_cast<std::size_t>(row + last + 1)]);
            continue;
          }
          for (long dx = -sx; dx <= sx; ++dx) {
            const long xx = neighbour(cx_[i], dx, nx, true);
            if (xx < 0 || (subdivisions > 1 && gzy + gap2(dx, ex, ux) >= reach2)) continue;
            const auto c = static_cast<std::size_t>(row + xx);
            check(cell_start_[c], cell_start_[c + 1]);
          }
        }
      }
      std::sort(js.begin(), js.end());
      if (wrap) js.erase(std::unique(js.begin(), js.end()), js.end());
      for (const std::uint32_t j : js) mine.push_back({static_cast<std::uint32_t>(i), j});
    }
  }
  std::size_t total = 0;
  for (const auto& l : local_) total += l.size();
  reserve_with_headroom(out, total);
  for (const auto& l : local_) out.insert(out.end(), l.begin(), l.end());
}

} // namespace tamp::engine
