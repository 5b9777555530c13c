#pragma once
// A contact's kinematics from the state of its two bodies: the one definition that tamp's engine
// (world.cpp) and its LAMMPS styles (lammps/) share, so that a law sees the same numbers in both.
// (pair_batch.cpp computes the same in structure-of-arrays form for its vectorised kernel; the
// tests FastPathsGiveTheReferenceBits* hold the two to the same bits.)
#include <cmath>

#include "contact/kinematics.hpp"
#include "engine/wall.hpp"

namespace tamp::engine {

// Two spheres i and j: d = x_j - x_i (its periodic image), dist2 = |d|^2. The normal runs from i
// to j, the lever arms reach the middle of the overlap, R* and m* are the harmonic means.
struct SpherePair {
  contact::Kinematics kin;
  Vec3 arm_i, arm_j;
};

inline SpherePair sphere_pair(const Vec3& d, double dist2, double r_i, double r_j, const Vec3& v_i,
                              const Vec3& v_j, const Vec3& omega_i, const Vec3& omega_j, double m_i,
                              double m_j, double dt) noexcept {
  const double rsum = r_i + r_j;
  const double dist = std::sqrt(dist2);
  const Vec3 n = d * (1.0 / dist);
  const double overlap = rsum - dist;
  SpherePair s;
  s.arm_i = (r_i - 0.5 * overlap) * n;
  s.arm_j = -(r_j - 0.5 * overlap) * n;
  const Vec3 v_rel = (v_j + cross(omega_j, s.arm_j)) - (v_i + cross(omega_i, s.arm_i));
  const double vn = dot(v_rel, n);
  s.kin.overlap = overlap;
  s.kin.overlap_rate = -vn;
  s.kin.normal = n;
  s.kin.v_tangential = v_rel - vn * n;
  s.kin.r_eff = r_i * r_j / rsum;
  s.kin.m_eff = m_i * m_j / (m_i + m_j);
  s.kin.dt = dt;
  return s;
}

// A sphere i and a wall, the wall as body j with R and m infinite (R* = R_i, m* = m_i); g is
// wall_gap's answer for the sphere, v_wall the wall's velocity.
struct SphereWall {
  contact::Kinematics kin;
  Vec3 arm_i;
};

inline SphereWall sphere_wall(const WallGap& g, const Vec3& v_wall, double r_i, const Vec3& v_i,
                              const Vec3& omega_i, double m_i, double dt) noexcept {
  SphereWall s;
  s.arm_i = (r_i - 0.5 * g.overlap) * g.normal;
  const Vec3 v_rel = v_wall - (v_i + cross(omega_i, s.arm_i));
  const double vn = dot(v_rel, g.normal);
  s.kin.overlap = g.overlap;
  s.kin.overlap_rate = -vn;
  s.kin.normal = g.normal;
  s.kin.v_tangential = v_rel - vn * g.normal;
  s.kin.r_eff = r_i;
  s.kin.m_eff = m_i;
  s.kin.dt = dt;
  return s;
}

} // namespace tamp::engine
