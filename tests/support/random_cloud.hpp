#pragma once
// A random cloud of spheres in a cube, for the neighbour searches' tests against the brute-force
// oracle: uniform positions, radii uniform in [1e-4, size_ratio * 1e-4] m.
#include <cstdint>
#include <vector>

#include "core/rng.hpp"
#include "core/vec3.hpp"

namespace tamp::test {

struct Cloud {
  std::vector<Vec3> x;
  std::vector<double> r;
};

inline Cloud random_cloud(std::size_t n, double size_ratio, std::uint64_t seed, double box) {
  Rng rng(seed);
  Cloud c;
  for (std::size_t i = 0; i < n; ++i) {
    c.x.push_back({rng.uniform(0, box), rng.uniform(0, box), rng.uniform(0, box)});
    c.r.push_back(1e-4 * (1.0 + (size_ratio - 1.0) * rng.uniform()));
  }
  return c;
}

} // namespace tamp::test
