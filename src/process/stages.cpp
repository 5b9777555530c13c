#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fmt/format.h>
#include <limits>

#include "core/diagnostics.hpp"
#include "io/case_file.hpp"
#include "powder/ballistic_deposition.hpp"
#include "powder/insertion.hpp"
#include "process/failure_detector.hpp"
#include "process/stage.hpp"

namespace tamp::process {

namespace {

double elapsed(const StageContext& c) {
  return c.world.time() - c.stage_start;
}

engine::Wall& upper(StageContext& c) {
  return c.world.walls[c.die.upper];
}

engine::Wall& lower(StageContext& c) {
  return c.world.walls[c.die.lower];
}

engine::WallMotion moving_at(double speed) {
  engine::WallMotion m;
  m.kind = engine::WallMotion::Kind::velocity;
  m.velocity = speed;
  return m;
}

void hold_wall_here(engine::Wall& w, double t) {
  w.set_motion(engine::WallMotion{}, t);
}

// The pressure servo: the downward punch speed that closes the force error in `response_time` at
// the stiffness the punch meets (the sum of its contacts' dF/d(delta), an upper bound of the bed's
// stiffness, so the response is never faster than asked and does not overshoot by overestimating
// the bed), within +-max_speed; with no contact, the punch moves down at max_speed.
void servo_punch(engine::Wall& punch, double target_force, double max_speed, double response_time,
                 double t) {
  const double k = punch.stiffness_sum;
  const double down = k > 0.0 ? (target_force - punch.force.z) / (k * response_time) : max_speed;
  engine::WallMotion m;
  m.kind = engine::WallMotion::Kind::velocity;
  m.velocity = -std::clamp(down, -max_speed, max_speed);
  punch.set_motion(std::move(m), t);
}

// The particles of the powder in a random order (the same for a seed), for fills that build the
// bed bottom up: a prefix of the list is a sample of the whole size distribution.
std::vector<powder::ParticleSpec> shuffled_particles(const io::Model& m, Rng& rng) {
  std::vector<powder::ParticleSpec> list = powder::particle_list(m.powder.classes);
  for (std::size_t i = list.size(); i > 1; --i) {
    const auto j = static_cast<std::size_t>(rng.uniform() * static_cast<double>(i));
    std::swap(list[i - 1], list[std::min(j, i - 1)]);
  }
  return list;
}

// What a fill reports: the bed it made.
std::vector<StageResult> fill_results(const StageContext& c, const io::FillStage& spec,
                                      std::size_t struck_off, std::size_t unsettled) {
  const auto& p = c.world.particles;
  const double floor = c.world.walls[c.die.lower].point.z;
  double top = floor, mass = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    top = std::max(top, p.x[i].z + p.radius[i]);
    mass += p.mass[i] * p.share[i] / c.world.settings().mass_scale;
  }
  const double height = top - floor;
  const double fraction =
      height > 0 ? analysis::solid_volume(p) / (c.die.punch_area() * height) : 0.0;
  std::vector<StageResult> out = {{"particles", static_cast<double>(p.size())},
                                  {"mass_kg", mass},
                                  {"bed_height_m", height},
                                  {"solid_fraction", fraction}};
  if (spec.height) out.push_back({"struck_off_particles", static_cast<double>(struck_off)});
  if (spec.method == io::FillStage::Method::ballistic)
    out.push_back({"unsettled_particles", static_cast<double>(unsettled)});
  return out;
}

// Strikes off the powder above the fill height (the centres above it), as the fill shoe's edge
// wipes a die level; throws if the powder did not reach the height. Returns how many it removed.
std::size_t strike_off(StageContext& c, double height) {
  const auto& p = c.world.particles;
  const double level = c.world.walls[c.die.lower].point.z + height;
  std::vector<std::size_t> above;
  double top = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i) {
    top = std::max(top, p.x[i].z + p.radius[i]);
    if (p.x[i].z > level) above.push_back(i);
  }
  if (top < level)
    throw RunError(fmt::format(
        "fill: the powder fills the die only to {:.4g} m above the lower punch, below the fill "
        "height of {:.4g} m: give more powder (powder.count or powder.mass, or leave both out and "
        "the fill takes what it needs) or a lower height",
        top - c.world.walls[c.die.lower].point.z, height));
  c.world.remove_particles(above);
  c.world.ensure_forces();
  return above.size();
}

void add_particles(StageContext& c, const std::vector<powder::ParticleSpec>& list,
                   std::size_t first, const std::vector<Vec3>& x, const Vec3& velocity) {
  for (std::size_t k = 0; k < x.size(); ++k) {
    const auto& q = list[first + k];
    c.world.add_particle(static_cast<std::int64_t>(first + k + 1), x[k], 0.5 * q.diameter,
                         q.density, q.material);
    c.world.particles.v.back() = velocity;
  }
}

