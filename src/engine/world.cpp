#include "engine/world.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <omp.h>
#include <utility>

#include "core/diagnostics.hpp"
#include "engine/avx512.hpp"
#include "engine/contact_geometry.hpp"
#include "engine/deterministic_sum.hpp"
#include "engine/integration_pass.hpp"
#include "engine/parallel_region.hpp"

namespace tamp::engine {

namespace {
// Particles are re-ordered in space at every this many neighbour-list builds.
constexpr std::int64_t kReorderEvery = 20;
} // namespace

// The two largest of the threads' two largest (the same two on any number of threads).
#pragma omp declare reduction(largest_drifts:LargestDrifts : omp_out.merge(omp_in))

World::World(EngineSettings settings, std::size_t n_materials,
             std::vector<contact::ContactModel> models, std::vector<int> model_of_pair)
    : settings_(settings), n_materials_(n_materials), models_(std::move(models)),
      model_of_pair_(std::move(model_of_pair)), state_words_(1) {
  for (const auto& m : models_) {
    cohesive_ = cohesive_ || m.acts_beyond_contact();
    state_words_ = std::max(state_words_, contact::state_words(m.law));
  }
  contacts_.state.set_words(state_words_);
}

void World::add_wall(Wall w) {
  finish_step();
  walls.push_back(std::move(w));
  WallContacts wc; // no entries until the next force evaluation lists them
  wc.state.set_words(state_words_);
  wall_contacts_.push_back(std::move(wc));
  wall_reach_valid_ = false;
  forces_valid_ = false;
}

void World::add_particle(std::int64_t id, const Vec3& x, double radius, double density,
                         std::uint16_t material) {
  finish_step();
  particles.add(id, x, radius, density * settings_.mass_scale, material);
  kicks_valid_ = false;
  wall_reach_valid_ = false; // the walls' entries are listed again
  rebuild_pending_ = true;
  forces_valid_ = false;
}

void World::add_clump(std::int64_t id, const Vec3& x, const Quaternion& q,
                      const powder::ClumpSpec& clump, double density, std::uint16_t material) {
  finish_step();
  kicks_valid_ = false;
  const double rho = density * settings_.mass_scale;
  const double mass = rho * clump.volume;
  const Vec3 inertia = rho * clump.inertia_per_density;
  const auto b = static_cast<std::int32_t>(bodies_.size());
  bodies_.id.push_back(id);
  bodies_.x.push_back(x);
  bodies_.v.push_back({});
  bodies_.q.push_back(q);
  bodies_.angular_momentum.push_back({});
  bodies_.mass.push_back(mass);
  bodies_.inertia.push_back(inertia);
  bodies_.force.push_back({});
  bodies_.torque.push_back({});
  for (std::size_t k = 0; k < clump.offsets.size(); ++k) {
    add_particle(id, x + rotate(q, clump.offsets[k]), clump.radii[k], density, material);
    auto& p = particles;
    const std::size_t i = p.size() - 1;
    p.mass[i] = mass; // the contact laws damp with the body's mass
    p.inertia[i] = (inertia.x + inertia.y + inertia.z) / 3.0;
    p.body[i] = b;
    p.member[i] = static_cast<std::uint32_t>(k);
    p.share[i] = clump.shares[k];
    p.volume[i] = clump.shares[k] * clump.volume;
    bodies_.offset.push_back(clump.offsets[k]);
    bodies_.slot.push_back(static_cast<std::uint32_t>(i));
  }
  bodies_.first.push_back(static_cast<std::uint32_t>(bodies_.offset.size()));
}

void World::gather_body_forces() {
  auto& p = particles;
  const Vec3 g = gravity_per_mass(); // on the real mass
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    // Each member's force less the gravity gather_forces gave it (on the body's mass), then the
    // body's weight at its centre of mass.
    Vec3 f = bodies_.mass[b] * g, t;
    for (std::uint32_t k = bodies_.first[b]; k < bodies_.first[b + 1]; ++k) {
      const std::uint32_t i = bodies_.slot[k];
      const Vec3 own = p.force[i] - p.mass[i] * g;
      f += own;
      t += cross(p.x[i] - bodies_.x[b], own) + p.torque[i];
    }
    bodies_.force[b] = f;
    bodies_.torque[b] = t;
  }
}

