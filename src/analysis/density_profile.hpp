#pragma once
// The relative density of the bed along its height (slices) and across the die (rings), as a
// compaction engineer reads density gradients (the dense top and the loose bottom corner of a
// single-action press). Each sphere's volume is split exactly between the slices (spherical caps)
// and between the rings (its intersection with coaxial cylinders, by Gauss-Legendre quadrature
// over its height).
#include <cstddef>
#include <vector>

#include "engine/particle_store.hpp"

namespace tamp::analysis {

struct ProfileBin {
  double from = 0.0, to = 0.0; // height above the lower punch, or radius [m]
  double solid_fraction = 0.0; // solid volume over the bin's volume [-]
};

// `slices` equal slices from z0 to z1 (the lower punch to the bed top) over the cross-section
// `area` [m^2].
std::vector<ProfileBin> axial_profile(const engine::ParticleStore& p, double z0, double z1,
                                      double area, std::size_t slices);
// `rings` rings of equal width from the axis to `radius`, over the height z0..z1.
std::vector<ProfileBin> radial_profile(const engine::ParticleStore& p, double radius, double z0,
                                       double z1, std::size_t rings);

// The volume of a sphere (centre height zc, radius r) between the planes z1 < z2 [m^3].
double sphere_slab_volume(double zc, double r, double z1, double z2);
// The volume of a sphere (centre at distance rho from the axis, radius r) inside the cylinder of
// radius R about the axis [m^3].
double sphere_in_cylinder_volume(double rho, double r, double R);

} // namespace tamp::analysis
