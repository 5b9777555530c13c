#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fmt/format.h>
#include <limits>

#include "core/diagnostics.hpp"
#include "io/case_file.hpp"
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

// fill: random sequential insertion into the die, from the lower punch up to the height at which
// the powder occupies `packing_fraction` of the region. Instantaneous: no time steps.
class Fill final : public Stage {
public:
  explicit Fill(const io::FillStage& s) : spec_(s) {}
  void begin(StageContext& c) override {
    const io::Model& m = c.model;
    const double r = 0.5 * io::largest_diameter(m);
    const double inner = m.die.radius - r;
    const double solid = powder::total_volume(m.powder.classes);
    powder::CylinderRegion region;
    region.radius = m.die.radius;
    region.z_low = c.world.walls[c.die.lower].point.z;
    region.z_high =
        region.z_low + solid / (spec_.packing_fraction * M_PI * inner * inner) + 2.0 * r;
    const std::vector<powder::ParticleSpec> particles = powder::particle_list(m.powder.classes);
    std::vector<double> diameters;
    for (const auto& q : particles) diameters.push_back(q.diameter);
    const auto x =
        powder::insert_random_sequential(region, diameters, 0.02 * diameters.back(), c.rng);
    for (std::size_t k = 0; k < x.size(); ++k)
      c.world.add_particle(static_cast<std::int64_t>(k + 1), x[k], 0.5 * diameters[k],
                           particles[k].density, particles[k].material);
  }
  bool done(StageContext&) override { return true; }
  double progress(const StageContext&) const override { return 1.0; }
  std::string ended_by() const override { return "all particles inserted"; }

private:
  io::FillStage spec_;
};

// settle: gravity only, until E_kin / E_pot stays below the threshold (checked every
// check_interval, and only once the bed has started moving: a bed at rest at t = 0 is not settled).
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
    if (ratio_ > spec_.kinetic_to_potential) armed_ = true;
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

// diametral: the Brazilian test of the ejected compact, lying on its flat face. Two platens
// (planes normal to x) start just clear of it and close at a constant speed each; the force is the
// mean of the two platens'. Failure (FailureDetector): the force, smoothed over a closure of
// 0.04 % of D, has fallen to end_fraction of its peak, once the platens closed 1 % of D past
// first contact. Tensile strength sigma_t = 2 F_peak / (pi D t).
class Diametral final : public Stage {
public:
  explicit Diametral(const io::DiametralStage& s) : spec_(s) {}
  void begin(StageContext& c) override {
    const auto& p = c.world.particles;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (std::size_t i = 0; i < p.size(); ++i) {
      lo = std::min(lo, p.x[i].x - p.radius[i]);
      hi = std::max(hi, p.x[i].x + p.radius[i]);
    }
    diameter_ = hi - lo;
    thickness_ = analysis::bed_top(p) - lower(c).point.z;
    const double gap = 0.01 * diameter_;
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
    detector_ = FailureDetector(4e-4 * diameter_, 0.01 * diameter_, spec_.end_fraction);
  }
  bool done(StageContext& c) override {
    const double force = 0.5 * (platen(c, 1).force.x - platen(c, 0).force.x); // both push outwards
    const double closed = start_gap_ - (platen(c, 1).point.x - platen(c, 0).point.x);
    const bool touching = platen(c, 0).contacts > 0 || platen(c, 1).contacts > 0;
    const bool failed = detector_.update(force, closed, touching, closed - closed_);
    closed_ = closed;
    if (failed)
      return finish(c, fmt::format("failure: force fell to {:g} of its peak", spec_.end_fraction));
    if (closed >= spec_.max_strain * diameter_) {
      c.warnings.push_back(fmt::format(
          "diametral test: the platens closed {:g} of the diameter without a failure (the force "
          "did not fall to {:g} of its peak); the strength reported is the highest force",
          spec_.max_strain, spec_.end_fraction));
      return finish(c, "max_strain");
    }
    return false;
  }
  double progress(const StageContext&) const override {
    return closed_ / (spec_.max_strain * diameter_);
  }
  std::string ended_by() const override { return ended_by_; }
  std::vector<StageResult> results(const StageContext&) const override {
    const double peak = detector_.peak();
    return {{"peak_force_N", peak},
            {"tensile_strength_Pa", 2.0 * peak / (M_PI * diameter_ * thickness_)},
            {"diameter_m", diameter_},
            {"thickness_m", thickness_},
            {"strain_at_peak", detector_.closure_to_peak() / diameter_}};
  }
  void save(BinaryWriter& out) const override {
    out.put(diameter_), out.put(thickness_), out.put(start_gap_), out.put(closed_);
    detector_.save(out);
    out.put_string(ended_by_);
  }
  void load(BinaryReader& in) override {
    in.get(diameter_), in.get(thickness_), in.get(start_gap_), in.get(closed_);
    detector_ = FailureDetector(4e-4 * diameter_, 0.01 * diameter_, spec_.end_fraction);
    detector_.load(in);
    ended_by_ = in.get_string();
  }

private:
  static engine::Wall& platen(StageContext& c, int side) {
    return c.world.walls[c.die.platens[side]];
  }
  bool finish(StageContext& c, std::string why) {
    ended_by_ = std::move(why);
    for (int side = 0; side < 2; ++side) hold_wall_here(platen(c, side), c.world.time());
    return true;
  }
  io::DiametralStage spec_;
  double diameter_ = 0.0, thickness_ = 0.0, start_gap_ = 0.0, closed_ = 0.0;
  FailureDetector detector_;
  std::string ended_by_;
};