void World::place_members(bool positions) {
  auto& p = particles;
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    const Vec3 w = bodies_.omega(b);
    for (std::uint32_t k = bodies_.first[b]; k < bodies_.first[b + 1]; ++k) {
      const std::uint32_t i = bodies_.slot[k];
      const Vec3 arm = rotate(bodies_.q[b], bodies_.offset[k]);
      if (positions) p.x[i] = bodies_.x[b] + arm;
      p.v[i] = bodies_.v[b] + cross(w, arm);
      p.omega[i] = w;
    }
  }
}

void World::reindex_bodies() {
  if (bodies_.size() == 0) return;
  auto& p = particles;
  std::vector<std::int32_t> kept(bodies_.size(), -1);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.body[i] >= 0) kept[static_cast<std::size_t>(p.body[i])] = 0;
  RigidBodies out;
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    if (kept[b] < 0) continue;
    kept[b] = static_cast<std::int32_t>(out.size());
    out.id.push_back(bodies_.id[b]);
    out.x.push_back(bodies_.x[b]);
    out.v.push_back(bodies_.v[b]);
    out.q.push_back(bodies_.q[b]);
    out.angular_momentum.push_back(bodies_.angular_momentum[b]);
    out.mass.push_back(bodies_.mass[b]);
    out.inertia.push_back(bodies_.inertia[b]);
    out.force.push_back(bodies_.force[b]);
    out.torque.push_back(bodies_.torque[b]);
    for (std::uint32_t k = bodies_.first[b]; k < bodies_.first[b + 1]; ++k) {
      out.offset.push_back(bodies_.offset[k]);
      out.slot.push_back(0);
    }
    out.first.push_back(static_cast<std::uint32_t>(out.offset.size()));
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.body[i] < 0) continue;
    const auto b = static_cast<std::size_t>(kept[static_cast<std::size_t>(p.body[i])]);
    p.body[i] = static_cast<std::int32_t>(b);
    out.slot[out.first[b] + p.member[i]] = static_cast<std::uint32_t>(i);
  }
  bodies_ = std::move(out);
}

std::size_t World::wall_index(const std::string& name) const {
  for (std::size_t w = 0; w < walls.size(); ++w)
    if (walls[w].name == name) return w;
  throw RunError(fmt::format("internal: no wall named '{}'", name));
}

LargestDrifts World::drifts_since_build() const {
  const std::size_t n = particles.size();
  LargestDrifts drifts;
#pragma omp parallel for schedule(static) reduction(largest_drifts : drifts) if (n >= kParallelMin)
  for (std::size_t i = 0; i < n; ++i) drifts.add(norm2(particles.x[i] - x_at_build_[i]));
  return drifts;
}

void World::rebuild_neighbours() {
  const std::size_t n = particles.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& x = particles.x[i];
    if (!std::isfinite(x.x) || !std::isfinite(x.y) || !std::isfinite(x.z))
      throw RunError(fmt::format(
          "particle {} has a non-finite position at t = {:.6g} s (step {}): the simulation became "
          "unstable. Likely causes: a time step too large for the contact stiffness, or overlaps "
          "beyond the law's validity",
          particles.id[i], time_, steps_));
  }
  // Particles that crossed a periodic side re-enter at the other: only between rebuilds does the
  // pair loop see them outside the box, where the nearest image still gives their distance.
  if (settings_.periodic.on())
    for (auto& x : particles.x) x = settings_.periodic.wrapped(x);
  if (rebuilds_ % kReorderEvery == 0) reorder_particles();
  auto& pairs = contacts_.next_pairs;
  search_.find(particles.x, particles.radius, settings_.skin, settings_.periodic, pairs);
  if (bodies_.size() > 0) // the members of a clump never touch each other
    std::erase_if(pairs, [&](const PairIndex& q) {
      return particles.body[q.i] >= 0 && particles.body[q.i] == particles.body[q.j];
    });
  contacts_.rebuild(n);
  find_uniform_pair_model();
  shared_threads_ = 0;
  x_at_build_ = particles.x;
  drifts_ = {};
  wall_reach_valid_ = false;
  rebuild_pending_ = false;
  ++rebuilds_;
}

void World::reorder_particles() {
  const std::size_t n = particles.size();
  if (n < 2) return;
  // Order by cell of a grid of edge 2 r_max (z, then y, then x): particles that touch sit close in
  // memory, so the pair loop reads them from cache.
  auto& p = particles;
  Vec3 lo = p.x[0];
  double r_max = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    lo = {std::min(lo.x, p.x[i].x), std::min(lo.y, p.x[i].y), std::min(lo.z, p.x[i].z)};
    r_max = std::max(r_max, p.radius[i]);
  }
  const double cell = 2.0 * r_max;
  auto coord = [&](double v, double origin) {
    return static_cast<std::uint64_t>(std::min((v - origin) / cell, 1.0e6));
  };
  std::vector<std::uint64_t> key(n);
  for (std::size_t i = 0; i < n; ++i)
    key[i] = (coord(p.x[i].z, lo.z) << 42) | (coord(p.x[i].y, lo.y) << 21) | coord(p.x[i].x, lo.x);
  std::vector<std::uint32_t> order(n); // order[new] = old
  for (std::uint32_t i = 0; i < n; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return key[a] < key[b]; });
  apply_order(order);
}

