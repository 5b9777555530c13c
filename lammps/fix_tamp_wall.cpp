#include "fix_tamp_wall.h"

#include <cmath>
#include <cstring>
#include <string>

#include "atom.h"
#include "error.h"
#include "force.h"
#include "memory.h"
#include "pair_tamp.h"
#include "update.h"

#include "contact/rolling/constant_torque.hpp"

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
  size_vector = 4;
  global_freq = 1;
  extvector = 1;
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
  return POST_FORCE;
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
  apply(false); // the setup pass of a run evaluates without advancing any history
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
    const Vec3 arm_i = (radius[i] - 0.5 * g.overlap) * g.normal;
    const Vec3 v_rel = v_wall - (vec(v[i]) + cross(vec(omega[i]), arm_i));
    const double vn = dot(v_rel, g.normal);
    contact::Kinematics kin;
    kin.overlap = g.overlap;
    kin.overlap_rate = -vn;
    kin.normal = g.normal;
    kin.v_tangential = v_rel - vn * g.normal;
    kin.r_eff = radius[i];
    kin.m_eff = rmass[i];
    kin.dt = dt;
    const PairTamp::Evaluated e = PairTamp::evaluate_in_history(model, history, kin, commit);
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
  }
}

double FixTampWall::compute_vector(int n) {
  if (!summed_) {
    MPI_Allreduce(local_, global_, 4, MPI_DOUBLE, MPI_SUM, world);
    summed_ = true;
  }
  return global_[n];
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
