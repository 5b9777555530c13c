// The engine's part of a checkpoint: all state that later steps read, written raw so that a
// resumed run continues with the same bits.
#include <fmt/format.h>
#include <stdexcept>

#include "engine/world.hpp"

namespace tamp::engine {

namespace {

void save_motion(BinaryWriter& out, const WallMotion& m) {
  out.put(m.kind);
  out.put(m.velocity);
  out.put_vector(m.table.x());
  out.put_vector(m.table.y());
  out.put(m.start_time);
  out.put(m.start_position);
  out.put(m.base);
}

void load_motion(BinaryReader& in, WallMotion& m) {
  in.get(m.kind);
  in.get(m.velocity);
  std::vector<double> x, y;
  in.get_vector(x);
  in.get_vector(y);
  m.table = Table1D(std::move(x), std::move(y));
  in.get(m.start_time);
  in.get(m.start_position);
  in.get(m.base);
}

} // namespace

void World::save(BinaryWriter& out) const {
  if (kick_pending_) throw std::logic_error("World::save: the step is open (call finish_step())");
  const auto& p = particles;
  out.put_vector(p.x), out.put_vector(p.v), out.put_vector(p.omega);
  out.put_vector(p.force), out.put_vector(p.torque);
  out.put_vector(p.radius), out.put_vector(p.mass), out.put_vector(p.inertia);
  out.put_vector(p.material), out.put_vector(p.id), out.put_vector(p.attached);
  out.put_vector(p.body), out.put_vector(p.member), out.put_vector(p.share);
  out.put_vector(p.volume);
  const auto& b = bodies_;
  out.put_vector(b.id), out.put_vector(b.x), out.put_vector(b.v), out.put_vector(b.q);
  out.put_vector(b.angular_momentum), out.put_vector(b.mass), out.put_vector(b.inertia);
  out.put_vector(b.force), out.put_vector(b.torque), out.put_vector(b.first);
  out.put_vector(b.offset), out.put_vector(b.slot);

  out.put<std::uint64_t>(state_words_);
  out.put<std::uint64_t>(walls.size());
  for (std::size_t w = 0; w < walls.size(); ++w) {
    const Wall& wall = walls[w];
    out.put_string(wall.name);
    out.put(wall.point);
    out.put(wall.speed);
    out.put(wall.active);
    save_motion(out, wall.motion);
    out.put(wall.force);
    out.put(wall.normal_force_sum);
    out.put(wall.stiffness_sum);
    out.put<std::uint64_t>(wall.contacts);
    const WallContacts& wc = wall_contacts_[w];
    out.put_vector(wc.particle), out.put(wc.all);
    out.put_vector(wc.state.raw()), out.put_vector(wc.touching);
    out.put_vector(wc.force_on_wall), out.put_vector(wc.normal_force);
    out.put_vector(wc.stiffness);
  }

  const auto& c = contacts_;
  out.put_vector(c.pairs), out.put_vector(c.state.raw()), out.put_vector(c.touching);
  // The pairs' results are not needed to resume (every one is written again before a sum reads
  // it, their rows are chosen afresh, and the outputs evaluate the forces they report): empty
  // lists, where older checkpoints have full ones.
  const std::vector<Vec3> no_results;
  const std::vector<double> no_normal_forces;
  out.put_vector(no_results), out.put_vector(no_results), out.put_vector(no_results);
  out.put_vector(no_normal_forces), out.put_vector(c.offset), out.put_vector(c.pair_of);

  out.put_vector(x_at_build_);
  out.put(forces_valid_);
  out.put(rebuild_pending_);
  out.put(steps_);
  out.put(rebuilds_);
  out.put<std::uint64_t>(touching_pairs_);
  out.put<std::uint64_t>(capped_);
}

void World::load(BinaryReader& in) {
  kick_pending_ = false; // a checkpoint holds a closed step
  auto& p = particles;
  in.get_vector(p.x), in.get_vector(p.v), in.get_vector(p.omega);
  in.get_vector(p.force), in.get_vector(p.torque);
  in.get_vector(p.radius), in.get_vector(p.mass), in.get_vector(p.inertia);
  in.get_vector(p.material), in.get_vector(p.id), in.get_vector(p.attached);
  in.get_vector(p.body), in.get_vector(p.member), in.get_vector(p.share);
  in.get_vector(p.volume);
  auto& b = bodies_;
  in.get_vector(b.id), in.get_vector(b.x), in.get_vector(b.v), in.get_vector(b.q);
  in.get_vector(b.angular_momentum), in.get_vector(b.mass), in.get_vector(b.inertia);
  in.get_vector(b.force), in.get_vector(b.torque), in.get_vector(b.first);
  in.get_vector(b.offset), in.get_vector(b.slot);
  find_attached();

  // The slots' width follows from the case's laws; a checkpoint of other laws is refused.
  const auto words = in.get<std::uint64_t>();
  if (words != state_words_)
    throw RunError(fmt::format("the checkpoint's contact histories have {} words, the case's laws "
                               "{}: it was written for other laws",
                               words, state_words_));
  const auto n_walls = in.get<std::uint64_t>();
  if (n_walls != walls.size())
    throw RunError(fmt::format("the checkpoint has {} walls, the case {}", n_walls, walls.size()));
  for (std::size_t w = 0; w < walls.size(); ++w) {
    Wall& wall = walls[w];
    const std::string name = in.get_string();
    if (name != wall.name)
      throw RunError(
          fmt::format("the checkpoint's wall '{}' is '{}' in the case", name, wall.name));
    in.get(wall.point);
    in.get(wall.speed);
    in.get(wall.active);
    load_motion(in, wall.motion);
    in.get(wall.force);
    in.get(wall.normal_force_sum);
    in.get(wall.stiffness_sum);
    wall.contacts = in.get<std::uint64_t>();
    WallContacts& wc = wall_contacts_[w];
    in.get_vector(wc.particle), in.get(wc.all);
    in.get_vector(wc.state.raw()), in.get_vector(wc.touching);
    in.get_vector(wc.force_on_wall), in.get_vector(wc.normal_force);
    in.get_vector(wc.stiffness);
  }

  auto& c = contacts_;
  in.get_vector(c.pairs), in.get_vector(c.state.raw()), in.get_vector(c.touching);
  std::vector<Vec3> old_results; // read past (see save)
  std::vector<double> old_normal_forces;
  in.get_vector(old_results), in.get_vector(old_results), in.get_vector(old_results);
  c.forget_results();
  in.get_vector(old_normal_forces), in.get_vector(c.offset), in.get_vector(c.pair_of);

  in.get_vector(x_at_build_);
  in.get(forces_valid_);
  in.get(rebuild_pending_);
  in.get(steps_);
  in.get(rebuilds_);
  touching_pairs_ = in.get<std::uint64_t>();
  capped_ = in.get<std::uint64_t>();
  time_ = static_cast<double>(steps_) * settings_.dt;
  find_uniform_pair_model();
  shared_threads_ = 0;
  wall_reach_valid_ = false;
  kicks_valid_ = false;
}

} // namespace tamp::engine