// fill, random: random sequential insertion into the die, from the lower punch up to the height
// at which the powder occupies `packing_fraction` of the region; ballistic: deposition sphere by
// sphere, struck off at the fill height. Both instantaneous: no time steps.
class Fill final : public Stage {
public:
  explicit Fill(const io::FillStage& s) : spec_(s) {}
  void begin(StageContext& c) override {
    const io::Model& m = c.model;
    const double floor = c.world.walls[c.die.lower].point.z;
    if (spec_.method == io::FillStage::Method::ballistic) {
      const auto list = shuffled_particles(m, c.rng);
      std::vector<double> diameters;
      for (const auto& q : list) diameters.push_back(q.diameter);
      const auto deposit = powder::deposit_ballistic({m.die.radius, floor}, diameters, c.rng);
      check_below_upper_punch(c, list, deposit.centres);
      add_particles(c, list, 0, deposit.centres, {});
      unsettled_ = deposit.unsettled;
      if (spec_.height) struck_off_ = strike_off(c, *spec_.height);
      if (unsettled_ > 0)
        c.warnings.push_back(fmt::format(
            "ballistic fill: {} of {} particles were wedged before they found a stable rest "
            "(they touch their supports without overlap; a settle stage lets them find it)",
            unsettled_, list.size()));
      return;
    }
    const double r = 0.5 * io::largest_diameter(m);
    const double solid = powder::total_volume(m.powder.classes);
    if (!m.powder.clump.empty()) {
      fill_clumps(c, r);
      return;
    }
    if (m.die.periodic_box) {
      const std::vector<powder::ParticleSpec> particles = powder::particle_list(m.powder.classes);
      std::vector<double> diameters;
      for (const auto& q : particles) diameters.push_back(q.diameter);
      const powder::PeriodicBoxRegion box{-0.5 * m.die.width_x,
                                          -0.5 * m.die.width_y,
                                          m.die.width_x,
                                          m.die.width_y,
                                          floor,
                                          floor + solid / (spec_.packing_fraction * m.die.area()) +
                                              2.0 * r};
      add_particles(
          c, particles, 0,
          powder::insert_random_sequential(box, diameters, 0.02 * diameters.back(), c.rng), {});
      return;
    }
    const double inner = m.die.radius - r;
    powder::CylinderRegion region;
    region.radius = m.die.radius;
    region.z_low = floor;
    region.z_high =
        region.z_low + solid / (spec_.packing_fraction * M_PI * inner * inner) + 2.0 * r;
    const std::vector<powder::ParticleSpec> particles = powder::particle_list(m.powder.classes);
    std::vector<double> diameters;
    for (const auto& q : particles) diameters.push_back(q.diameter);
    const auto x =
        powder::insert_random_sequential(region, diameters, 0.02 * diameters.back(), c.rng);
    add_particles(c, particles, 0, x, {});
  }
  bool done(StageContext&) override { return true; }
  double progress(const StageContext&) const override { return 1.0; }
  std::string ended_by() const override {
    return spec_.height ? "filled to the height and struck off" : "all particles inserted";
  }
  std::vector<StageResult> results(const StageContext& c) const override {
    return fill_results(c, spec_, struck_off_, unsettled_);
  }

private:
  // Clumps: their bounding spheres are inserted as spheres are (so the clumps cannot overlap),
  // each clump turned at random (uniformly over orientations, Shoemake's method).
  void fill_clumps(StageContext& c, double r) const {
    const io::Model& m = c.model;
    const auto& shape = m.powder.clump_shape;
    const double floor = c.world.walls[c.die.lower].point.z, inner = m.die.radius - r;
    const powder::CylinderRegion region{
        m.die.radius, floor,
        floor + io::fill_volume(m) / (spec_.packing_fraction * M_PI * inner * inner) + 2.0 * r};
    const auto particles = powder::particle_list(m.powder.classes);
    std::vector<double> bounding;
    for (const auto& q : particles) bounding.push_back(2.0 * shape.bounding_radius * q.diameter);
    const auto x =
        powder::insert_random_sequential(region, bounding, 0.02 * bounding.back(), c.rng);
    for (std::size_t k = 0; k < x.size(); ++k) {
      const double d = particles[k].diameter;
      const powder::ClumpSpec spec = shape.at_size(d);
      const double u1 = c.rng.uniform(), u2 = 2.0 * M_PI * c.rng.uniform(),
                   u3 = 2.0 * M_PI * c.rng.uniform();
      const engine::Quaternion q{std::sqrt(1 - u1) * std::sin(u2), std::sqrt(1 - u1) * std::cos(u2),
                                 std::sqrt(u1) * std::sin(u3), std::sqrt(u1) * std::cos(u3)};
      c.world.add_clump(static_cast<std::int64_t>(k + 1), x[k], q, spec, particles[k].density,
                        particles[k].material);
    }
  }

  static void check_below_upper_punch(const StageContext& c,
                                      const std::vector<powder::ParticleSpec>& list,
                                      const std::vector<Vec3>& x) {
    const double ceiling = c.world.walls[c.die.upper].point.z;
    for (std::size_t k = 0; k < x.size(); ++k)
      if (x[k].z + 0.5 * list[k].diameter > ceiling)
        throw RunError(fmt::format(
            "fill: the deposited powder rises above the upper punch at {:.4g} m: make the die "
            "higher (die.height), or fill to a height",
            ceiling));
  }

  io::FillStage spec_;
  std::size_t struck_off_ = 0, unsettled_ = 0;
};

