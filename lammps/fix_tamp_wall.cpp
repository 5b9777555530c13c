#include "fix_tamp_wall.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "atom.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "pair_tamp.h"
#include "timer.h"
#include "update.h"

#include "contact/rolling/constant_torque.hpp"
#include "core/diagnostics.hpp"
#include "core/table1d.hpp"
#include "engine/contact_geometry.hpp"

using namespace LAMMPS_NS;
using namespace FixConst;
using tamp::Vec3;
namespace contact = tamp::contact;
namespace engine = tamp::engine;

namespace {

Vec3 vec(const double* a) {
  return {a[0], a[1], a[2]};
}

double number(Error* error, const char* text, const char* what) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(v))
    error->all(FLERR, std::string("fix tamp/wall: ") + what +
                          " must be a number in SI units, got '" + text + "'");
  return v;
}

} // namespace

FixTampWall::FixTampWall(LAMMPS* instance, int narg, char** arg) : Fix(instance, narg, arg) {
  const char* usage = "expected fix ID group tamp/wall MATERIAL plane Z0 up|down [velocity VZ] or "
                      "fix ID group tamp/wall MATERIAL cylinder RADIUS TOP";
  if (narg < 6) error->all(FLERR, std::string("Illegal fix tamp/wall command: ") + usage);
  material_name_ = arg[3];
  const std::string shape = arg[4];
  if (shape == "plane") {
    if (narg != 7 && narg != 9)
      error->all(FLERR, std::string("Illegal fix tamp/wall command: ") + usage);
    wall_.shape = engine::WallShape::plane;
    z0_ = number(error, arg[5], "Z0 [m]");
    const std::string side = arg[6];
    if (side != "up" && side != "down")
      error->all(FLERR, "fix tamp/wall plane: the side must be 'up' (atoms above the plane) or "
                        "'down' (atoms below it), got '" +
                            side + "'");
    wall_.inward = {0.0, 0.0, side == "up" ? 1.0 : -1.0};
    if (narg == 9) {
      if (std::strcmp(arg[7], "velocity") != 0)
        error->all(FLERR, std::string("Illegal fix tamp/wall command: ") + usage);
      vz_ = number(error, arg[8], "the velocity VZ [m/s]");
    }
    wall_.point = {0.0, 0.0, z0_};
  } else if (shape == "cylinder") {
    if (narg != 7) error->all(FLERR, std::string("Illegal fix tamp/wall command: ") + usage);
    wall_.shape = engine::WallShape::cylinder_inner;
    wall_.radius = number(error, arg[5], "RADIUS [m]");
    wall_.top = number(error, arg[6], "TOP [m]");
    if (!(wall_.radius > 0.0)) error->all(FLERR, "fix tamp/wall cylinder: RADIUS must be > 0 m");
  } else {
    error->all(FLERR, std::string("fix tamp/wall: unknown shape '") + shape + "': " + usage);
  }
  t0_ = now();
  engine::WallMotion motion;
  motion.kind = vz_ != 0.0 ? engine::WallMotion::Kind::velocity : engine::WallMotion::Kind::fixed;
  motion.velocity = vz_;
  wall_.set_motion(motion, t0_);

  vector_flag = 1;
  size_vector = 7;
  global_freq = 1;
  extvector = -1; // the position and the time free are not extensive
  extlist = new int[size_vector]{1, 1, 1, 1, 0, 0, 1};
  time_depend = 1;
  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  for (int i = 0; i < atom->nlocal; ++i) set_arrays(i);
}

FixTampWall::~FixTampWall() {
  atom->delete_callback(id, Atom::GROW);
  memory->destroy(history_);
  memory->destroy(touching_);
}

int FixTampWall::setmask() {
  return POST_FORCE | END_OF_STEP | POST_RUN;
}

