#pragma once
// What a contact law sees of a contact: plain numbers, no engine types, so the laws can run in
// other engines (a LAMMPS pair style, a GPU kernel) unchanged. Conventions of
// shared physics/contact-laws.md section 0.4: the normal points from body i to body j, a positive
// normal force is repulsive, and forces are reported as the force on j (i gets the opposite).
#include "core/vec3.hpp"

namespace tamp::contact {

struct Kinematics {
  double overlap = 0.0;      // delta = R_i + R_j - |x_j - x_i| [m], > 0 in contact
  double overlap_rate = 0.0; // d(delta)/dt = -v_rel . n [m/s], > 0 while approaching
  Vec3 normal;               // unit normal from i to j
  Vec3 v_tangential;         // tangential velocity of j relative to i at the contact point [m/s]
  double r_eff = 0.0;        // R* [m]; a wall has R = infinity, so R* = R_i
  double m_eff = 0.0;        // m* [kg]; a wall has m = infinity, so m* = m_i
  double dt = 0.0;           // time step [s], for history increments
};

struct ContactForce {
  double normal = 0.0;    // F_n, repulsive positive [N]
  Vec3 tangential;        // F_t on j [N]
  double stiffness = 0.0; // dF_n/d(delta) [N/m], for time-step checks and diagnostics
};

} // namespace tamp::contact