void World::apply_order(const std::vector<std::uint32_t>& order) {
  kicks_valid_ = false;
  const std::size_t n = particles.size(), kept = order.size();
  std::vector<std::uint32_t> new_of(n, ContactStore::kRemoved);
  for (std::uint32_t k = 0; k < kept; ++k) new_of[order[k]] = k;
  auto permute = [&](auto& v) {
    std::remove_reference_t<decltype(v)> out(kept);
    for (std::size_t k = 0; k < kept; ++k) out[k] = v[order[k]];
    v.swap(out);
  };
  auto& p = particles;
  permute(p.x), permute(p.v), permute(p.omega), permute(p.force), permute(p.torque);
  permute(p.radius), permute(p.mass), permute(p.inertia), permute(p.material), permute(p.id);
  permute(p.attached), permute(p.body), permute(p.member), permute(p.share), permute(p.volume);
  for (auto& wc : wall_contacts_) wc.renumber(new_of);
  if (x_at_build_.size() == n)
    permute(x_at_build_);
  else
    x_at_build_.clear(); // particles were added since the last build: it is rebuilt anyway
  contacts_.renumber(new_of);
  find_attached();
  reindex_bodies();
}

void World::find_attached() {
  attached_slots_.clear();
  for (std::size_t i = 0; i < particles.size(); ++i)
    if (particles.attached[i] >= 0) attached_slots_.push_back(i);
}

void World::attach(const std::vector<std::size_t>& slots, std::size_t w) {
  finish_step();
  // A particle glued to a wall moves with it and no longer meets it (its contact with the face
  // would be frozen at the overlap of the moment it was glued); the wall goes on meeting every
  // other particle, so none passes through it (update_wall_entries leaves the glued out).
  WallContacts& wc = wall_contacts_[w];
  for (const std::size_t i : slots) {
    particles.attached[i] = static_cast<std::int32_t>(w);
    const std::uint32_t e = wc.entry_of(static_cast<std::uint32_t>(i));
    if (e != WallContacts::kNone && wc.touching[e]) wc.open(e);
  }
  wall_reach_valid_ = false;
  find_attached();
}

Vec3 World::attached_force(std::size_t w) const {
  // The particles' total force less what the walls (the die's friction on the layer included)
  // and gravity put on them: the force of the rest of the bed.
  const Vec3 g = gravity_per_mass();
  Vec3 f;
  for (const std::size_t i : attached_slots_) {
    if (particles.attached[i] != static_cast<std::int32_t>(w)) continue;
    f += particles.force[i] - particles.mass[i] * g;
    for (const auto& wc : wall_contacts_) {
      const std::uint32_t e = wc.entry_of(static_cast<std::uint32_t>(i));
      if (e != WallContacts::kNone) f += wc.force_on_wall[e];
    }
  }
  return f;
}

std::vector<std::int64_t> World::remove_particles(const std::vector<std::size_t>& slots) {
  finish_step();
  std::vector<std::uint8_t> drop(particles.size(), 0);
  std::vector<std::int64_t> ids;
  for (const std::size_t s : slots) {
    if (drop[s]) continue;
    ids.push_back(particles.id[s]);
    drop[s] = 1;
    if (particles.body[s] >= 0) { // a clump goes whole
      const auto b = static_cast<std::size_t>(particles.body[s]);
      for (std::uint32_t k = bodies_.first[b]; k < bodies_.first[b + 1]; ++k)
        drop[bodies_.slot[k]] = 1;
    }
  }
  std::vector<std::uint32_t> order;
  for (std::uint32_t i = 0; i < particles.size(); ++i)
    if (!drop[i]) order.push_back(i);
  apply_order(order);
  // The per-particle contact lists must be rebuilt, and the forces of the remaining ones too.
  contacts_.next_pairs = contacts_.pairs;
  contacts_.rebuild(particles.size());
  shared_threads_ = 0;
  wall_reach_valid_ = false;
  rebuild_pending_ = true;
  forces_valid_ = false;
  return ids;
}

