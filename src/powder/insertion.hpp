#pragma once
// Random sequential insertion of spheres into a cylinder without overlaps: each candidate centre
// is drawn uniformly in the region and kept only if it clears every sphere already placed (and the
// walls) by `clearance`. No overlapping insertion, so no "popcorn" when the run starts.
#include <cstdint>
#include <vector>

#include "core/rng.hpp"
#include "core/vec3.hpp"

namespace tamp::powder {

struct CylinderRegion {
  double radius = 0.0; // [m]
  double z_low = 0.0;  // [m]
  double z_high = 0.0; // [m]
};

// Places `diameters.size()` spheres, in order; throws RunError naming how many fitted if the region
// is too full. The result depends only on the seed of `rng`.
std::vector<Vec3> insert_random_sequential(const CylinderRegion& region,
                                           const std::vector<double>& diameters, double clearance,
                                           Rng& rng);

} // namespace tamp::powder
