#pragma once
// Rigid clumps of spheres: each body's centre of mass, velocity, orientation (a unit quaternion)
// and angular momentum, its mass and principal moments, and its members (particles of the
// ParticleStore, whose positions and velocities the body sets every step).
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/vec3.hpp"

namespace tamp::engine {

struct Quaternion {
  double w = 1.0, x = 0.0, y = 0.0, z = 0.0;
};

inline Quaternion operator*(const Quaternion& a, const Quaternion& b) noexcept {
  return {
      a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
      a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

inline Quaternion normalized(const Quaternion& q) noexcept {
  const double n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  return {q.w / n, q.x / n, q.y / n, q.z / n};
}

// The rotation by angle |w| dt about w (an angular velocity over a time step).
inline Quaternion rotation(const Vec3& w, double dt) noexcept {
  const double angle = norm(w) * dt;
  if (angle < 1e-300) return {};
  const double s = std::sin(0.5 * angle) / norm(w);
  return {std::cos(0.5 * angle), s * w.x, s * w.y, s * w.z};
}

// v rotated by q (body frame to space frame), and back.
inline Vec3 rotate(const Quaternion& q, const Vec3& v) noexcept {
  const Vec3 u{q.x, q.y, q.z};
  const Vec3 t = 2.0 * cross(u, v);
  return v + q.w * t + cross(u, t);
}
inline Vec3 rotate_back(const Quaternion& q, const Vec3& v) noexcept {
  return rotate({q.w, -q.x, -q.y, -q.z}, v);
}

struct RigidBodies {
  std::vector<std::int64_t> id;
  std::vector<Vec3> x;                // centre of mass [m]
  std::vector<Vec3> v;                // [m/s]
  std::vector<Quaternion> q;          // body frame (principal axes) to space frame
  std::vector<Vec3> angular_momentum; // space frame [kg m^2/s]
  std::vector<double> mass;           // [kg] (x mass_scale)
  std::vector<Vec3> inertia;          // principal moments [kg m^2] (x mass_scale)
  std::vector<Vec3> force, torque;    // of the last force evaluation, about the centre of mass
  // Members of body b: entries first[b] .. first[b+1] of offset (the member's centre in the body
  // frame) and slot (its particle, kept current through re-ordering).
  std::vector<std::uint32_t> first{0};
  std::vector<Vec3> offset;
  std::vector<std::uint32_t> slot;

  std::size_t size() const noexcept { return x.size(); }

  // The angular velocity in the space frame: R I^-1 R^T L.
  Vec3 omega(std::size_t b) const noexcept {
    const Vec3 l = rotate_back(q[b], angular_momentum[b]);
    return rotate(q[b], {l.x / inertia[b].x, l.y / inertia[b].y, l.z / inertia[b].z});
  }
  double kinetic_energy(std::size_t b) const noexcept {
    const Vec3 l = rotate_back(q[b], angular_momentum[b]);
    return 0.5 * mass[b] * norm2(v[b]) +
           0.5 * (l.x * l.x / inertia[b].x + l.y * l.y / inertia[b].y + l.z * l.z / inertia[b].z);
  }
};

} // namespace tamp::engine