void World::compute_pair_forces() {
  const auto& p = particles;
  auto& c = contacts_;
  const std::size_t np = c.size();
  const double dt = settings_.dt;
  std::size_t touching = 0;
  double worst = 0.0;    // largest overlap / R*, for instability detection
  c.keep_every_result(); // gather_forces sums every particle from the stored results: row k = k
#pragma omp parallel for schedule(static) reduction(+ : touching) reduction(max : worst) if (np >= kParallelMin)
  for (std::size_t k = 0; k < np; ++k) {
    const std::uint32_t i = c.pairs[k].i, j = c.pairs[k].j;
    const Vec3 d = settings_.periodic.image(p.x[j] - p.x[i]);
    const double rsum = p.radius[i] + p.radius[j];
    const double dist2 = norm2(d);
    auto open_pair = [&] {
      // An open pair's slot is kept zeroed, so only a pair that just opened needs writing.
      if (c.touching[k]) {
        c.touching[k] = 0;
        c.state.clear(k); // contact lost: its history is deleted (physics/contact-laws.md M1)
        c.clear_results(k);
      }
    };
    // Apart: open, unless a cohesive contact (JKR) still holds the surfaces within its range.
    if (dist2 >= rsum * rsum &&
        !(c.touching[k] && cohesive_ &&
          this->model(p.material[i], p.material[j]).acts_beyond_contact())) {
      open_pair();
      continue;
    }
    const SpherePair s = sphere_pair(d, dist2, p.radius[i], p.radius[j], p.v[i], p.v[j], p.omega[i],
                                     p.omega[j], p.mass[i], p.mass[j], dt);
    const contact::Kinematics& kin = s.kin;
    const double overlap = kin.overlap;
    const Vec3& n = kin.normal;
    const Vec3& arm_i = s.arm_i;
    const Vec3& arm_j = s.arm_j;
    worst = std::max(worst, overlap / kin.r_eff);
    const contact::ContactModel& model = this->model(p.material[i], p.material[j]);
    const contact::ContactForce f = contact::evaluate_and_commit(model, c.state[k], kin);
    if (overlap <= 0.0 && !contact::still_bonded(model, c.state[k])) { // pulled beyond its range
      open_pair();
      continue;
    }
    c.touching[k] = 1;
    ++touching;
    const Vec3 fj = f.normal * n + f.tangential;
    c.row_force[k] = fj; // row k = pair k here
    c.row_torque_i[k] =
        cross(arm_i, -fj) + contact::rolling_torque(model.rolling_friction, f.normal, p.radius[i],
                                                    p.omega[i], p.inertia[i], dt);
    c.row_torque_j[k] =
        cross(arm_j, fj) + contact::rolling_torque(model.rolling_friction, f.normal, p.radius[j],
                                                   p.omega[j], p.inertia[j], dt);
  }
  touching_pairs_ = touching;
  max_overlap_ratio_ = worst;
}

void World::compute_wall_forces() {
  auto& p = particles;
  const double dt = settings_.dt;
  update_wall_entries();
  for (std::size_t w = 0; w < walls.size(); ++w) {
    const Wall& wall = walls[w];
    WallContacts& wc = wall_contacts_[w];
    if (const contact::ContactModel* batched = batched_wall_model(wall)) {
      max_overlap_ratio_ = std::max(max_overlap_ratio_, compute_wall_forces_batched(w, *batched));
      continue;
    }
    const Vec3 v_wall = wall.velocity();
    double worst = 0.0;
    // Only the particles with an entry can touch the wall.
    const std::size_t count = wc.size();
#pragma omp parallel for schedule(static) reduction(max : worst) if (count >= kParallelMin)
    for (std::size_t e = 0; e < count; ++e) {
      const std::size_t i = wc.particle[e];
      if (!wall.active) { // a wall taken away lets go of everything, bonds included
        if (wc.touching[e]) wc.open(e);
        continue;
      }
      const WallGap g = wall_gap(wall, p.x[i], p.radius[i]);
      const bool held = !g.touching && wc.touching[e] && cohesive_ &&
                        this->model(p.material[i], wall.material).acts_beyond_contact();
      if (!g.touching && !held) {
        if (wc.touching[e]) wc.open(e);
        continue;
      }
      // The particle is body i, the wall body j (R = infinity, m = infinity).
      const SphereWall s = sphere_wall(g, v_wall, p.radius[i], p.v[i], p.omega[i], p.mass[i], dt);
      const contact::Kinematics& kin = s.kin;
      const Vec3& arm_i = s.arm_i;
      worst = std::max(worst, g.overlap / kin.r_eff);
      const contact::ContactModel& model = this->model(p.material[i], wall.material);
      const contact::ContactForce f = contact::evaluate_and_commit(model, wc.state[e], kin);
      if (held && !contact::still_bonded(model, wc.state[e])) {
        wc.open(e);
        continue;
      }
      wc.touching[e] = 1;
      const Vec3 f_wall = f.normal * g.normal + f.tangential;
      wc.force_on_wall[e] = f_wall;
      wc.normal_force[e] = f.normal;
      wc.stiffness[e] = f.stiffness;
      p.force[i] -= f_wall;
      p.torque[i] += cross(arm_i, -f_wall) + contact::rolling_torque(model.rolling_friction,
                                                                     f.normal, p.radius[i],
                                                                     p.omega[i], p.inertia[i], dt);
    }
    max_overlap_ratio_ = std::max(max_overlap_ratio_, worst);
  }
  sum_wall_forces();
}