void FixTampWall::init() {
  pair_ = dynamic_cast<PairTamp*>(force->pair_match("tamp", 1));
  if (!pair_) error->all(FLERR, "fix tamp/wall needs pair_style tamp (its case file has the laws)");
  material_ = pair_->material_index(material_name_);
  if (material_ < 0) {
    std::string known;
    for (const auto& n : pair_->material_names()) known += (known.empty() ? "" : ", ") + n;
    error->all(FLERR, "fix tamp/wall: no material '" + material_name_ +
                          "' in the case file of pair_style tamp (it has: " + known + ")");
  }
  for (int t = 1; t <= atom->ntypes; ++t)
    if (!pair_->model_with(t, material_))
      error->all(FLERR,
                 "fix tamp/wall: the case file has no [[contacts]] entry between atom type " +
                     std::to_string(t) + "'s material and '" + material_name_ + "'");
}

double FixTampWall::now() const {
  return update->atime + static_cast<double>(update->ntimestep - update->atimestep) * update->dt;
}

void FixTampWall::setup(int) {
  // The first setup pass commits, as tamp's engine does when a wall is added; the setup pass of a
  // later run re-evaluates the last step and must not advance any history again. With fix
  // tamp/carry, a later run goes on from the last step's forces, this wall's among them.
  if (!history_begun_ || modify->find_fix_by_style("^tamp/carry$") < 0) apply(!history_begun_);
  history_begun_ = true;
  before_step(); // before the run's first step, as tamp's stage looks before its first step
}

void FixTampWall::post_force(int) {
  apply(true);
}

void FixTampWall::apply(bool commit) {
  wall_.move_to(now());
  double** x = atom->x;
  double** v = atom->v;
  double** f = atom->f;
  double** omega = atom->omega;
  double** torque = atom->torque;
  const double* radius = atom->radius;
  const double* rmass = atom->rmass;
  const int* type = atom->type;
  const int* mask = atom->mask;
  const double dt = update->dt;
  const Vec3 v_wall = wall_.velocity();
  for (double& s : local_) s = 0.0;
  summed_ = false;
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(mask[i] & groupbit)) continue;
    double* history = history_[i];
    const contact::ContactModel& model = *pair_->model_with(type[i], material_);
    const engine::WallGap g = engine::wall_gap(wall_, vec(x[i]), radius[i]);
    const bool held = !g.touching && touching_[i] && model.acts_beyond_contact();
    auto open = [&] {
      touching_[i] = 0;
      for (int k = 0; k < kHistory; ++k) history[k] = 0.0;
    };
    if (!g.touching && !held) {
      if (commit) open();
      continue;
    }
    // The atom is body i, the wall body j (R and m infinite: R* = R_i, m* = m_i).
    const engine::SphereWall s =
        engine::sphere_wall(g, v_wall, radius[i], vec(v[i]), vec(omega[i]), rmass[i], dt);
    const Vec3& arm_i = s.arm_i;
    const PairTamp::Evaluated e = PairTamp::evaluate_in_history(model, history, s.kin, commit);
    if (held && !e.bonded) {
      if (commit) open();
      continue;
    }
    if (commit) touching_[i] = 1;
    const Vec3 f_wall = e.force.normal * g.normal + e.force.tangential;
    const double inertia = 0.4 * rmass[i] * radius[i] * radius[i];
    const Vec3 t =
        cross(arm_i, -f_wall) + contact::rolling_torque(model.rolling_friction, e.force.normal,
                                                        radius[i], vec(omega[i]), inertia, dt);
    f[i][0] -= f_wall.x, f[i][1] -= f_wall.y, f[i][2] -= f_wall.z;
    torque[i][0] += t.x, torque[i][1] += t.y, torque[i][2] += t.z;
    local_[0] += f_wall.x, local_[1] += f_wall.y, local_[2] += f_wall.z, local_[3] += 1.0;
    local_[4] += e.force.stiffness;
  }
}

void FixTampWall::sum() {
  if (summed_) return;
  MPI_Allreduce(local_, global_, kSums, MPI_DOUBLE, MPI_SUM, world);
  summed_ = true;
}

void FixTampWall::end_of_step() {
  before_step(); // of the next step
}

void FixTampWall::post_run() {
  if (stopped_) timer->reset_timeout();
  stopped_ = false;
}

bool FixTampWall::stop_now() {
  for (const Stop& s : stops_) {
    const double q = s.quantity == 0 ? global_[2] : compute_vector(s.quantity == 1 ? 4 : 5);
    if (s.at_least ? q >= s.value : q <= s.value) return true;
  }
  return false;
}

