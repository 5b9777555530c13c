#pragma once
// The two largest displacements of the particles since the last neighbour-list build, squared.
//
// A pair left out of the lists was farther apart than r_i + r_j + skin at the build, so it cannot
// touch before d_i + d_j exceeds the skin, and no pair's d_i + d_j exceeds the sum of the two
// largest displacements: the lists hold while that sum is within the skin. This is the test of
// the lists, not "each particle within half the skin": in a wide size distribution the build is
// set off by one rattler in a pore (measured on seed 002's PSD 10: one particle past half the
// skin at every build, the next one at 0.3-0.9 of it), which may now go on to nearly a skin.
// A wall's list holds while its own move plus the largest displacement is within the skin.
// Values only: any order of add() and merge() gives the same test, on any number of threads.
#include <cmath>

namespace tamp::engine {

struct LargestDrifts {
  double first = 0.0, second = 0.0; // squared [m^2], first >= second

  void add(double d2) noexcept {
    if (d2 != d2) { // a NaN position: a build, which reports it
      first = d2;
      return;
    }
    if (!(d2 > second)) return;
    if (d2 > first) {
      second = first, first = d2;
    } else {
      second = d2;
    }
  }
  void merge(const LargestDrifts& o) noexcept {
    add(o.first);
    add(o.second);
  }
  double largest() const noexcept { return std::sqrt(first); }
  // Whether two particles may together have closed a gap of `skin`.
  bool exceed(double skin) const noexcept {
    return !(std::sqrt(first) + std::sqrt(second) <= skin);
  }
};

} // namespace tamp::engine