void World::sum_wall_forces() {
  const std::size_t n = particles.size();
  for (std::size_t w = 0; w < walls.size(); ++w) {
    const WallContacts& wc = wall_contacts_[w];
    // A particle without an entry adds exact zeros: the sums over the entries have the bits of
    // sums over all particles.
    const auto force = [&](std::size_t e) { return wc.force_on_wall[e]; };
    // Normal force and stiffness in one pass (component-wise: the same sums as two passes).
    const auto normal = [&](std::size_t e) {
      return Vec3{wc.normal_force[e], wc.stiffness[e], 0.0};
    };
    walls[w].force = deterministic_sum_over<Vec3>(wc.particle, n, force);
    const Vec3 sums = deterministic_sum_over<Vec3>(wc.particle, n, normal);
    walls[w].normal_force_sum = sums.x;
    walls[w].stiffness_sum = sums.y;
    std::size_t touching = 0;
    for (const std::uint8_t t : wc.touching) touching += t;
    walls[w].contacts = touching;
  }
}

void World::update_wall_entries() {
  const std::size_t n = particles.size();
  // The reference path lists every particle at every wall (what the entries must reproduce).
  // Particles attached to a wall never meet it (World::attach).
  const auto meets = [&](std::size_t i, std::size_t w) {
    return particles.attached[i] != static_cast<std::int32_t>(w);
  };
  if (reference_only_) {
    std::vector<std::uint32_t> every;
    for (std::size_t w = 0; w < walls.size(); ++w) {
      WallContacts& wc = wall_contacts_[w];
      if (wc.all && wall_reach_valid_) continue;
      every.clear();
      for (std::size_t i = 0; i < n; ++i)
        if (meets(i, w)) every.push_back(static_cast<std::uint32_t>(i));
      wc.rebuild(every, true);
    }
    wall_reach_valid_ = true; // until particles are added, removed, re-ordered or attached
    return;
  }
  const double skin = settings_.skin;
  bool current = wall_reach_valid_ && wall_at_reach_.size() == walls.size();
  for (std::size_t w = 0; current && w < walls.size(); ++w) {
    const Wall& now = walls[w];
    const Wall& then = wall_at_reach_[w];
    // Anything but a translation that, with the largest particle's move, stays within the skin
    // makes new lists.
    current = !wall_contacts_[w].all && now.shape == then.shape && now.active == then.active &&
              now.inward == then.inward && now.disc_radius == then.disc_radius &&
              now.radius == then.radius && now.top == then.top &&
              norm(now.point - then.point) + drifts_.largest() <= skin;
  }
  if (current) return;
  // Lists from the positions of the last neighbour-list build: while a wall's move since its list
  // plus the largest particle's move since the build stay within the skin (the test above), a
  // reach of one skin misses no contact. A cohesive contact held apart (JKR, a Storakers bond)
  // keeps its entry while it holds, listed or not (WallContacts::rebuild): cohesive laws need no
  // more (every particle had an entry at every wall before: three times the wall work of a bonded
  // die bed, for the same bits).
  const auto& x = x_at_build_.size() == n ? x_at_build_ : particles.x;
  wall_at_reach_ = walls;
  std::vector<std::uint32_t> within;
  for (std::size_t w = 0; w < walls.size(); ++w) {
    within.clear();
    for (std::size_t i = 0; i < n; ++i)
      if (within_reach(walls[w], x[i], particles.radius[i], skin) && meets(i, w))
        within.push_back(static_cast<std::uint32_t>(i));
    wall_contacts_[w].rebuild(within, false);
  }
  wall_reach_valid_ = true;
}