// fill, pour: gravity pouring. The shuffled powder enters layer by layer at the top of the die
// (each layer placed without overlaps at `packing_fraction`, moving down at `velocity`); the next
// layer enters when the last one has fallen out of the layer's space. The stage ends when all
// particles are in and the bed rests (E_kin/E_pot below the threshold), then strikes off the
// powder above the fill height.
class Pour final : public Stage {
public:
  explicit Pour(const io::FillStage& s) : spec_(s) {}
  void begin(StageContext& c) override {
    pending_ = shuffled_particles(c.model, c.rng);
    total_ = pending_.size();
    const double d_max = io::largest_diameter(c.model);
    layer_top_ = c.world.walls[c.die.upper].point.z - 0.05 * d_max;
    layer_bottom_ = layer_top_ - spec_.layer_thickness;
    next_check_ = c.world.time();
  }
  bool done(StageContext& c) override {
    if (c.world.time() < next_check_) return false;
    next_check_ += kCheckInterval;
    if (elapsed(c) >= spec_.max_duration) {
      if (inserted_ < total_)
        throw RunError(fmt::format(
            "fill (pour): only {} of {} particles entered the die in max_duration = {:g} s: the "
            "bed has reached the pour layer at the top of the die (make the die higher or fill to "
            "a lower height) or the pour needs longer (max_duration)",
            inserted_, total_, spec_.max_duration));
      c.warnings.push_back(fmt::format("fill (pour) hit max_duration = {:g} s before the bed came "
                                       "to rest (last E_kin/E_pot {:.3g})",
                                       spec_.max_duration, ratio_));
      return finish(c, "max_duration");
    }
    if (inserted_ < total_) {
      if (layer_clear(c)) insert_layer(c);
      return false;
    }
    const double pe = analysis::potential_energy(c.world, c.world.walls[c.die.lower].point.z);
    ratio_ = pe > 0 ? c.world.kinetic_energy() / pe : 0.0;
    if (ratio_ < spec_.kinetic_to_potential)
      return finish(c, fmt::format("all poured, E_kin/E_pot = {:.3g} < {:g}", ratio_,
                                   spec_.kinetic_to_potential));
    return false;
  }
  double progress(const StageContext& c) const override {
    const double by_time = elapsed(c) / spec_.max_duration;
    return std::max(by_time, 0.9 * static_cast<double>(inserted_) /
                                 static_cast<double>(std::max<std::size_t>(total_, 1)));
  }
  std::string ended_by() const override { return ended_by_; }
  std::vector<StageResult> results(const StageContext& c) const override {
    return fill_results(c, spec_, struck_off_, 0);
  }
  void save(BinaryWriter& out) const override {
    out.put<std::uint64_t>(pending_.size());
    for (const auto& q : pending_) out.put(q.diameter), out.put(q.material), out.put(q.density);
    out.put<std::uint64_t>(total_), out.put<std::uint64_t>(inserted_);
    out.put(next_check_), out.put(ratio_), out.put(layer_top_), out.put(layer_bottom_);
  }
  void load(BinaryReader& in) override {
    std::uint64_t n = 0, total = 0, inserted = 0;
    in.get(n);
    pending_.resize(n);
    for (auto& q : pending_) in.get(q.diameter), in.get(q.material), in.get(q.density);
    in.get(total), in.get(inserted);
    total_ = total, inserted_ = inserted;
    in.get(next_check_), in.get(ratio_), in.get(layer_top_), in.get(layer_bottom_);
  }

private:
  static constexpr double kCheckInterval = 1e-3; // [s]

  // No particle reaches into the layer's space.
  bool layer_clear(const StageContext& c) const {
    const auto& p = c.world.particles;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.x[i].z + p.radius[i] > layer_bottom_) return false;
    return true;
  }

  // The next particles whose volume fills `packing_fraction` of the layer, placed in it.
  void insert_layer(StageContext& c) {
    const double inner = c.model.die.radius - 0.5 * io::largest_diameter(c.model);
    const double room =
        spec_.packing_fraction * M_PI * inner * inner * (layer_top_ - layer_bottom_);
    std::vector<double> diameters;
    double volume = 0.0;
    for (std::size_t k = inserted_; k < total_; ++k) {
      const double d = pending_[k - inserted_].diameter;
      const double v = M_PI / 6.0 * d * d * d;
      if (!diameters.empty() && volume + v > room) break;
      diameters.push_back(d), volume += v;
    }
    const powder::CylinderRegion region{c.model.die.radius, layer_bottom_, layer_top_};
    const auto x =
        powder::insert_random_sequential(region, diameters, 0.02 * diameters.back(), c.rng);
    std::vector<powder::ParticleSpec> layer(
        pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(diameters.size()));
    // Ids continue the count of the particles poured so far.
    for (std::size_t k = 0; k < x.size(); ++k) {
      const auto& q = layer[k];
      c.world.add_particle(static_cast<std::int64_t>(inserted_ + k + 1), x[k], 0.5 * q.diameter,
                           q.density, q.material);
      c.world.particles.v.back() = {0.0, 0.0, -spec_.velocity};
    }
    pending_.erase(pending_.begin(),
                   pending_.begin() + static_cast<std::ptrdiff_t>(diameters.size()));
    inserted_ += diameters.size();
    c.world.ensure_forces();
  }

  bool finish(StageContext& c, std::string why) {
    ended_by_ = std::move(why);
    if (spec_.height) {
      struck_off_ = strike_off(c, *spec_.height);
      ended_by_ += ", struck off at the fill height";
    }
    return true;
  }

  io::FillStage spec_;
  std::vector<powder::ParticleSpec> pending_; // not yet poured, in pouring order
  std::size_t total_ = 0, inserted_ = 0, struck_off_ = 0;
  double next_check_ = 0.0, ratio_ = 0.0, layer_top_ = 0.0, layer_bottom_ = 0.0;
  std::string ended_by_;
};

// settle: gravity only, until E_kin / E_pot stays below the threshold (checked every
// check_interval, and only once the bed has started moving or has had the time to: a cloud at
// rest at t = 0 is not settled).
class Settle final : public Stage {
public:
  explicit Settle(const io::SettleStage& s) : spec_(s) {}
  void begin(StageContext& c) override { next_check_ = c.world.time() + spec_.check_interval; }
  bool done(StageContext& c) override {
    if (elapsed(c) >= spec_.max_duration) {
      ended_by_ = "max_duration";
      c.warnings.push_back(
          fmt::format("settle stage hit max_duration = {:g} s before E_kin/E_pot fell "
                      "below {:g} (last ratio {:.3g})",
                      spec_.max_duration, spec_.kinetic_to_potential, ratio_));
      return true;
    }
    if (c.world.time() < next_check_) return false;
    next_check_ += spec_.check_interval;
    const double pe = analysis::potential_energy(c.world, c.world.walls[c.die.lower].point.z);
    ratio_ = pe > 0 ? c.world.kinetic_energy() / pe : 0.0;
    // A bed that has not moved by the time a free particle falls one diameter rests on its
    // supports already (a ballistic fill): it is settled once it is quiet.
    const double g = norm(c.world.settings().gravity);
    if (ratio_ > spec_.kinetic_to_potential ||
        (g > 0 && elapsed(c) >= std::sqrt(2.0 * io::largest_diameter(c.model) / g)))
      armed_ = true;
    if (armed_ && ratio_ < spec_.kinetic_to_potential) {
      ended_by_ = fmt::format("E_kin/E_pot = {:.3g} < {:g}", ratio_, spec_.kinetic_to_potential);
      return true;
    }
    return false;
  }
  double progress(const StageContext& c) const override {
    // Progress on a log scale from the peak ratio down to the threshold, or by time.
    const double by_time = elapsed(c) / spec_.max_duration;
    if (!armed_ || ratio_ <= 0) return by_time;
    peak_ = std::max(peak_, ratio_);
    const double span = std::log(peak_ / spec_.kinetic_to_potential);
    const double by_ratio =
        span > 0 ? 1.0 - std::log(ratio_ / spec_.kinetic_to_potential) / span : 0.0;
    return std::max(by_time, by_ratio);
  }
  std::string ended_by() const override { return ended_by_; }
  void save(BinaryWriter& out) const override {
    out.put(next_check_), out.put(ratio_), out.put(peak_), out.put(armed_);
    out.put_string(ended_by_);
  }
  void load(BinaryReader& in) override {
    in.get(next_check_), in.get(ratio_), in.get(peak_), in.get(armed_);
    ended_by_ = in.get_string();
  }

private:
  io::SettleStage spec_;
  double next_check_ = 0.0, ratio_ = 0.0;
  mutable double peak_ = 0.0;
  bool armed_ = false;
  std::string ended_by_;
};

