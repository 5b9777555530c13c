#include "engine/two_skin_search.hpp"

#include <algorithm>

#include "engine/buffer_growth.hpp"

namespace tamp::engine {

void TwoSkinSearch::search_cells(const std::vector<Vec3>& x, const std::vector<double>& r,
                                 double skin, const PeriodicXY& periodic) {
  cells_.find(x, r, kOuterSkins * skin, periodic, outer_);
  x_outer_ = x;
  r_outer_ = r;
  skin_ = skin;
  periodic_ = periodic;
  ++searches_;
}

bool TwoSkinSearch::outer_list_holds(const std::vector<Vec3>& x, const std::vector<double>& r,
                                     double skin, const PeriodicXY& periodic) {
  const std::size_t n = x.size();
  if (n != x_outer_.size() || skin != skin_ || !(periodic == periodic_) || r != r_outer_)
    return false;
  // Half the skins' difference, less 0.2 % of it: a margin far beyond the round-off of the
  // distances (1e-16 of a position against 1e-3 of a skin).
  const double h = 0.499 * (kOuterSkins - 1.0) * skin;
  const double h2 = h * h;
  mover_.assign(n, 0);
  movers_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    // (A particle that crossed a periodic side and was wrapped moved by a period here: a mover,
    // its pairs tested directly through the nearest image. NaN is a mover too, and its pairs
    // found as the cell search finds them: the build reports it before.)
    if (!(norm2(x[i] - x_outer_[i]) <= h2)) {
      mover_[i] = 1;
      movers_.push_back(static_cast<std::uint32_t>(i));
      if (movers_.size() > kMaxMovers) return false;
    }
  }
  return true;
}

void TwoSkinSearch::find(const std::vector<Vec3>& x, const std::vector<double>& r, double skin,
                         const PeriodicXY& periodic, std::vector<PairIndex>& out) {
  const std::size_t n = x.size();
  if (!outer_list_holds(x, r, skin, periodic)) {
    search_cells(x, r, skin, periodic);
    mover_.assign(n, 0);
    movers_.clear();
  } else {
    ++filters_;
  }
  // The outer pairs of two particles that are not movers, tested again with the skin.
  const auto listed = [&](const PairIndex& q) {
    return !(mover_[q.i] | mover_[q.j]) &&
           centres_within(x[q.i], x[q.j], r[q.i] + r[q.j] + skin, periodic);
  };
  // The list's room for about the last list's size and a quarter more (engine/buffer_growth.hpp):
  // grown a pair at a time, it would leave a trail of freed blocks behind in the heap. The first
  // list is counted first.
  out.clear();
  std::size_t expected = last_size_;
  if (expected == 0)
    for (const PairIndex& q : outer_) expected += listed(q) ? 1 : 0;
  reserve_with_headroom(out, expected);
  for (const PairIndex& q : outer_)
    if (listed(q)) out.push_back(q);
  last_size_ = out.size();
  if (movers_.empty()) return;
  // Each mover against every particle (a pair of two movers once, from the first of them).
  direct_.clear();
  for (const std::uint32_t m : movers_)
    for (std::uint32_t j = 0; j < n; ++j) {
      if (j == m || (mover_[j] && j < m)) continue;
      const std::uint32_t lo = std::min(m, j), hi = std::max(m, j);
      if (centres_within(x[lo], x[hi], r[lo] + r[hi] + skin, periodic)) direct_.push_back({lo, hi});
    }
  std::sort(direct_.begin(), direct_.end());
  // Merged in place from the back (no second list of the whole size): the largest of the two
  // tails goes last.
  std::size_t a = out.size(), b = direct_.size();
  reserve_with_headroom(out, a + b);
  out.resize(a + b);
  for (std::size_t k = a + b; b > 0;) {
    if (a > 0 && direct_[b - 1] < out[a - 1])
      out[--k] = out[--a];
    else
      out[--k] = direct_[--b];
  }
  last_size_ = out.size();
}

} // namespace tamp::engine