void World::gather_forces() {
  auto& p = particles;
  const auto& c = contacts_;
  const std::size_t n = p.size();
  const Vec3 g = gravity_per_mass(); // on the real mass
#pragma omp parallel for schedule(static) if (n >= kParallelMin)
  for (std::size_t i = 0; i < n; ++i) {
    const ContactStore::Sums sums = c.sums_of(static_cast<std::uint32_t>(i), p.mass[i] * g);
    p.force[i] = sums.force;
    p.torque[i] = sums.torque;
  }
}

void World::compute_forces() {
  // Taken at once: a call that throws leaves no preset behind for a later one.
  const bool preset = std::exchange(forces_preset_, false);
  bool rows_written = std::exchange(rows_written_, false);
  if (!drift_checked_ && !rebuild_pending_) drifts_ = drifts_since_build();
  drift_checked_ = false;
  const bool rebuild = rebuild_pending_ || drifts_.exceed(settings_.skin);
  position_radius_current_ = false;
  if (rebuild) {
    const StageTimer timer(time_stages_, stage_seconds_.neighbours);
    rebuild_neighbours();
    rows_written = false; // (the particles may be in a new order)
  }
  // The walls in the pair stage's region where they all take the batched path: each thread meets
  // them with its own particles, after their pair forces, without a barrier per wall.
  const bool batched_pairs = uniform_pair_model_ >= 0 && !reference_only_;
  const bool walls_with_pairs = batched_pairs && find_batched_wall_models();
  {
    const StageTimer timer(time_stages_, stage_seconds_.pairs);
    if (batched_pairs) { // sets force = gravity + pair forces (and the walls')
      if (walls_with_pairs) update_wall_entries();
      compute_pair_forces_batched(preset, walls_with_pairs, rows_written);
    } else {
      compute_pair_forces();
      gather_forces(); // sets force = gravity + pair forces
    }
  }
  const StageTimer timer(time_stages_, stage_seconds_.walls);
  if (walls_with_pairs) // (the pair stage's timer took the walls' time; thread 0's is moved)
    sum_wall_forces();
  else
    compute_wall_forces(); // adds wall forces, each particle in a fixed wall order
  gather_body_forces();
  forces_valid_ = true;
}

const double* World::position_radius_rows() {
  if (!position_radius_current_) {
    position_radius_.resize(particles.size());
    position_radius_.copy(particles, 0, particles.size());
    position_radius_current_ = true;
  }
  return position_radius_.data();
}

void World::refresh_kicks() {
  const std::size_t n = particles.size();
  if (kicks_valid_ && kick_v_.size() == n) return;
  const double half = 0.5 * settings_.dt;
  kick_v_.resize(n);
  kick_omega_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    kick_v_[i] = half / particles.mass[i];
    kick_omega_[i] = half / particles.inertia[i];
  }
  kicks_valid_ = true;
}

void World::step() {
  advance();
  finish_step();
}

void World::advance() {
  // The step's time, for the choice of its thread count (measured over the whole step: the list
  // builds included, which the threads share too).
  std::chrono::steady_clock::time_point step_start;
  if (thread_choice_) {
    const int threads = thread_choice_->threads();
    if (threads != omp_get_max_threads()) omp_set_num_threads(threads);
    step_start = std::chrono::steady_clock::now();
  }
  advance_on_set_threads();
  if (thread_choice_)
    thread_choice_->record(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - step_start).count());
}

