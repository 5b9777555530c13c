#pragma once
// Ballistic deposition (seed 001): spheres dropped one by one at random points over the die floor,
// each falling until it touches the floor or a sphere already placed, then rolling down over its
// supports (without friction) until it rests stably: on the floor, or with the vertical through
// its centre balanced by compressive forces of its sphere and die-wall contacts. The packing is
// dense (about 0.58 in the bulk for equal spheres) and free of overlaps by construction, so a run
// starts without the "popcorn" of overlapping insertion and needs only a short settle.
#include <cstddef>
#include <vector>

#include "core/rng.hpp"
#include "core/vec3.hpp"

namespace tamp::powder {

struct DepositionRegion {
  double radius = 0.0;  // die radius [m]
  double floor_z = 0.0; // the lower punch face [m]
};

struct Deposit {
  std::vector<Vec3> centres; // in the order of the diameters given
  // Spheres whose roll was cut off after the step limit (they rest without overlap where they
  // stopped, on at least one support): a count the fill reports, normally 0.
  std::size_t unsettled = 0;
};

// Deposits `diameters.size()` spheres in the given order (shuffle them first for a mixed bed).
// The drop points depend only on the seed of `rng`. Gaps between spheres are >= -1e-9 of the
// smaller radius (touching, not overlapping).
Deposit deposit_ballistic(const DepositionRegion& region, const std::vector<double>& diameters,
                          Rng& rng);

} // namespace tamp::powder