// press: single action (the upper punch moves down, the lower one is the die's floor), the lower
// punch alone moving up, or double action (both move towards each other, each at the speed or
// along the profile), until a target position (upper punch), force or mean pressure, or the end of
// the profile. The force is that of the moving punch, or the mean of both in double action.
class Press final : public Stage {
public:
  explicit Press(const io::PressStage& s) : spec_(s) {}
  void begin(StageContext& c) override {
    engine::Wall& punch = upper(c);
    // Start the punch just above the bed instead of simulating its approach through empty space.
    const double start = analysis::bed_top(c.world.particles) + spec_.start_gap;
    if (punch.point.z > start) punch.point.z = start;
    start_z_ = punch.point.z;
    if (moves_upper()) drive(punch, -1.0, c.world.time());
    if (moves_lower()) drive(lower(c), 1.0, c.world.time());
  }
  bool done(StageContext& c) override {
    const engine::Wall& punch = upper(c);
    const double force = moving_force(c);
    const double pressure = force / c.die.punch_area();
    last_force_ = force;
    last_z_ = punch.point.z;
    if (punch.point.z <= c.world.walls[c.die.lower].point.z)
      throw RunError(
          fmt::format("press: the punches met at t = {:.6g} s without reaching the target: the "
                      "target is unreachable for this powder",
                      c.world.time()));
    if (spec_.target_position && punch.point.z <= *spec_.target_position)
      return finish(c, "target position reached");
    // A servo approach ends within 0.5 % of its target (it only approaches it asymptotically).
    const double reach = spec_.servo_response_time ? 0.995 : 1.0;
    if (spec_.target_force && force >= reach * *spec_.target_force)
      return finish(c, "target force reached");
    if (spec_.target_pressure && pressure >= reach * *spec_.target_pressure)
      return finish(c, "target pressure reached");
    if (spec_.servo_response_time) {
      const double target =
          spec_.target_force ? *spec_.target_force : *spec_.target_pressure * c.die.punch_area();
      servo_punch(upper(c), target, *spec_.velocity, *spec_.servo_response_time, c.world.time());
    }
    if (elapsed(c) >= spec_.max_duration) {
      const bool has_target = spec_.target_position || spec_.target_force || spec_.target_pressure;
      if (has_target)
        c.warnings.push_back(fmt::format("press stage hit max_duration = {:g} s before its target "
                                         "(punch force {:.4g} N)",
                                         spec_.max_duration, force));
      return finish(c, has_target ? "max_duration" : "end of profile");
    }
    return false;
  }
  double progress(const StageContext& c) const override {
    double p = elapsed(c) / spec_.max_duration;
    if (spec_.target_force) p = std::max(p, last_force_ / *spec_.target_force);
    if (spec_.target_pressure)
      p = std::max(p, last_force_ / c.die.punch_area() / *spec_.target_pressure);
    if (spec_.target_position && start_z_ > *spec_.target_position)
      p = std::max(p, (start_z_ - last_z_) / (start_z_ - *spec_.target_position));
    return p;
  }
  std::string ended_by() const override { return ended_by_; }
  void save(BinaryWriter& out) const override {
    out.put(start_z_), out.put(last_force_), out.put(last_z_);
    out.put_string(ended_by_);
  }
  void load(BinaryReader& in) override {
    in.get(start_z_), in.get(last_force_), in.get(last_z_);
    ended_by_ = in.get_string();
  }

private:
  bool moves_upper() const { return spec_.punch != "lower"; }
  bool moves_lower() const { return spec_.punch != "upper"; }
  // Into the powder: sign -1 for the upper punch (down), +1 for the lower one (up).
  void drive(engine::Wall& punch, double sign, double t) const {
    engine::WallMotion motion;
    if (spec_.velocity) {
      motion.kind = engine::WallMotion::Kind::velocity;
      motion.velocity = sign * *spec_.velocity;
    } else {
      motion.kind = engine::WallMotion::Kind::table;
      std::vector<double> into;
      for (const double y : spec_.profile_table.y()) into.push_back(sign * y);
      motion.table = Table1D(spec_.profile_table.x(), std::move(into));
    }
    punch.set_motion(std::move(motion), t);
    punch.move_to(t);
  }
  double moving_force(const StageContext& c) const {
    const double up = c.world.walls[c.die.upper].force.z,
                 down = -c.world.walls[c.die.lower].force.z;
    return spec_.punch == "upper" ? up : spec_.punch == "lower" ? down : 0.5 * (up + down);
  }
  bool finish(StageContext& c, std::string why) {
    ended_by_ = std::move(why);
    hold_wall_here(upper(c), c.world.time());
    hold_wall_here(lower(c), c.world.time());
    return true;
  }
  io::PressStage spec_;
  double start_z_ = 0.0, last_force_ = 0.0, last_z_ = 0.0;
  std::string ended_by_;
};

