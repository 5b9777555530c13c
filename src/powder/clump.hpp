#pragma once
// Non-spherical particles as rigid clumps of overlapping spheres (the multi-sphere method, seed
// 003: 2 to 5 paired spheres). A template gives the member spheres in units of the particle's size
// (its size class's diameter scales it); its shape is computed once: the volume, centroid and
// principal moments of inertia of the union of the spheres (overlaps counted once), by quadrature
// on a fine grid, and the members' centres in the principal frame.
#include <array>
#include <vector>

#include "core/vec3.hpp"

namespace tamp::powder {

struct ClumpMember {
  Vec3 centre;           // in units of the particle's size
  double diameter = 0.0; // in units of the particle's size
};

// A clump at its size: members' centres in the body (principal) frame, their radii and shares of
// the clump's volume, the clump's volume and principal moments per unit density.
struct ClumpSpec {
  std::vector<Vec3> offsets;  // [m]
  std::vector<double> radii;  // [m]
  std::vector<double> shares; // [-], summing to 1
  double volume = 0.0;        // [m^3]
  Vec3 inertia_per_density;   // [m^5]
};

struct ClumpShape {
  // At unit size: scale lengths by the size d, the volume by d^3 and the inertia by rho d^5.
  double volume = 0.0;           // of the union
  Vec3 inertia;                  // principal moments per unit density
  std::vector<Vec3> offsets;     // member centres from the centroid, in the principal frame
  std::vector<double> diameters; // of the members
  // The fraction of the clump's volume (and mass) each member stands for in the bed's sums:
  // its own sphere's share of the members' total sphere volume.
  std::vector<double> shares;
  double bounding_radius = 0.0; // of the sphere about the centroid that holds every member
  // The volume over that of a sphere of diameter 1: a class's particle volume is this times
  // pi/6 d^3.
  double volume_factor() const noexcept { return volume / (3.14159265358979323846 / 6.0); }
  // The clump of size d (a member's radius is exactly 0.5 (d diameter)).
  ClumpSpec at_size(double d) const {
    ClumpSpec c;
    for (std::size_t k = 0; k < offsets.size(); ++k) {
      c.offsets.push_back(d * offsets[k]);
      c.radii.push_back(0.5 * (d * diameters[k]));
    }
    c.shares = shares;
    c.volume = volume * d * d * d;
    c.inertia_per_density = (d * d * d * d * d) * inertia;
    return c;
  }
};

// Throws InputError-free std::invalid_argument for an empty template or a member of diameter
// <= 0 (the case file checks these first). `cells` sets the quadrature grid (per axis of the
// bounding box): 160 gives the volume within about 0.1 %.
ClumpShape clump_shape(const std::vector<ClumpMember>& members, int cells = 160);

// The eigenvalues (ascending) and eigenvectors (columns) of a symmetric 3x3 matrix, by Jacobi
// rotations.
void symmetric_eigen(const std::array<std::array<double, 3>, 3>& a, std::array<double, 3>& values,
                     std::array<Vec3, 3>& vectors);

} // namespace tamp::powder
