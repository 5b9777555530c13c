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

// A box periodic in x and y: [x0, x0 + lx) x [y0, y0 + ly), between z_low and z_high (walls).
struct PeriodicBoxRegion {
  double x0 = 0.0, y0 = 0.0, lx = 0.0, ly = 0.0; // [m]
  double z_low = 0.0, z_high = 0.0;              // [m]
};

// Places `diameters.size()` spheres, in order; throws RunError naming how many fitted if the region
// is too full. The result depends only on the seed of `rng`.
std::vector<Vec3> insert_random_sequential(const CylinderRegion& region,
                                           const std::vector<double>& diameters, double clearance,
                                           Rng& rng);
// The same in a periodic box: spheres clear each other's nearest images.
std::vector<Vec3> insert_random_sequential(const PeriodicBoxRegion& region,
                                           const std::vector<double>& diameters, double clearance,
                                           Rng& rng);

} // namespace tamp::powder