// hold: for a duration, the punch stays where it is (position control) or a servo keeps the punch
// pressure (pressure control).
class Hold final : public Stage {
public:
  explicit Hold(const io::HoldStage& s) : spec_(s) {}
  void begin(StageContext& c) override {
    hold_wall_here(upper(c), c.world.time());
    area_ = c.die.punch_area();
    target_force_ = spec_.pressure ? *spec_.pressure * area_ : upper(c).force.z;
  }
  bool done(StageContext& c) override {
    if (spec_.pressure_control) {
      // The deviation from the target, once the servo has had three response times to settle.
      if (elapsed(c) >= 3.0 * spec_.response_time && target_force_ > 0.0)
        worst_ = std::max(worst_, std::abs(upper(c).force.z / target_force_ - 1.0));
      servo_punch(upper(c), target_force_, spec_.max_speed, spec_.response_time, c.world.time());
    }
    if (elapsed(c) < spec_.duration) return false;
    hold_wall_here(upper(c), c.world.time());
    return true;
  }
  double progress(const StageContext& c) const override { return elapsed(c) / spec_.duration; }
  std::string ended_by() const override {
    if (!spec_.pressure_control) return "duration";
    return fmt::format("duration; pressure {:.6g} Pa held within {:.3g} %", target_force_ / area_,
                       100.0 * worst_);
  }
  void save(BinaryWriter& out) const override {
    out.put(target_force_), out.put(worst_), out.put(area_);
  }
  void load(BinaryReader& in) override { in.get(target_force_), in.get(worst_), in.get(area_); }

private:
  io::HoldStage spec_;
  double target_force_ = 0.0, worst_ = 0.0, area_ = 1.0;
};

// release: the punch withdraws at a speed until it has touched no particle for unloaded_time.
class Release final : public Stage {
public:
  explicit Release(const io::ReleaseStage& s) : spec_(s) {}
  void begin(StageContext& c) override {
    engine::WallMotion motion;
    motion.kind = engine::WallMotion::Kind::velocity;
    motion.velocity = spec_.velocity;
    start_force_ = std::max(upper(c).force.z, 0.0);
    upper(c).set_motion(std::move(motion), c.world.time());
    free_since_ = -1.0;
  }
  bool done(StageContext& c) override {
    const double t = c.world.time();
    if (upper(c).contacts == 0) {
      if (free_since_ < 0) free_since_ = t;
      if (t - free_since_ >= spec_.unloaded_time) return finish(c, "punch unloaded");
    } else {
      free_since_ = -1.0;
    }
    if (elapsed(c) >= spec_.max_duration) {
      c.warnings.push_back(
          fmt::format("release stage hit max_duration = {:g} s with the punch still "
                      "touching the compact",
                      spec_.max_duration));
      return finish(c, "max_duration");
    }
    return false;
  }
  // Mostly the unloading of the punch (force falling from its value at the start), then the
  // unloaded_time with no contact.
  double progress(const StageContext& c) const override {
    if (free_since_ < 0) {
      const double unloaded =
          start_force_ > 0 ? 1.0 - std::max(upper_force(c), 0.0) / start_force_ : 0.0;
      return 0.9 * std::clamp(unloaded, 0.0, 1.0);
    }
    return 0.9 + 0.1 * (c.world.time() - free_since_) / spec_.unloaded_time;
  }
  std::string ended_by() const override { return ended_by_; }
  void save(BinaryWriter& out) const override {
    out.put(free_since_), out.put(start_force_);
    out.put_string(ended_by_);
  }
  void load(BinaryReader& in) override {
    in.get(free_since_), in.get(start_force_);
    ended_by_ = in.get_string();
  }

private:
  bool finish(StageContext& c, std::string why) {
    ended_by_ = std::move(why);
    hold_wall_here(upper(c), c.world.time());
    return true;
  }
  static double upper_force(const StageContext& c) { return c.world.walls[c.die.upper].force.z; }
  io::ReleaseStage spec_;
  double free_since_ = -1.0, start_force_ = 0.0;
  std::string ended_by_;
};

// eject: the lower punch rises at a constant speed until its face is level with the die's rim, the
// upper punch withdrawing ahead of the compact. The force the lower punch needs is the ejection
// force: die-wall friction on the compact's residual radial stress, plus its weight. The punch
// comes to rest at the rim with a bounded deceleration (speed sqrt(2 a s) at a distance s from
// the rim): a punch stopping dead would throw the compact up off its face, which only gravity (or
// its deceleration being below g) keeps it on.
class Eject final : public Stage {
public:
  explicit Eject(const io::EjectStage& s) : spec_(s) {}
  void begin(StageContext& c) override {
    if (upper(c).contacts > 0)
      throw RunError("eject: the upper punch still touches the compact; release it first");
    start_z_ = lower(c).point.z;
    height_ = std::max(analysis::bed_top(c.world.particles) - start_z_, 0.0);
    lower(c).set_motion(moving_at(spec_.velocity), c.world.time());
    upper(c).set_motion(moving_at(spec_.upper_velocity), c.world.time());
  }
  bool done(StageContext& c) override {
    peak_ = std::max(peak_, -lower(c).force.z);
    const double remaining = c.die.top - lower(c).point.z;
    if (remaining > 1e-4 * c.die.radius) {
      const double speed =
          std::min(spec_.velocity, std::sqrt(2.0 * spec_.stop_deceleration * remaining));
      lower(c).set_motion(moving_at(speed), c.world.time());
      return false;
    }
    // Out: the compact now rests on the punch face level with the rim, which acts as the table
    // of the tests that follow (an unbounded plane, so that a compact wider than the die after
    // its radial spring-back is still carried).
    hold_wall_here(lower(c), c.world.time());
    hold_wall_here(upper(c), c.world.time());
    lower(c).disc_radius = 0.0;
    return true;
  }
  double progress(const StageContext& c) const override {
    const double travel = c.die.top - start_z_;
    return travel > 0 ? (c.world.walls[c.die.lower].point.z - start_z_) / travel : 1.0;
  }
  std::string ended_by() const override {
    return "lower punch level with the die top (within 1e-4 of the die radius)";
  }
  std::vector<StageResult> results(const StageContext& c) const override {
    // The ejection stress: the peak force over the compact's lateral area in the die.
    const double lateral = 2.0 * M_PI * c.die.radius * height_;
    // Particles still reaching more than 1 % of their diameter below the rim.
    const auto& p = c.world.particles;
    std::size_t inside = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      inside += p.x[i].z - p.radius[i] < c.die.top - 0.02 * p.radius[i];
    return {{"peak_ejection_force_N", peak_},
            {"peak_ejection_stress_Pa", lateral > 0 ? peak_ / lateral : 0.0},
            {"particles_in_die", static_cast<double>(inside)}};
  }
  void save(BinaryWriter& out) const override {
    out.put(start_z_), out.put(height_), out.put(peak_);
  }
  void load(BinaryReader& in) override { in.get(start_z_), in.get(height_), in.get(peak_); }

private:
  io::EjectStage spec_;
  double start_z_ = 0.0, height_ = 0.0, peak_ = 0.0;
};

