#pragma once
// Particles as a structure of arrays: each property is one contiguous array, indexed by the
// particle's slot. Slots are dense; `id` is the user-visible identity (kept across re-ordering).
#include <cstdint>
#include <vector>

#include "core/vec3.hpp"

namespace tamp::engine {

struct ParticleStore {
  std::vector<Vec3> x;        // position [m]
  std::vector<Vec3> v;        // velocity [m/s]
  std::vector<Vec3> omega;    // angular velocity [rad/s]
  std::vector<Vec3> force;    // total force of the current step [N]
  std::vector<Vec3> torque;   // total torque of the current step [N m]
  std::vector<double> radius; // [m]
  // (the World caches dt/2 / m and dt/2 / I for its kicks: it recomputes them when particles are
  // added, removed or re-ordered, not when these arrays are written between steps)
  std::vector<double> mass;    // [kg]
  std::vector<double> inertia; // I = 2/5 m R^2 [kg m^2]
  std::vector<std::uint16_t> material;
  std::vector<std::int64_t> id;
  // The wall a particle is attached to (it moves with it, without spin), or -1: the layers
  // glued to the punches in a tensile test.
  std::vector<std::int32_t> attached;
  // A clump's members: its body (index into the world's RigidBodies, or -1 for a free sphere)
  // and which member it is. A member's `mass` is its body's (the contact laws' effective mass
  // is the body's, as in the multi-sphere method); `share` is the part of it the member stands
  // for in the bed's sums (1 for a free sphere), and `volume` its share of the solid volume.
  std::vector<std::int32_t> body;
  std::vector<std::uint32_t> member;
  std::vector<double> share;
  std::vector<double> volume; // [m^3]

  std::size_t size() const noexcept { return x.size(); }

  void add(std::int64_t pid, const Vec3& pos, double r, double density, std::uint16_t mat) {
    const double m = density * (4.0 / 3.0) * 3.14159265358979323846 * r * r * r;
    x.push_back(pos);
    v.push_back({});
    omega.push_back({});
    force.push_back({});
    torque.push_back({});
    radius.push_back(r);
    mass.push_back(m);
    inertia.push_back(0.4 * m * r * r);
    material.push_back(mat);
    id.push_back(pid);
    attached.push_back(-1);
    body.push_back(-1);
    member.push_back(0);
    share.push_back(1.0);
    volume.push_back((4.0 / 3.0) * 3.14159265358979323846 * r * r * r);
  }
};

} // namespace tamp::engine