// unconfined: the uniaxial unconfined compression of a consolidated column (seed 003's flow
// function): the die wall is taken away, and the upper punch, started just above the column,
// presses it at a constant speed until it fails. Failure (FailureDetector): the punch force,
// smoothed over a closure of 0.02 % of the column's height H, has fallen to end_fraction of its
// peak, once the punch closed 1 % of H past first contact. Unconfined yield strength
// sigma_c = F_peak / (pi R^2), against the consolidation stress sigma_1, the highest punch
// pressure before the test.
class Unconfined final : public Stage {
public:
  explicit Unconfined(const io::UnconfinedStage& s) : spec_(s) {}
  void begin(StageContext& c) override {
    c.world.walls[c.die.die].active = false;
    lower(c).disc_radius = 0.0; // the column may bulge beyond the die's radius
    height_ = analysis::bed_top(c.world.particles) - lower(c).point.z;
    engine::Wall& punch = upper(c);
    const double start = analysis::bed_top(c.world.particles) + 0.01 * height_;
    if (punch.point.z > start) punch.point.z = start;
    start_z_ = punch.point.z;
    punch.disc_radius = 0.0; // a platen wider than the bulging column
    punch.set_motion(moving_at(-spec_.velocity), c.world.time());
    hold_wall_here(lower(c), c.world.time());
    consolidation_ = c.peak_pressure;
    density_ = analysis::solid_volume(c.world.particles) / (c.die.punch_area() * height_);
    detector_ = FailureDetector(5e-3 * height_, 0.03 * height_, spec_.end_fraction);
  }
  bool done(StageContext& c) override {
    const engine::Wall& punch = upper(c);
    const double closed = start_z_ - punch.point.z;
    const bool failed =
        detector_.update(punch.force.z, closed, punch.contacts > 0, closed - closed_);
    closed_ = closed;
    if (failed)
      return finish(c, fmt::format("failure: force fell to {:g} of its peak", spec_.end_fraction));
    if (closed >= spec_.max_strain * height_) {
      c.warnings.push_back(fmt::format(
          "unconfined compression: the punch closed {:g} of the column's height without a "
          "failure (the force did not fall to {:g} of its peak); the strength reported is the "
          "highest force",
          spec_.max_strain, spec_.end_fraction));
      return finish(c, "max_strain");
    }
    return false;
  }
  double progress(const StageContext&) const override {
    return closed_ / (spec_.max_strain * height_);
  }
  std::string ended_by() const override { return ended_by_; }
  std::vector<StageResult> results(const StageContext& c) const override {
    const double strength = detector_.peak() / c.die.punch_area();
    return {{"peak_force_N", detector_.peak()},
            {"unconfined_yield_strength_Pa", strength},
            {"consolidation_stress_Pa", consolidation_},
            {"flowability_ffc", strength > 0 ? consolidation_ / strength : 0.0},
            {"column_height_m", height_},
            {"column_relative_density", density_},
            {"strain_at_peak", detector_.closure_to_peak() / height_}};
  }
  void save(BinaryWriter& out) const override {
    out.put(height_), out.put(start_z_), out.put(closed_), out.put(consolidation_),
        out.put(density_);
    detector_.save(out);
    out.put_string(ended_by_);
  }
  void load(BinaryReader& in) override {
    in.get(height_), in.get(start_z_), in.get(closed_), in.get(consolidation_), in.get(density_);
    detector_ = FailureDetector(5e-3 * height_, 0.03 * height_, spec_.end_fraction);
    detector_.load(in);
    ended_by_ = in.get_string();
  }

private:
  bool finish(StageContext& c, std::string why) {
    ended_by_ = std::move(why);
    hold_wall_here(upper(c), c.world.time());
    return true;
  }
  io::UnconfinedStage spec_;
  double height_ = 0.0, start_z_ = 0.0, closed_ = 0.0, consolidation_ = 0.0, density_ = 0.0;
  FailureDetector detector_;
  std::string ended_by_;
};