// relax: the ejected compact rests free on the punch face for a duration, springing back.
class Relax final : public Stage {
public:
  explicit Relax(const io::RelaxStage& s) : spec_(s) {}
  void begin(StageContext& c) override {
    hold_wall_here(lower(c), c.world.time());
    hold_wall_here(upper(c), c.world.time());
  }
  bool done(StageContext& c) override { return elapsed(c) >= spec_.duration; }
  double progress(const StageContext& c) const override { return elapsed(c) / spec_.duration; }
  std::string ended_by() const override { return "duration"; }
  // Elastic recovery after ejection: axial from the smallest punch gap under load; radial as the
  // growth of the compact's width (analysis::compact_radius) from the end of the last press or
  // hold, and the diameter that makes of the die's.
  std::vector<StageResult> results(const StageContext& c) const override {
    const double height = analysis::bed_top(c.world.particles) - c.world.walls[c.die.lower].point.z;
    std::vector<StageResult> out{{"compact_height_m", height}};
    if (std::isfinite(c.min_bed_height))
      out.push_back({"axial_elastic_recovery", height / c.min_bed_height - 1.0});
    if (c.loaded_compact_radius > 0) {
      const double radial =
          analysis::compact_radius(c.world.particles) / c.loaded_compact_radius - 1.0;
      out.push_back({"radial_elastic_recovery", radial});
      out.push_back({"compact_diameter_m", 2.0 * c.die.radius * (1.0 + radial)});
    }
    return out;
  }

private:
  io::RelaxStage spec_;
};

// The tests that load a compact until it fails (diametral, unconfined, tensile): each feeds its
// force and the travel of its platens or punch to one FailureDetector, ends at a failure, and
// gives up with a warning once the travel reaches max_strain of the specimen's size.
class StrengthTest : public Stage {
public:
  double progress(const StageContext&) const override { return travel_ / (max_strain_ * size_); }
  std::string ended_by() const override { return ended_by_; }
  void save(BinaryWriter& out) const override {
    save_own(out);
    out.put(size_), out.put(travel_);
    detector_.save(out);
    out.put_string(ended_by_);
  }
  void load(BinaryReader& in) override {
    load_own(in);
    in.get(size_), in.get(travel_);
    detector_ = make_detector();
    detector_.load(in);
    ended_by_ = in.get_string();
  }

protected:
  // what: the test and its force in words ("diametral test", "the platens closed", "force").
  struct Words {
    const char* test;
    const char* travelled;
    const char* force;
  };
  StrengthTest(double end_fraction, double max_strain, double smoothing, double arming, Words words,
               FailureDetector::Arming arming_mode = FailureDetector::Arming::first_contact)
      : end_fraction_(end_fraction), max_strain_(max_strain), smoothing_(smoothing),
        arming_(arming), arming_mode_(arming_mode), words_(words) {}

  // The specimen's size (its diameter or height), once known in begin().
  void start(double size) {
    size_ = size;
    detector_ = make_detector();
  }
  // One step of the test: true when it has ended.
  bool advance(StageContext& c, double force, double travel, bool loaded) {
    const bool failed = detector_.update(force, travel, loaded, travel - travel_);
    travel_ = travel;
    if (failed)
      return finish(
          c, fmt::format("failure: {} fell to {:g} of its peak", words_.force, end_fraction_));
    if (travel >= max_strain_ * size_) {
      if (!(detector_.peak() > 0.0)) // not a strength: the specimen never took the load
        c.warnings.push_back(fmt::format(
            "{}: {} {:g} of the {} and the {} never rose above zero: the strength reported, 0, "
            "is not a measurement{}",
            words_.test, words_.travelled, max_strain_, size_word(), words_.force,
            never_loaded_hint()));
      else
        c.warnings.push_back(fmt::format(
            "{}: {} {:g} of the {} without a failure (the {} did not fall to {:g} of its peak); "
            "the strength reported is the highest {}",
            words_.test, words_.travelled, max_strain_, size_word(), words_.force, end_fraction_,
            words_.force));
      return finish(c, "max_strain");
    }
    return false;
  }
  const FailureDetector& detector() const { return detector_; }
  double size() const { return size_; }