void World::advance_on_set_threads() {
  if (!forces_valid_) compute_forces();
  auto& p = particles;
  const std::size_t n = p.size();
  const double dt = settings_.dt;
  const double half = 0.5 * dt;
  refresh_kicks();
  // The drift measures each displacement since the last build as it moves the particle (one pass
  // over the positions, not two), where no particle moves after it: drifts_since_build().
  const bool check_drift =
      x_at_build_.size() == n && attached_slots_.empty() && bodies_.size() == 0;
  LargestDrifts drifts;
  // An open step (kick_pending_) is closed in the same pass, particle by particle, before this
  // step's opening half kick: the same operations in the same order as finish_step() and a pass
  // of its own, one stream over the particles instead of two (at 200k particles the passes read
  // every particle's state from memory). Eight particles at a time where the processor can
  // (engine/integration_pass.hpp).
  const bool closing = kick_pending_;
  // Where the batched pair stage comes next, the pass sets the forces to the weights once the
  // kicks have read them: that stage's own pass over the particles was 5 % of a wide size
  // distribution's run (forces_preset_).
  const bool preset = uniform_pair_model_ >= 0 && !reference_only_;
  // And the pair stage's rows of position and radius, where it reads them (the scans eight at a
  // time) and nothing moves a particle after the pass (attached particles, clumps' members).
  const bool rows = preset && avx512_available() && attached_slots_.empty() && bodies_.size() == 0;
  if (rows) position_radius_.resize(n);
  const IntegrationArrays arrays{p.x.data(),
                                 p.v.data(),
                                 p.omega.data(),
                                 p.force.data(),
                                 p.torque.data(),
                                 kick_v_.data(),
                                 kick_omega_.data(),
                                 check_drift ? x_at_build_.data() : nullptr,
                                 preset ? p.mass.data() : nullptr,
                                 rows ? p.radius.data() : nullptr,
                                 rows ? position_radius_.data() : nullptr};
  const IntegrationStep how{dt, settings_.velocity_cap, closing, gravity_per_mass()};
  double vmax2 = 0.0;
  std::size_t capped = 0;
  // (engine/parallel_region.hpp: on one thread, no OpenMP team and none of its barriers)
  parallel_region(n >= kParallelMin ? omp_get_max_threads() : 1,
                  [&](const std::size_t t, const std::size_t threads) {
                    // Each thread a range of whole eights (integration_pass.hpp takes eight at a
                    // time).
                    const std::size_t eights = (n + 7) / 8;
                    const std::size_t begin = std::min(n, eights * t / threads * 8);
                    const std::size_t end = std::min(n, eights * (t + 1) / threads * 8);
                    IntegrationTotals mine;
                    integrate_particles(arrays, how, begin, end, mine);
#pragma omp critical(tamp_particles_pass_totals)
                    {
                      drifts.merge(mine.drifts);
                      vmax2 = fold_speed2(vmax2, mine.largest_v2);
                      capped += mine.capped;
                    }
                  });
  if (closing) {
    max_speed2_ = vmax2;
    capped_ = capped;
    kick_pending_ = false;
  }
  // Attached particles move with their wall instead (this step's velocity of the wall).
  for (const std::size_t i : attached_slots_) {
    const Vec3 v_wall = walls[static_cast<std::size_t>(p.attached[i])].velocity();
    p.x[i] += dt * (v_wall - p.v[i]);
    p.v[i] = v_wall;
    p.omega[i] = {};
  }
  // Clumps: half a kick of momentum and angular momentum, a drift of the centre and a rotation by
  // the half-step angular velocity; the members follow.
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    bodies_.v[b] += (half / bodies_.mass[b]) * bodies_.force[b];
    bodies_.angular_momentum[b] += half * bodies_.torque[b];
    bodies_.x[b] += dt * bodies_.v[b];
    bodies_.q[b] = normalized(rotation(bodies_.omega(b), dt) * bodies_.q[b]);
  }
  if (bodies_.size() > 0) place_members(true);
  ++steps_;
  time_ = static_cast<double>(steps_) * dt; // no drift from summing dt
  for (auto& w : walls) w.move_to(time_);
  drift_checked_ = check_drift;
  drifts_ = drifts;
  forces_preset_ = preset;
  rows_written_ = rows;
  compute_forces();
  refresh_kicks(); // a rebuild may have re-ordered the particles: an open step's readers need them
  // Attached particles and clumps take their velocities from their wall and body after the kick:
  // their steps close at once.
  kick_pending_ = true;
  if (!attached_slots_.empty() || bodies_.size() > 0) finish_step();
}

void World::finish_step() {
  if (!kick_pending_) return;
  kick_pending_ = false;
  auto& p = particles;
  const std::size_t n = p.size();
  const double half = 0.5 * settings_.dt;
  double vmax2 = 0.0;
  const double cap = settings_.velocity_cap;
  std::size_t capped = 0;
#pragma omp parallel for schedule(static) reduction(max : vmax2) reduction(+ : capped) if (n >= kParallelMin)
  for (std::size_t i = 0; i < n; ++i) {
    const double v2 = close_half_kick(p.v[i], p.omega[i], kick_v_[i], kick_omega_[i], p.force[i],
                                      p.torque[i], cap, capped);
    vmax2 = fold_speed2(vmax2, v2);
  }
  for (const std::size_t i : attached_slots_) {
    p.v[i] = walls[static_cast<std::size_t>(p.attached[i])].velocity();
    p.omega[i] = {};
  }
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    bodies_.v[b] += (half / bodies_.mass[b]) * bodies_.force[b];
    bodies_.angular_momentum[b] += half * bodies_.torque[b];
    const double v2 = norm2(bodies_.v[b]);
    if (cap > 0.0 && v2 > cap * cap) {
      bodies_.v[b] *= cap / std::sqrt(v2);
      ++capped;
    }
  }
  if (bodies_.size() > 0) {
    place_members(false);
    for (const std::uint32_t i : bodies_.slot) {
      vmax2 = fold_speed2(vmax2, norm2(p.v[i]));
    }
  }
  max_speed2_ = vmax2; // before the cap: a runaway is still seen
  capped_ = capped;
}