// What tamp's stage does before each step (Stage::done, src/process/stages.cpp): the clock of the
// time without contact, the conditions that end the stage, then the servo's speed for the step.
// A met condition ends the run before the step, through LAMMPS' timeout (as fix halt does).
void FixTampWall::before_step() {
  sum();
  const double t = now();
  if (global_[3] > 0.0)
    free_since_ = -1.0;
  else if (free_since_ < 0.0)
    free_since_ = t;
  if (rise_.on) {
    // tamp's Eject::done (src/process/stages.cpp): the speed for the step, or at the rim, held.
    const double remaining = (rise_.to - wall_.point.z) * wall_.inward.z;
    if (remaining > rise_.tolerance) {
      engine::WallMotion m;
      m.kind = engine::WallMotion::Kind::velocity;
      m.velocity =
          wall_.inward.z * std::min(rise_.speed, std::sqrt(2.0 * rise_.deceleration * remaining));
      wall_.set_motion(std::move(m), t);
    } else {
      rise_.on = false;
      wall_.set_motion(engine::WallMotion{}, t);
      stopped_ = true;
      timer->force_timeout();
      return;
    }
  }
  if (stop_now()) {
    stopped_ = true;
    timer->force_timeout();
    return;
  }
  if (!servo_.on) return;
  // tamp's servo_punch (src/process/stages.cpp) for either punch: `into` is along the inward
  // normal, the force into the atoms the push of the wall on them.
  const double into_force =
      -(global_[0] * wall_.inward.x + global_[1] * wall_.inward.y + global_[2] * wall_.inward.z);
  const double k = global_[4];
  const double into =
      k > 0.0 ? (servo_.force - into_force) / (k * servo_.response_time) : servo_.max_speed;
  engine::WallMotion m;
  m.kind = engine::WallMotion::Kind::velocity;
  m.velocity = wall_.inward.z * std::clamp(into, -servo_.max_speed, servo_.max_speed);
  wall_.set_motion(std::move(m), t);
}

void FixTampWall::move(engine::WallMotion motion) {
  wall_.set_motion(std::move(motion), now());
  servo_.on = false;
  rise_.on = false;
  stops_.clear();
  free_since_ = -1.0;
}

