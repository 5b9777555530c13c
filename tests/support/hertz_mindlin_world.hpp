#pragma once
// A World of one material whose pairs and walls meet with Hertz-Mindlin (E* = 5e7 Pa,
// G* = 2e7 Pa, e = 0.5), for the unit tests of the engine's bookkeeping.
#include "contact/contact_model.hpp"
#include "contact/effective.hpp"
#include "engine/world.hpp"

namespace tamp::test {

inline engine::World hertz_mindlin_world(const engine::EngineSettings& settings, double friction) {
  contact::HertzMindlin::Params p;
  p.e_eff = 5e7;
  p.g_eff = 2e7;
  p.beta = contact::damping_beta(0.5);
  p.friction = friction;
  return engine::World(settings, 1, {contact::ContactModel{p, 0.0}}, {0});
}

} // namespace tamp::test
