// The pairs' forces for the outputs (World::pair_forces): evaluated when an output is taken,
// without changing the world, instead of stored at every step.
#include <algorithm>
#include <stdexcept>

#include "engine/contact_geometry.hpp"
#include "engine/world.hpp"

namespace tamp::engine {

World::PairForces World::pair_forces() const {
  if (kick_pending_)
    throw std::logic_error("World::pair_forces: the step is open (call finish_step())");
  const auto& p = particles;
  const auto& c = contacts_;
  const std::size_t np = c.size();
  const std::size_t words = c.state.words();
  PairForces out;
  out.force_on_j.assign(np, Vec3{});
  out.normal_force.assign(np, 0.0);
#pragma omp parallel for schedule(static) if (np >= kParallelMin)
  for (std::size_t k = 0; k < np; ++k) {
    if (!c.touching[k]) continue; // open since the last evaluation: no force
    const std::uint32_t i = c.pairs[k].i, j = c.pairs[k].j;
    const Vec3 d = settings_.periodic.image(p.x[j] - p.x[i]);
    // dt = 0: the tangential spring is not incremented, no history relaxes (So et al.'s h_eq);
    // the law is evaluated on a copy of the history, which is then dropped.
    const SpherePair s = sphere_pair(d, norm2(d), p.radius[i], p.radius[j], p.v[i], p.v[j],
                                     p.omega[i], p.omega[j], p.mass[i], p.mass[j], 0.0);
    const contact::ContactModel& model = this->model(p.material[i], p.material[j]);
    contact::StateSlot history{};
    std::copy_n(c.state[k], words, history.data());
    const contact::ContactForce f = contact::evaluate_and_commit(model, history.data(), s.kin);
    // A touching pair's positions are those of its last evaluation, so it still touches (or a
    // cohesive one still holds) unless the particles were moved since; then it reports no force.
    if (s.kin.overlap <= 0.0 && !contact::still_bonded(model, history.data())) continue;
    out.force_on_j[k] = f.normal * s.kin.normal + f.tangential;
    out.normal_force[k] = f.normal;
  }
  return out;
}

} // namespace tamp::engine
