#pragma once
// The neighbour lists' pairs through a second, longer list: the pairs within `skin` now
// (CellSearch::find's pairs, in its order, to the bit) filtered out of the pairs that were within
// an outer skin at an earlier search, while that list still holds them all. The cells are searched
// only when it no longer does.
//
// Why: a wide size distribution's lists are rebuilt every ~130 steps of its press, each build set
// off by one small rattler in a pore, and each build searched the cells again (seed 002's PSD 10:
// 1.3 ms for 3,255 spheres, a tenth of the press). A filter is one pass over the outer pairs.
//
// When the outer list holds every pair within `skin`: a pair within r_i + r_j + skin now was
// within r_i + r_j + skin + d_i + d_j at the outer search, d being each particle's displacement
// since. A pair of particles that moved at most (outer skin - skin) / 2 each is therefore in the
// outer list. The few that moved farther (the movers: the rattlers) have their pairs found by a
// direct test against every particle; past kMaxMovers of them, or where the count, the radii or
// the skin changed, the cells are searched again, with the outer skin. The list is a function of
// the positions and radii it is given alone: nothing needs to tell it that particles were added,
// removed or re-ordered (it keeps the positions and radii its outer list was made from).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/neighbour_search.hpp"

namespace tamp::engine {

class TwoSkinSearch {
public:
  // The outer skin, in skins (docs/performance.md, "Two skins for the lists"): in the press of
  // seed 002's PSD 10, 2 skins left 193 searches of 625 builds, 3 skins 112, 4 skins 80; the
  // outer list costs memory (at 200k, 1.4 times the pairs with 3 skins).
  static constexpr double kOuterSkins = 3.0;
  // A mover costs a test against every particle; a search of the cells costs about as much as a
  // few hundred of them. Past this many the cells are searched again.
  static constexpr std::size_t kMaxMovers = 64;

  // Every pair (i < j) with |x_j - x_i| < r_i + r_j + skin (the nearest image), sorted by (i, j):
  // CellSearch::find's result, the same bits.
  void find(const std::vector<Vec3>& x, const std::vector<double>& r, double skin,
            const PeriodicXY& periodic, std::vector<PairIndex>& out);

  // How the calls went: searches of the cells (with the outer skin), and filters of the outer
  // list (with the movers' direct tests).
  std::size_t searches() const noexcept { return searches_; }
  std::size_t filters() const noexcept { return filters_; }

private:
  bool outer_list_holds(const std::vector<Vec3>& x, const std::vector<double>& r, double skin,
                        const PeriodicXY& periodic);
  void search_cells(const std::vector<Vec3>& x, const std::vector<double>& r, double skin,
                    const PeriodicXY& periodic);

  CellSearch cells_;
  std::vector<PairIndex> outer_;    // the pairs within the outer skin at the last search
  std::vector<Vec3> x_outer_;       // the positions of that search
  std::vector<double> r_outer_;     // and the radii
  double skin_ = 0.0;               // the skin it was made for
  PeriodicXY periodic_;             // and the box
  std::vector<std::uint8_t> mover_; // per particle: moved beyond half the skins' difference
  std::vector<std::uint32_t> movers_;
  std::vector<PairIndex> direct_; // the movers' pairs
  std::size_t last_size_ = 0;     // of the last list
  std::size_t searches_ = 0, filters_ = 0;
};

} // namespace tamp::engine
