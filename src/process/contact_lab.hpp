#pragma once
// The single-contact lab (`tamp contact`): one sphere-sphere or sphere-wall contact, materials and
// law from the case file, driven through a prescribed overlap path (load, unload, reload, into
// tension) or a head-on collision; one CSV row per step with the force and every state variable.
#include <ostream>
#include <string>

#include "io/model.hpp"

namespace tamp::process {

struct LabResult {
  std::size_t rows = 0;
  double max_force = 0.0, min_force = 0.0; // [N]
  double restitution = 0.0;                // collisions: rebound / impact speed
  double dissipated = 0.0;                 // work done on the contact over the path [J]
};

LabResult run_contact_lab(const io::Model& model, std::ostream& csv);

} // namespace tamp::process