  virtual void stop(StageContext& c) = 0; // the loading walls come to rest
  virtual const char* size_word() const = 0;
  // What to try when the specimen never took the load within max_strain (", ..." or "").
  virtual const char* never_loaded_hint() const { return ""; }
  virtual void save_own(BinaryWriter&) const {}
  virtual void load_own(BinaryReader&) {}

private:
  FailureDetector make_detector() const {
    return FailureDetector(smoothing_ * size_, arming_ * size_, end_fraction_, arming_mode_);
  }
  bool finish(StageContext& c, std::string why) {
    ended_by_ = std::move(why);
    stop(c);
    return true;
  }

  double end_fraction_, max_strain_, smoothing_, arming_;
  FailureDetector::Arming arming_mode_;
  Words words_;
  double size_ = 0.0, travel_ = 0.0;
  FailureDetector detector_;
  std::string ended_by_;
};

// diametral: the Brazilian test of the ejected compact, lying on its flat face. Two platens
// (planes normal to x) start just clear of it and close at a constant speed each; the force is the
// mean of the two platens'. Failure (FailureDetector): the force, smoothed over a closure of
// 0.04 % of D, has fallen to end_fraction of its peak, once the platens closed 1 % of D past
// first contact. Tensile strength sigma_t = 2 F_peak / (pi D t).
class Diametral final : public StrengthTest {
public:
  explicit Diametral(const io::DiametralStage& s)
      : StrengthTest(s.end_fraction, s.max_strain, 4e-4, 0.01,
                     {"diametral test", "the platens closed", "force"}),
        spec_(s) {}
  void begin(StageContext& c) override {
    const auto& p = c.world.particles;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (std::size_t i = 0; i < p.size(); ++i) {
      lo = std::min(lo, p.x[i].x - p.radius[i]);
      hi = std::max(hi, p.x[i].x + p.radius[i]);
    }
    thickness_ = analysis::bed_top(p) - lower(c).point.z;
    const double gap = 0.01 * (hi - lo);
    const double at[2] = {lo - gap, hi + gap};
    for (int side = 0; side < 2; ++side) {
      engine::Wall& w = platen(c, side);
      w.point.x = at[side];
      w.active = true;
      w.set_motion(moving_at(side == 0 ? spec_.velocity : -spec_.velocity), c.world.time());
    }
    hold_wall_here(lower(c), c.world.time());
    hold_wall_here(upper(c), c.world.time());
    start_gap_ = at[1] - at[0];
    start(hi - lo);
  }
  bool done(StageContext& c) override {
    const double force = 0.5 * (platen(c, 1).force.x - platen(c, 0).force.x); // both push outwards
    const double closed = start_gap_ - (platen(c, 1).point.x - platen(c, 0).point.x);
    const bool touching = platen(c, 0).contacts > 0 || platen(c, 1).contacts > 0;
    return advance(c, force, closed, touching);
  }
  std::vector<StageResult> results(const StageContext&) const override {
    const double peak = detector().peak(), diameter = size();
    return {{"peak_force_N", peak},
            {"tensile_strength_Pa", 2.0 * peak / (M_PI * diameter * thickness_)},
            {"diameter_m", diameter},
            {"thickness_m", thickness_},
            {"strain_at_peak", detector().closure_to_peak() / diameter}};
  }

private:
  static engine::Wall& platen(StageContext& c, int side) {
    return c.world.walls[c.die.platens[side]];
  }
  void stop(StageContext& c) override {
    for (int side = 0; side < 2; ++side) hold_wall_here(platen(c, side), c.world.time());
  }
  const char* size_word() const override { return "diameter"; }
  void save_own(BinaryWriter& out) const override { out.put(thickness_), out.put(start_gap_); }
  void load_own(BinaryReader& in) override { in.get(thickness_), in.get(start_gap_); }

  io::DiametralStage spec_;
  double thickness_ = 0.0, start_gap_ = 0.0;
};

// unconfined: the uniaxial unconfined compression of a consolidated column (seed 003's flow
// function): the die wall is taken away, and the upper punch, started just above the column,
// presses it at a constant speed until it fails. Failure (FailureDetector): the punch force,
// smoothed over a closure of 0.5 % of the column's height H, has fallen to end_fraction of its
// peak, once the punch closed 3 % of H past first contact. Unconfined yield strength
// sigma_c = F_peak / (pi R^2), against the consolidation stress sigma_1, the highest punch
// pressure before the test.
class Unconfined final : public StrengthTest {
public:
  explicit Unconfined(const io::UnconfinedStage& s)
      : StrengthTest(s.end_fraction, s.max_strain, 5e-3, 0.03,
                     {"unconfined compression", "the punch closed", "force"}),
        spec_(s) {}
  void begin(StageContext& c) override {
    c.world.walls[c.die.die].active = false;
    lower(c).disc_radius = 0.0; // the column may bulge beyond the die's radius
    const double height = analysis::bed_top(c.world.particles) - lower(c).point.z;
    engine::Wall& punch = upper(c);
    const double start_at = analysis::bed_top(c.world.particles) + 0.01 * height;
    if (punch.point.z > start_at) punch.point.z = start_at;
    start_z_ = punch.point.z;
    punch.disc_radius = 0.0; // a platen wider than the bulging column
    punch.set_motion(moving_at(-spec_.velocity), c.world.time());
    hold_wall_here(lower(c), c.world.time());
    consolidation_ = c.peak_pressure;
    density_ = analysis::solid_volume(c.world.particles) / (c.die.punch_area() * height);
    start(height);
  }
  bool done(StageContext& c) override {
    const engine::Wall& punch = upper(c);
    return advance(c, punch.force.z, start_z_ - punch.point.z, punch.contacts > 0);
  }
  std::vector<StageResult> results(const StageContext& c) const override {
    const double strength = detector().peak() / c.die.punch_area();
    return {{"peak_force_N", detector().peak()},
            {"unconfined_yield_strength_Pa", strength},
            {"consolidation_stress_Pa", consolidation_},
            {"flowability_ffc", strength > 0 ? consolidation_ / strength : 0.0},
            {"column_height_m", size()},
            {"column_relative_density", density_},
            {"strain_at_peak", detector().closure_to_peak() / size()}};
  }

private:
  void stop(StageContext& c) override { hold_wall_here(upper(c), c.world.time()); }
  const char* size_word() const override { return "column's height"; }
  void save_own(BinaryWriter& out) const override {
    out.put(start_z_), out.put(consolidation_), out.put(density_);
  }
  void load_own(BinaryReader& in) override {
    in.get(start_z_), in.get(consolidation_), in.get(density_);
  }