int FixTampWall::modify_param(int narg, char** arg) {
  const std::string key = arg[0];
  const bool motion_key = key == "velocity" || key == "hold" || key == "profile" ||
                          key == "servo" || key == "start_above_bed" || key == "stop_if" ||
                          key == "rise_to";
  if (!motion_key) return 0;
  if (wall_.shape != engine::WallShape::plane)
    error->all(FLERR, "fix_modify " + std::string(id) + " " + key + ": only a plane moves");
  auto need = [&](int n, const char* usage) {
    if (narg < n) error->all(FLERR, std::string("Illegal fix_modify tamp/wall: ") + usage);
  };
  if (key == "hold") {
    move(engine::WallMotion{});
    return 1;
  }
  if (key == "start_above_bed") {
    // tamp's press stage: a punch above the bed top plus GAP starts there instead (its approach
    // through empty space is not simulated). The bed is the atoms of the group.
    need(2, "start_above_bed GAP");
    const double gap = number(error, arg[1], "the gap GAP [m]");
    double top = -1e300, all_top = -1e300;
    for (int i = 0; i < atom->nlocal; ++i)
      if (atom->mask[i] & groupbit) top = std::max(top, atom->x[i][2] + atom->radius[i]);
    MPI_Allreduce(&top, &all_top, 1, MPI_DOUBLE, MPI_MAX, world);
    if (wall_.point.z > all_top + gap) wall_.point.z = all_top + gap;
    move(engine::WallMotion{});
    return 2;
  }
  if (key == "velocity") {
    need(2, "velocity VZ");
    engine::WallMotion m;
    m.kind = engine::WallMotion::Kind::velocity;
    m.velocity = number(error, arg[1], "the velocity VZ [m/s]");
    move(std::move(m));
    return 2;
  }
  if (key == "profile") {
    need(2, "profile FILE");
    tamp::Diagnostics diag;
    const tamp::Table1D table = tamp::Table1D::read_csv(arg[1], diag);
    if (!diag.ok())
      error->all(FLERR, "fix_modify " + std::string(id) + " profile: " + diag.format());
    std::vector<double> along_z; // the profile's displacement is into the atoms
    for (const double y : table.y()) along_z.push_back(wall_.inward.z * y);
    engine::WallMotion m;
    m.kind = engine::WallMotion::Kind::table;
    m.table = tamp::Table1D(table.x(), std::move(along_z));
    move(std::move(m));
    return 2;
  }
  if (key == "rise_to") {
    need(5, "rise_to Z V A TOL");
    move(engine::WallMotion{});
    rise_.to = number(error, arg[1], "the rise's end Z [m]");
    rise_.speed = number(error, arg[2], "the rise's speed V [m/s]");
    rise_.deceleration = number(error, arg[3], "the rise's deceleration A [m/s^2]");
    rise_.tolerance = number(error, arg[4], "the rise's tolerance TOL [m]");
    if (!(rise_.speed > 0.0) || !(rise_.deceleration > 0.0) || !(rise_.tolerance > 0.0))
      error->all(FLERR, "fix_modify rise_to: V, A and TOL must be > 0");
    rise_.on = true;
    return 5;
  }
  if (key == "stop_if") {
    need(4, "stop_if fz|z|free_time <=|>= VALUE");
    const std::string q = arg[1], op = arg[2];
    Stop stop;
    stop.quantity = q == "fz" ? 0 : q == "z" ? 1 : q == "free_time" ? 2 : -1;
    if (stop.quantity < 0 || (op != "<=" && op != ">="))
      error->all(FLERR, "Illegal fix_modify tamp/wall: stop_if fz|z|free_time <=|>= VALUE, got " +
                            q + " " + op);
    stop.at_least = op == ">=";
    stop.value = number(error, arg[3], "the stop_if VALUE (N, m or s)");
    stops_.push_back(stop);
    return 4;
  }
  need(4, "servo FORCE VMAX TAU");
  servo_.force = number(error, arg[1], "the servo's force F [N]");
  servo_.max_speed = number(error, arg[2], "the servo's largest speed VMAX [m/s]");
  servo_.response_time = number(error, arg[3], "the servo's response time TAU [s]");
  if (!(servo_.max_speed > 0.0) || !(servo_.response_time > 0.0))
    error->all(FLERR, "fix_modify servo: VMAX and TAU must be > 0");
  servo_.on = true;
  return 4;
}

double FixTampWall::compute_vector(int n) {
  sum();
  switch (n) {
  case 4:
    return wall_.position();
  case 5:
    return free_since_ < 0.0 ? -1.0 : now() - free_since_;
  case 6:
    return global_[4];
  default:
    return global_[n];
  }
}

void FixTampWall::grow_arrays(int nmax) {
  memory->grow(history_, nmax, kHistory, "fix_tamp_wall:history");
  memory->grow(touching_, nmax, "fix_tamp_wall:touching");
}

void FixTampWall::copy_arrays(int i, int j, int) {
  for (int k = 0; k < kHistory; ++k) history_[j][k] = history_[i][k];
  touching_[j] = touching_[i];
}

void FixTampWall::set_arrays(int i) {
  for (int k = 0; k < kHistory; ++k) history_[i][k] = 0.0;
  touching_[i] = 0;
}

int FixTampWall::pack_exchange(int i, double* buf) {
  buf[0] = touching_[i];
  for (int k = 0; k < kHistory; ++k) buf[1 + k] = history_[i][k];
  return 1 + kHistory;
}

int FixTampWall::unpack_exchange(int nlocal, double* buf) {
  touching_[nlocal] = static_cast<int>(buf[0]);
  for (int k = 0; k < kHistory; ++k) history_[nlocal][k] = buf[1 + k];
  return 1 + kHistory;
}

double FixTampWall::memory_usage() {
  return static_cast<double>(atom->nmax) * (kHistory * sizeof(double) + sizeof(int));
}