void World::full_step_velocities(std::size_t i, Vec3& v, Vec3& omega) const {
  v = particles.v[i], omega = particles.omega[i];
  if (!kick_pending_) return;
  std::size_t capped = 0; // (a copy: the step's count is finish_step()'s)
  close_half_kick(v, omega, kick_v_[i], kick_omega_[i], particles.force[i], particles.torque[i],
                  settings_.velocity_cap, capped);
}

double World::kinetic_energy() const {
  const auto& p = particles;
  double clumps = 0.0;
  for (std::size_t b = 0; b < bodies_.size(); ++b) clumps += bodies_.kinetic_energy(b);
  return clumps + deterministic_sum<double>(p.size(), [&](std::size_t i) {
           if (p.body[i] >= 0) return 0.0; // counted with its clump
           Vec3 v, omega;
           full_step_velocities(i, v, omega);
           return 0.5 * p.mass[i] * norm2(v) + 0.5 * p.inertia[i] * norm2(omega);
         });
}

void World::check_stability(double max_overlap, double max_speed) const {
  const bool too_fast = !(max_speed2_ <= max_speed * max_speed);
  const bool too_deep = !(max_overlap_ratio_ <= max_overlap);
  if (!too_fast && !too_deep) return;
  const auto& p = particles;
  std::string what;
  std::size_t culprit = 0;
  if (too_fast) {
    // The velocities at the full step of the positions reported (an open step's closed on
    // copies), as particles_failed.vtp holds them; the check itself saw the step before's.
    double worst = -1.0;
    Vec3 v, omega, v_culprit;
    for (std::size_t i = 0; i < p.size(); ++i) {
      full_step_velocities(i, v, omega);
      const double v2 = norm2(v);
      if (!(v2 <= worst)) worst = v2, culprit = i, v_culprit = v;
      if (std::isnan(v2)) break;
    }
    what = fmt::format("particle {} moves at {:.3g} m/s (limit simulation.max_speed = {:g} m/s) at "
                       "x = ({:.4g}, {:.4g}, {:.4g}) m",
                       p.id[culprit], std::sqrt(norm2(v_culprit)), max_speed, p.x[culprit].x,
                       p.x[culprit].y, p.x[culprit].z);
  }
  double crit = 0.0;
  if (too_deep) {
    double worst = -1.0;
    std::size_t worst_pair = contacts_.size();
    for (std::size_t k = 0; k < contacts_.size(); ++k) {
      if (!contacts_.touching[k]) continue;
      const auto [i, j] = contacts_.pairs[k];
      const double r_eff = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
      const double ratio =
          (p.radius[i] + p.radius[j] - norm(settings_.periodic.image(p.x[j] - p.x[i]))) / r_eff;
      if (ratio > worst) worst = ratio, worst_pair = k;
    }
    if (worst_pair < contacts_.size()) {
      const auto [i, j] = contacts_.pairs[worst_pair];
      const double r_eff = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
      const double m_eff = p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]);
      crit = model(p.material[i], p.material[j]).critical_dt(m_eff, r_eff, worst * r_eff);
      what += fmt::format("{}the contact of particles {} and {} (law {}) overlaps {:.3g} R* (limit "
                          "simulation.max_overlap = {:g} R*)",
                          what.empty() ? "" : "; ", p.id[i], p.id[j],
                          model(p.material[i], p.material[j]).keyword(), worst, max_overlap);
      culprit = i;
    } else {
      what += fmt::format("{}a particle overlaps a wall by {:.3g} R* (limit {:g})",
                          what.empty() ? "" : "; ", max_overlap_ratio_, max_overlap);
    }
  }
  throw RunError(fmt::format(
      "instability at t = {:.6g} s (step {}): {}. Likely causes: the time step {:g} s is too large "
      "for the contact stiffness{}, mass scaling is too high, or the punch load is beyond the "
      "law's range. Lower simulation.time_step (or use \"auto\").",
      time_, steps_, what, settings_.dt,
      crit > 0 ? fmt::format(" (critical step at this overlap: {:.3g} s)", crit) : ""));
}

} // namespace tamp::engine