  io::UnconfinedStage spec_;
  double start_z_ = 0.0, consolidation_ = 0.0, density_ = 0.0;
};

// tensile: the axial tensile test of the compact in the die (seed 001). The particles touching
// a punch at the start, or within glue_depth of its face (a glue layer that also wets the face's
// particles the sprung-back compact no longer presses), are glued to it (they move with it,
// without spin, and no longer meet its face, engine::World::attach); the faces still hold back
// every other particle (a particle between the glued ones fell through a face taken away in two
// fills of eight); the upper punch then rises at a constant speed. The pull is the force of the bed
// on the upper glued layer, -F_z (the compact, still compressed at the start, first unloads, then
// pulls). Failure (FailureDetector): the pull, smoothed over an opening of 0.02 % of the height H,
// has fallen to end_fraction of its peak, looked for once the smoothed pull has stayed positive
// over an opening of 1 % of H (a blip of pull as the glue takes hold armed it at the start
// before, and the first dip of the pull after the springback passed for the failure: 23-37 Pa
// where the compacts hold 59-173 Pa, and 0.27 Pa in one fill). Tensile strength F_peak / (pi R^2).
class Tensile final : public StrengthTest {
public:
  explicit Tensile(const io::TensileStage& s)
      : StrengthTest(s.end_fraction, s.max_strain, 2e-4, 0.01,
                     {"tensile test", "the punches opened", "pull"},
                     FailureDetector::Arming::positive_force),
        spec_(s) {}
  void begin(StageContext& c) override {
    const double height = upper(c).point.z - lower(c).point.z;
    for (const std::size_t w : {c.die.upper, c.die.lower}) {
      std::vector<std::size_t> glued;
      const auto& p = c.world.particles;
      for (std::size_t i = 0; i < p.size(); ++i)
        if (engine::wall_gap(c.world.walls[w], p.x[i], p.radius[i]).touching ||
            (spec_.glue_depth > 0.0 &&
             engine::within_reach(c.world.walls[w], p.x[i], p.radius[i], spec_.glue_depth)))
          glued.push_back(i);
      if (glued.empty())
        throw RunError(fmt::format("tensile: no particle touches the {} at t = {:.6g} s (or lies "
                                   "within glue_depth = {:g} m of it): nothing to glue to it",
                                   c.world.walls[w].name, c.world.time(), spec_.glue_depth));
      c.world.attach(glued, w);
      glued_[w == c.die.upper ? 0 : 1] = glued.size();
    }
    hold_wall_here(lower(c), c.world.time());
    upper(c).set_motion(moving_at(spec_.velocity), c.world.time());
    start_z_ = upper(c).point.z;
    start(height);
  }
  bool done(StageContext& c) override {
    const double pull = -c.world.attached_force(c.die.upper).z;
    return advance(c, pull, upper(c).point.z - start_z_, pull > 0.0);
  }
  std::vector<StageResult> results(const StageContext& c) const override {
    return {{"peak_tensile_force_N", detector().peak()},
            {"tensile_strength_Pa", detector().peak() / c.die.punch_area()},
            {"compact_height_m", size()},
            {"strain_at_peak", detector().closure_to_peak() / size()},
            {"glued_to_upper_punch", static_cast<double>(glued_[0])},
            {"glued_to_lower_punch", static_cast<double>(glued_[1])}};
  }

private:
  void stop(StageContext& c) override { hold_wall_here(upper(c), c.world.time()); }
  const char* size_word() const override { return "height"; }
  const char* never_loaded_hint() const override {
    return " (a compact pulled straight from the press springs back first: raise max_strain, or "
           "release and re-press it before the test, as seed 001 does)";
  }
  void save_own(BinaryWriter& out) const override {
    out.put(start_z_);
    out.put<std::uint64_t>(glued_[0]), out.put<std::uint64_t>(glued_[1]);
  }
  void load_own(BinaryReader& in) override {
    in.get(start_z_);
    glued_[0] = in.get<std::uint64_t>(), glued_[1] = in.get<std::uint64_t>();
  }

  io::TensileStage spec_;
  double start_z_ = 0.0;
  std::size_t glued_[2] = {0, 0};
};

} // namespace

std::unique_ptr<Stage> make_stage(const io::Stage& spec) {
  return std::visit(
      [](const auto& s) -> std::unique_ptr<Stage> {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, io::FillStage>) {
          if (s.method == io::FillStage::Method::pour) return std::make_unique<Pour>(s);
          return std::make_unique<Fill>(s);
        }
        if constexpr (std::is_same_v<T, io::SettleStage>) return std::make_unique<Settle>(s);
        if constexpr (std::is_same_v<T, io::PressStage>) return std::make_unique<Press>(s);
        if constexpr (std::is_same_v<T, io::HoldStage>) return std::make_unique<Hold>(s);
        if constexpr (std::is_same_v<T, io::ReleaseStage>) return std::make_unique<Release>(s);
        if constexpr (std::is_same_v<T, io::EjectStage>) return std::make_unique<Eject>(s);
        if constexpr (std::is_same_v<T, io::RelaxStage>) return std::make_unique<Relax>(s);
        if constexpr (std::is_same_v<T, io::DiametralStage>) return std::make_unique<Diametral>(s);
        if constexpr (std::is_same_v<T, io::UnconfinedStage>)
          return std::make_unique<Unconfined>(s);
        if constexpr (std::is_same_v<T, io::TensileStage>) return std::make_unique<Tensile>(s);
      },
      spec.spec);
}

} // namespace tamp::process
