#include "powder/insertion.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <unordered_map>

#include "core/diagnostics.hpp"

namespace tamp::powder {

namespace {

struct CellKey {
  long x, y, z;
  bool operator==(const CellKey&) const = default;
};
struct CellHash {
  std::size_t operator()(const CellKey& k) const noexcept {
    return static_cast<std::size_t>((k.x * 73856093L) ^ (k.y * 19349663L) ^ (k.z * 83492791L));
  }
};

} // namespace

std::vector<Vec3> insert_random_sequential(const CylinderRegion& region,
                                           const std::vector<double>& diameters, double clearance,
                                           Rng& rng) {
  std::vector<Vec3> placed;
  if (diameters.empty()) return placed;
  const double d_max = *std::max_element(diameters.begin(), diameters.end());
  const double cell = d_max + clearance;
  std::unordered_map<CellKey, std::vector<std::uint32_t>, CellHash> grid;
  auto key = [&](const Vec3& x) {
    return CellKey{static_cast<long>(std::floor(x.x / cell)),
                   static_cast<long>(std::floor(x.y / cell)),
                   static_cast<long>(std::floor(x.z / cell))};
  };
  placed.reserve(diameters.size());
  const std::size_t max_attempts_per_sphere = 100000;
  for (std::size_t k = 0; k < diameters.size(); ++k) {
    const double r = 0.5 * diameters[k];
    const double rho_max = region.radius - r - clearance;
    const double z_lo = region.z_low + r + clearance, z_hi = region.z_high - r;
    if (rho_max <= 0 || z_hi <= z_lo)
      throw RunError(fmt::format("fill: a sphere of diameter {:g} m does not fit in the die region",
                                 diameters[k]));
    bool ok = false;
    Vec3 x;
    for (std::size_t attempt = 0; attempt < max_attempts_per_sphere && !ok; ++attempt) {
      x = {rng.uniform(-rho_max, rho_max), rng.uniform(-rho_max, rho_max), rng.uniform(z_lo, z_hi)};
      if (x.x * x.x + x.y * x.y > rho_max * rho_max) continue;
      ok = true;
      const CellKey c = key(x);
      for (long dz = -1; dz <= 1 && ok; ++dz)
        for (long dy = -1; dy <= 1 && ok; ++dy)
          for (long dx = -1; dx <= 1 && ok; ++dx) {
            const auto it = grid.find({c.x + dx, c.y + dy, c.z + dz});
            if (it == grid.end()) continue;
            for (const std::uint32_t j : it->second) {
              const double reach = r + 0.5 * diameters[j] + clearance;
              if (norm2(placed[j] - x) < reach * reach) {
                ok = false;
                break;
              }
            }
          }
    }
    if (!ok)
      throw RunError(fmt::format("fill: only {} of {} particles fit into the insertion region "
                                 "(radius {:g} m, height {:g} m) without overlaps: lower the "
                                 "packing_fraction of the fill stage or make the die higher",
                                 k, diameters.size(), region.radius, region.z_high - region.z_low));
    grid[key(x)].push_back(static_cast<std::uint32_t>(k));
    placed.push_back(x);
  }
  return placed;
}

} // namespace tamp::powder
