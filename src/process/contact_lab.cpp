#include "process/contact_lab.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>

#include "contact/contact_model.hpp"
#include "contact/law_state_fields.hpp"
#include "core/diagnostics.hpp"

namespace tamp::process {

LabResult run_contact_lab(const io::Model& model, std::ostream& csv) {
  if (!model.contact_test) throw RunError("the case file has no [contact_test] section");
  const io::ContactTest& t = *model.contact_test;
  const std::size_t nm = model.materials.size();
  const contact::ContactModel& law =
      model.models[static_cast<std::size_t>(model.model_of_pair[t.a * nm + t.b])];
  const double r = 0.5 * t.diameter;
  const double m = model.materials[t.a].elastic.density * (4.0 / 3.0) * M_PI * r * r * r;
  const double r_eff = t.wall ? r : 0.5 * r; // R* = R_i R_j/(R_i + R_j); a wall: R_i
  const double m_eff = t.wall ? m : 0.5 * m;

  contact::StateSlot state{}; // a fresh contact of every law

  const auto names = contact::state_names(law.law);
  csv << "time_s,overlap_m,overlap_rate_m_per_s,normal_force_N,tangential_force_N,stiffness_N_per_"
         "m";
  for (const auto& n : names) csv << "," << n;
  csv << "\n";

  LabResult res;
  res.min_force = std::numeric_limits<double>::infinity();
  res.max_force = -std::numeric_limits<double>::infinity();
  double time = 0.0, overlap = 0.0, last_fn = 0.0;
  auto step = [&](double delta, double rate) {
    contact::ContactForce f{};
    // A cohesive contact (JKR) that has formed acts at negative overlaps until it breaks.
    const bool held = law.acts_beyond_contact() && contact::still_bonded(law, state.data());
    if (delta > 0.0 || held) {
      contact::Kinematics k;
      k.overlap = delta;
      k.overlap_rate = rate;
      k.normal = {0.0, 0.0, 1.0};
      k.v_tangential = {t.tangential_rate, 0.0, 0.0};
      k.r_eff = r_eff;
      k.m_eff = m_eff;
      k.dt = t.dt;
      f = contact::evaluate_and_commit(law, state.data(), k);
    } else {
      state = {}; // the contact opened: its history is deleted
    }
    // Work done on the contact (trapezoid in overlap): the energy the contact absorbed.
    res.dissipated += 0.5 * (f.normal + last_fn) * (delta - overlap);
    last_fn = f.normal;
    overlap = delta;
    csv << fmt::format("{:.9g},{:.12g},{:.9g},{:.12g},{:.12g},{:.9g}", time, delta, rate, f.normal,
                       norm(f.tangential), f.stiffness);
    for (const double v : contact::state_values(law.law, state.data()))
      csv << fmt::format(",{:.12g}", v);
    csv << "\n";
    res.max_force = std::max(res.max_force, f.normal);
    res.min_force = std::min(res.min_force, f.normal);
    ++res.rows;
    return f.normal;
  };

  if (!t.path.empty()) {
    for (const auto& seg : t.path) {
      const double dir = seg.overlap >= overlap ? 1.0 : -1.0;
      const std::size_t max_steps = 100000000;
      for (std::size_t k = 0; k < max_steps; ++k) {
        if (dir * (seg.overlap - overlap) <= 0.0) break;
        const double next = dir > 0 ? std::min(seg.overlap, overlap + seg.rate * t.dt)
                                    : std::max(seg.overlap, overlap - seg.rate * t.dt);
        time += t.dt;
        step(next, dir * seg.rate);
      }
    }
    return res;
  }
  // Head-on collision of the relative coordinate: m* d^2(delta)/dt^2 = -F_n, velocity Verlet.
  const double v0 = *t.collision;
  double v = v0, a = 0.0;
  bool touched = false;
  for (std::size_t k = 0; k < 100000000; ++k) {
    v += 0.5 * t.dt * a;
    const double next = overlap + v * t.dt;
    time += t.dt;
    const double fn = step(next, v);
    a = -fn / m_eff;
    v += 0.5 * t.dt * a;
    if (next > 0.0) touched = true;
    if (touched && next <= 0.0) break;
  }
  res.restitution = -v / v0;
  return res;
}

} // namespace tamp::process
