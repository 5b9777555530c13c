#include "powder/insertion.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <string>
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

// The insertion loop of both regions. `draw(r, x)` proposes a centre for radius r (false: the
// draw is rejected, e.g. outside the cylinder); `cell_of(x)` is x's grid cell, `step(c, d)` the
// neighbouring cell, and `image(d)` the separation of two centres as the region sees it.
template <class Draw, class CellOf, class Step, class Image>
std::vector<Vec3> insert(const std::vector<double>& diameters, double clearance, Draw draw,
                         CellOf cell_of, Step step, Image image, const std::string& region_text) {
  std::vector<Vec3> placed;
  std::unordered_map<CellKey, std::vector<std::uint32_t>, CellHash> grid;
  placed.reserve(diameters.size());
  const std::size_t max_attempts_per_sphere = 100000;
  for (std::size_t k = 0; k < diameters.size(); ++k) {
    const double r = 0.5 * diameters[k];
    bool ok = false;
    Vec3 x;
    for (std::size_t attempt = 0; attempt < max_attempts_per_sphere && !ok; ++attempt) {
      if (!draw(r, x)) continue;
      ok = true;
      const CellKey c = cell_of(x);
      for (long dz = -1; dz <= 1 && ok; ++dz)
        for (long dy = -1; dy <= 1 && ok; ++dy)
          for (long dx = -1; dx <= 1 && ok; ++dx) {
            const auto it = grid.find(step(c, CellKey{dx, dy, dz}));
            if (it == grid.end()) continue;
            for (const std::uint32_t j : it->second) {
              const double reach = r + 0.5 * diameters[j] + clearance;
              if (norm2(image(placed[j] - x)) < reach * reach) {
                ok = false;
                break;
              }
            }
          }
    }
    if (!ok)
      throw RunError(fmt::format("fill: only {} of {} particles fit into the insertion region "
                                 "({}) without overlaps: lower the packing_fraction of the fill "
                                 "stage or make the die higher",
                                 k, diameters.size(), region_text));
    grid[cell_of(x)].push_back(static_cast<std::uint32_t>(k));
    placed.push_back(x);
  }
  return placed;
}

} // namespace

std::vector<Vec3> insert_random_sequential(const CylinderRegion& region,
                                           const std::vector<double>& diameters, double clearance,
                                           Rng& rng) {
  if (diameters.empty()) return {};
  const double d_max = *std::max_element(diameters.begin(), diameters.end());
  const double cell = d_max + clearance;
  for (const double d : diameters) {
    const double r = 0.5 * d;
    if (region.radius - r - clearance <= 0 || region.z_high - r <= region.z_low + r + clearance)
      throw RunError(
          fmt::format("fill: a sphere of diameter {:g} m does not fit in the die region", d));
  }
  auto draw = [&](double r, Vec3& x) {
    const double rho_max = region.radius - r - clearance;
    x = {rng.uniform(-rho_max, rho_max), rng.uniform(-rho_max, rho_max),
         rng.uniform(region.z_low + r + clearance, region.z_high - r)};
    return x.x * x.x + x.y * x.y <= rho_max * rho_max;
  };
  auto cell_of = [&](const Vec3& x) {
    return CellKey{static_cast<long>(std::floor(x.x / cell)),
                   static_cast<long>(std::floor(x.y / cell)),
                   static_cast<long>(std::floor(x.z / cell))};
  };
  auto step = [](const CellKey& c, const CellKey& d) {
    return CellKey{c.x + d.x, c.y + d.y, c.z + d.z};
  };
  auto image = [](const Vec3& d) { return d; };
  return insert(
      diameters, clearance, draw, cell_of, step, image,
      fmt::format("radius {:g} m, height {:g} m", region.radius, region.z_high - region.z_low));
}

std::vector<Vec3> insert_random_sequential(const PeriodicBoxRegion& region,
                                           const std::vector<double>& diameters, double clearance,
                                           Rng& rng) {
  if (diameters.empty()) return {};
  const double d_max = *std::max_element(diameters.begin(), diameters.end());
  const double cell = d_max + clearance;
  for (const double d : diameters)
    if (region.z_high - 0.5 * d <= region.z_low + 0.5 * d + clearance)
      throw RunError(
          fmt::format("fill: a sphere of diameter {:g} m does not fit in the box's height", d));
  // Cells divide each period evenly (at least one), so that cell indices wrap with the box.
  const long nx = std::max(1L, static_cast<long>(region.lx / cell));
  const long ny = std::max(1L, static_cast<long>(region.ly / cell));
  auto draw = [&](double r, Vec3& x) {
    x = {region.x0 + rng.uniform() * region.lx, region.y0 + rng.uniform() * region.ly,
         rng.uniform(region.z_low + r + clearance, region.z_high - r)};
    return true;
  };
  auto cell_of = [&](const Vec3& x) {
    return CellKey{std::min(nx - 1, static_cast<long>((x.x - region.x0) / region.lx *
                                                      static_cast<double>(nx))),
                   std::min(ny - 1, static_cast<long>((x.y - region.y0) / region.ly *
                                                      static_cast<double>(ny))),
                   static_cast<long>(std::floor(x.z / cell))};
  };
  auto step = [&](const CellKey& c, const CellKey& d) {
    return CellKey{((c.x + d.x) % nx + nx) % nx, ((c.y + d.y) % ny + ny) % ny, c.z + d.z};
  };
  auto image = [&](Vec3 d) {
    d.x -= region.lx * std::round(d.x / region.lx);
    d.y -= region.ly * std::round(d.y / region.ly);
    return d;
  };
  return insert(diameters, clearance, draw, cell_of, step, image,
                fmt::format("periodic box {:g} x {:g} m, height {:g} m", region.lx, region.ly,
                            region.z_high - region.z_low));
}

} // namespace tamp::powder