// tensile: the axial tensile test of the compact in the die (seed 001). The particles touching
// a punch at the start are glued to it (they move with it, without spin) and both punches stop
// touching anything else; the upper punch then rises at a constant speed. The pull is the force
// of the bed on the upper glued layer, -F_z (the compact, still compressed at the start, first
// unloads, then pulls). Failure (FailureDetector): the pull, smoothed over an opening of
// 0.02 % of the height H, has fallen to end_fraction of its peak, looked for once the punch has
// opened 1 % of H past the first pull. Tensile strength F_peak / (pi R^2).
class Tensile final : public Stage {
public:
  explicit Tensile(const io::TensileStage& s) : spec_(s) {}
  void begin(StageContext& c) override {
    height_ = upper(c).point.z - lower(c).point.z;
    for (const std::size_t w : {c.die.upper, c.die.lower}) {
      std::vector<std::size_t> glued;
      const auto& p = c.world.particles;
      for (std::size_t i = 0; i < p.size(); ++i)
        if (engine::wall_gap(c.world.walls[w], p.x[i], p.radius[i]).touching) glued.push_back(i);
      if (glued.empty())
        throw RunError(fmt::format("tensile: no particle touches the {} at t = {:.6g} s: nothing "
                                   "to glue to it",
                                   c.world.walls[w].name, c.world.time()));
      c.world.attach(glued, w);
      c.world.walls[w].active = false;
      glued_[w == c.die.upper ? 0 : 1] = glued.size();
    }
    hold_wall_here(lower(c), c.world.time());
    upper(c).set_motion(moving_at(spec_.velocity), c.world.time());
    start_z_ = upper(c).point.z;
    detector_ = FailureDetector(2e-4 * height_, 0.01 * height_, spec_.end_fraction);
  }
  bool done(StageContext& c) override {
    const double pull = -c.world.attached_force(c.die.upper).z;
    const double opened = upper(c).point.z - start_z_;
    const bool failed = detector_.update(pull, opened, pull > 0.0, opened - opened_);
    opened_ = opened;
    if (failed)
      return finish(c, fmt::format("failure: pull fell to {:g} of its peak", spec_.end_fraction));
    if (opened >= spec_.max_strain * height_) {
      c.warnings.push_back(fmt::format(
          "tensile test: the punches opened {:g} of the height without a failure (the pull did "
          "not fall to {:g} of its peak); the strength reported is the highest pull",
          spec_.max_strain, spec_.end_fraction));
      return finish(c, "max_strain");
    }
    return false;
  }
  double progress(const StageContext&) const override {
    return opened_ / (spec_.max_strain * height_);
  }
  std::string ended_by() const override { return ended_by_; }
  std::vector<StageResult> results(const StageContext& c) const override {
    return {{"peak_tensile_force_N", detector_.peak()},
            {"tensile_strength_Pa", detector_.peak() / c.die.punch_area()},
            {"compact_height_m", height_},
            {"strain_at_peak", detector_.closure_to_peak() / height_},
            {"glued_to_upper_punch", static_cast<double>(glued_[0])},
            {"glued_to_lower_punch", static_cast<double>(glued_[1])}};
  }
  void save(BinaryWriter& out) const override {
    out.put(height_), out.put(start_z_), out.put(opened_);
    out.put<std::uint64_t>(glued_[0]), out.put<std::uint64_t>(glued_[1]);
    detector_.save(out);
    out.put_string(ended_by_);
  }
  void load(BinaryReader& in) override {
    in.get(height_), in.get(start_z_), in.get(opened_);
    glued_[0] = in.get<std::uint64_t>(), glued_[1] = in.get<std::uint64_t>();
    detector_ = FailureDetector(2e-4 * height_, 0.01 * height_, spec_.end_fraction);
    detector_.load(in);
    ended_by_ = in.get_string();
  }

private:
  bool finish(StageContext& c, std::string why) {
    ended_by_ = std::move(why);
    hold_wall_here(upper(c), c.world.time());
    return true;
  }
  io::TensileStage spec_;
  double height_ = 0.0, start_z_ = 0.0, opened_ = 0.0;
  std::size_t glued_[2] = {0, 0};
  FailureDetector detector_;
  std::string ended_by_;
};

} // namespace

std::unique_ptr<Stage> make_stage(const io::Stage& spec) {
  return std::visit(
      [](const auto& s) -> std::unique_ptr<Stage> {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, io::FillStage>) return std::make_unique<Fill>(s);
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
