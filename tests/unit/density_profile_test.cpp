// The density profiles split each sphere's volume exactly: slabs by spherical caps, rings by the
// sphere's intersection with coaxial cylinders; the bins add up to the bed's solid volume.
#include <cmath>
#include <gtest/gtest.h>

#include "analysis/density_profile.hpp"
#include "core/rng.hpp"

namespace tamp_tests::unit_density_profile_test {

using namespace tamp;

namespace {
constexpr double kPi = 3.14159265358979323846;
}

TEST(DensityProfile, SlabsAreSphericalCaps) {
  const double v = 4.0 / 3.0 * kPi;
  EXPECT_NEAR(analysis::sphere_slab_volume(0.0, 1.0, -2.0, 2.0), v, 1e-14);
  EXPECT_NEAR(analysis::sphere_slab_volume(0.0, 1.0, 0.0, 2.0), 0.5 * v, 1e-14);
  // A cap of height h = 0.5: pi h^2 (3r - h) / 3.
  EXPECT_NEAR(analysis::sphere_slab_volume(0.0, 1.0, 0.5, 3.0), kPi * 0.25 * 2.5 / 3.0, 1e-14);
  EXPECT_EQ(analysis::sphere_slab_volume(0.0, 1.0, 1.5, 3.0), 0.0);
}

TEST(DensityProfile, CylinderCutsTheSphere) {
  const double v = 4.0 / 3.0 * kPi;
  EXPECT_NEAR(analysis::sphere_in_cylinder_volume(0.0, 1.0, 1.0), v, 1e-12);
  EXPECT_NEAR(analysis::sphere_in_cylinder_volume(0.0, 1.0, 3.0), v, 1e-12);
  EXPECT_EQ(analysis::sphere_in_cylinder_volume(5.0, 1.0, 3.0), 0.0);
  // Half of a small sphere on the surface of a wide cylinder lies inside (the surface is nearly
  // flat across it).
  EXPECT_NEAR(analysis::sphere_in_cylinder_volume(100.0, 1.0, 100.0) / v, 0.5, 2e-3);
  // A sphere about the axis inside a narrower cylinder: the closed form
  // V = 4 pi/3 (r^3 - (r^2 - R^2)^(3/2)).
  const double R = 0.6;
  EXPECT_NEAR(analysis::sphere_in_cylinder_volume(0.0, 1.0, R),
              4.0 / 3.0 * kPi * (1.0 - std::pow(1.0 - R * R, 1.5)), 2e-3 * v);
}

TEST(DensityProfile, BinsAddUpToTheSolidVolume) {
  engine::ParticleStore p;
  Rng rng(3);
  const double radius = 5e-3, height = 8e-3;
  double solid = 0.0;
  for (int i = 0; i < 300; ++i) {
    const double r = rng.uniform(0.2e-3, 0.6e-3), rho = (radius - r) * std::sqrt(rng.uniform()),
                 phi = 2 * kPi * rng.uniform();
    p.add(i, {rho * std::cos(phi), rho * std::sin(phi), rng.uniform(r, height - r)}, r, 1000.0, 0);
    solid += p.volume.back();
  }
  const auto axial = analysis::axial_profile(p, 0.0, height, kPi * radius * radius, 7);
  const auto radial = analysis::radial_profile(p, radius, 0.0, height, 4);
  double a = 0.0, r = 0.0;
  for (const auto& b : axial) a += b.solid_fraction * kPi * radius * radius * (b.to - b.from);
  for (const auto& b : radial)
    r += b.solid_fraction * kPi * (b.to * b.to - b.from * b.from) * height;
  EXPECT_NEAR(a / solid, 1.0, 1e-12);
  EXPECT_NEAR(r / solid, 1.0, 1e-4);
}

} // namespace tamp_tests::unit_density_profile_test
