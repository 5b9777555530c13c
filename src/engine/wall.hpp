#pragma once
// Walls: contact partners with infinite radius and mass, acted on by the same laws as particle
// pairs. A plane (optionally limited to a disc, for punches and platens) or the inner surface of a
// cylinder (the die, open at its top rim). Walls move by translation along their axis: fixed, at
// a constant velocity, or along a position-time table. Every wall reports the force the particles
// exert on it. A wall can be taken out (the die wall removed for an unconfined test).
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "core/table1d.hpp"
#include "core/vec3.hpp"

namespace tamp::engine {

enum class WallShape { plane, cylinder_inner };

struct WallMotion {
  enum class Kind { fixed, velocity, table };
  Kind kind = Kind::fixed;
  double velocity = 0.0; // ds/dt along the wall's axis [m/s], for Kind::velocity
  Table1D table; // displacement along the axis [m] versus time since start [s], for Kind::table
  double start_time = 0.0;
  double start_position = 0.0; // position along the axis at start_time [m]
  Vec3 base;                   // the wall's point less its position along the axis

  double position(double t) const noexcept {
    switch (kind) {
    case Kind::fixed:
      return start_position;
    case Kind::velocity:
      return start_position + velocity * (t - start_time);
    case Kind::table:
      return start_position + table(t - start_time);
    }
    return start_position;
  }
  double speed(double t) const noexcept {
    switch (kind) {
    case Kind::fixed:
      return 0.0;
    case Kind::velocity:
      return velocity;
    case Kind::table:
      return table.slope(t - start_time);
    }
    return 0.0;
  }
};

struct Wall {
  std::string name;
  WallShape shape = WallShape::plane;
  std::uint16_t material = 0;
  // plane: the particle side is where dot(x - point, inward) > 0; disc_radius > 0 limits the
  // plane to a disc about `point` (a punch face). cylinder_inner: axis along z through point,
  // open above `top` (the die's rim, a circle the particles can touch).
  Vec3 point;
  Vec3 inward{0.0, 0.0, 1.0};
  double disc_radius = 0.0;
  double radius = 0.0;                                  // cylinder radius [m]
  double top = std::numeric_limits<double>::infinity(); // cylinder rim height [m]
  Vec3 axis{0.0, 0.0, 1.0};                             // direction of motion (unit)
  WallMotion motion;
  double speed = 0.0; // current velocity along the axis [m/s]
  bool active = true; // an inactive wall touches nothing (a die wall taken away)

  // Measured at every force evaluation.
  Vec3 force;                    // total force of the particles on the wall [N]
  double normal_force_sum = 0.0; // sum of |F_n| over its contacts [N] (die-wall pressure)
  std::size_t contacts = 0;
  // Sum of its contacts' normal stiffnesses dF_n/d(delta) [N/m]: the stiffness the wall meets, an
  // upper bound of the bed's (springs in series), which sets a pressure servo's gain.
  double stiffness_sum = 0.0;

  double position() const noexcept { return dot(point, axis); }
  Vec3 velocity() const noexcept { return speed * axis; }
  // point = base + position * axis: exact for an axis along z (point.z is the position itself).
  void move_to(double t) noexcept {
    point = motion.base + motion.position(t) * axis;
    speed = motion.speed(t);
  }
  // Starts a new motion at time t from the current position.
  void set_motion(WallMotion m, double t) {
    m.start_time = t;
    m.start_position = position();
    m.base = point - m.start_position * axis;
    motion = std::move(m);
    speed = motion.speed(t);
  }
};

// Overlap of a sphere with a wall and the unit normal from the sphere's centre towards the wall.
struct WallGap {
  double overlap = 0.0;
  Vec3 normal;
  bool touching = false;
};

// Whether a sphere is within `margin` of touching the wall (conservatively: it may still be
// farther), for the lists of the particles a wall may meet.
inline bool within_reach(const Wall& w, const Vec3& x, double r, double margin) noexcept {
  if (w.shape == WallShape::plane) {
    const Vec3 d = x - w.point;
    const double s = dot(d, w.inward);
    if (!(s < r + margin)) return false;
    if (w.disc_radius > 0.0) {
      const Vec3 lateral = d - s * w.inward;
      const double reach = w.disc_radius + margin;
      return norm2(lateral) <= reach * reach;
    }
    return true;
  }
  // Inside the die or at its rim, a sphere touches only if its centre is within r of the radius.
  const double dx = x.x - w.point.x, dy = x.y - w.point.y;
  const double inner = w.radius - r - margin;
  return inner <= 0.0 || dx * dx + dy * dy > inner * inner;
}

inline WallGap wall_gap(const Wall& w, const Vec3& x, double r) noexcept {
  WallGap g;
  if (w.shape == WallShape::plane) {
    const Vec3 d = x - w.point;
    const double s = dot(d, w.inward);
    g.overlap = r - s;
    g.normal = -w.inward;
    if (w.disc_radius > 0.0) {
      const Vec3 lateral = d - s * w.inward;
      if (norm2(lateral) > w.disc_radius * w.disc_radius) return g;
    }
  } else {
    const double dx = x.x - w.point.x, dy = x.y - w.point.y;
    const double rho = std::sqrt(dx * dx + dy * dy);
    const Vec3 radial = rho > 0.0 ? Vec3{dx / rho, dy / rho, 0.0}
                                  : Vec3{1.0, 0.0, 0.0}; // on the axis: no preferred direction
    if (x.z <= w.top) {
      g.overlap = r + rho - w.radius;
      g.normal = radial;
    } else {
      // Above the rim the particle can only touch the rim's circle (an ejected compact sliding
      // out of the die): the contact is with the circle's nearest point.
      const Vec3 rim{w.point.x + w.radius * radial.x, w.point.y + w.radius * radial.y, w.top};
      const Vec3 d = rim - x;
      const double dist = std::sqrt(norm2(d));
      g.overlap = r - dist;
      g.normal = dist > 0.0 ? (1.0 / dist) * d : radial;
    }
  }
  g.touching = g.overlap > 0.0;
  return g;
}

} // namespace tamp::engine
