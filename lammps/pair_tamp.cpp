#include "pair_tamp.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <type_traits>

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix_neigh_history.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neigh_request.h"
#include "neighbor.h"
#include "update.h"

#include "contact/rolling/constant_torque.hpp"
#include "core/diagnostics.hpp"
#include "engine/contact_geometry.hpp"
#include "io/case_file.hpp"

using namespace LAMMPS_NS;
using tamp::Vec3;
namespace engine = tamp::engine;
namespace contact = tamp::contact;

namespace {

constexpr const char* kHistoryFixId = "NEIGH_HISTORY_TAMP";

// Every law's State fits the history slot (contact/contact_model.hpp), its tangential spring
// first.
static_assert(static_cast<std::size_t>(PairTamp::kHistory) >= contact::kMaxStateWords);

Vec3 vec(const double* a) {
  return {a[0], a[1], a[2]};
}
void add(double* a, const Vec3& b) {
  a[0] += b.x, a[1] += b.y, a[2] += b.z;
}
void subtract(double* a, const Vec3& b) {
  a[0] -= b.x, a[1] -= b.y, a[2] -= b.z;
}

} // namespace

// One contact through its law: the State is read from the history slot and, if commit, written
// back (the setup pass of a later run re-evaluates the last step and must not advance it).
PairTamp::Evaluated PairTamp::evaluate_in_history(const contact::ContactModel& m, double* history,
                                                  const contact::Kinematics& k, bool commit) {
  return std::visit(
      [&](const auto& p) -> Evaluated {
        using State = typename std::decay_t<decltype(p)>::Law::State;
        const auto [f, next] = evaluate(p, contact::load_state<State>(history), k);
        if (commit) contact::store_state(history, next);
        return {f, contact::still_bonded(next)};
      },
      m.law);
}

PairTamp::PairTamp(LAMMPS* instance) : Pair(instance) {
  single_enable = 0;
  no_virial_fdotr_compute = 1;
  finitecutflag = 1;
  nondefault_history_transfer = 1; // only the spring changes sign (transfer_history)
}

PairTamp::~PairTamp() {
  if (fix_history_ && modify->find_fix(kHistoryFixId) >= 0) modify->delete_fix(kHistoryFixId);
  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
  }
}

void PairTamp::allocate() {
  allocated = 1;
  const int n = atom->ntypes;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
  for (int i = 1; i <= n; ++i)
    for (int j = i; j <= n; ++j) setflag[i][j] = 0;
  material_of_type_.assign(static_cast<std::size_t>(n) + 1, -1);
}

void PairTamp::settings(int narg, char** arg) {
  if (narg < 1)
    error->all(
        FLERR,
        "Illegal pair_style tamp command: expected pair_style tamp CASE.toml [KEY=VALUE ...]");
  try {
    const tamp::io::Model model =
        tamp::io::load_case(arg[0], std::vector<std::string>(arg + 1, arg + narg));
    material_names_.clear();
    for (const auto& m : model.materials) material_names_.push_back(m.name);
    models_ = model.models;
    model_of_materials_ = model.model_of_pair;
  } catch (const std::exception& e) {
    error->all(FLERR, std::string("pair_style tamp: ") + e.what());
  }
  any_cohesive_ = std::any_of(models_.begin(), models_.end(), [](const contact::ContactModel& m) {
    return m.acts_beyond_contact();
  });
}

void PairTamp::coeff(int narg, char** arg) {
  if (!allocated) allocate();
  const int n = atom->ntypes;
  if (narg != 2 + n || std::strcmp(arg[0], "*") != 0 || std::strcmp(arg[1], "*") != 0)
    error->all(FLERR, "Incorrect args for pair coefficients: expected pair_coeff * * followed by "
                      "one tamp material name per atom type (" +
                          std::to_string(n) + " types)");
  for (int t = 1; t <= n; ++t) {
    material_of_type_[t] = material_index(arg[1 + t]);
    if (material_of_type_[t] < 0) {
      std::string known;
      for (const auto& name : material_names_) known += (known.empty() ? "" : ", ") + name;
      error->all(FLERR, std::string("pair_coeff: no material '") + arg[1 + t] +
                            "' in the case file of pair_style tamp (it has: " + known + ")");
    }
  }
  // Every pair of types needs a law: the case file must have their materials' [[contacts]].
  for (int i = 1; i <= n; ++i)
    for (int j = i; j <= n; ++j)
      if (!model_with(i, material_of_type_[j]))
        error->all(FLERR, std::string("pair_coeff: the case file of pair_style tamp has no "
                                      "[[contacts]] entry for the pair ['") +
                              arg[1 + i] + "', '" + arg[1 + j] + "'] (atom types " +
                              std::to_string(i) + " and " + std::to_string(j) + ")");
  for (int i = 1; i <= n; ++i)
    for (int j = i; j <= n; ++j) setflag[i][j] = 1;
}

// Checked in coeff(): every pair of types has a law.
const contact::ContactModel& PairTamp::model_of(int itype, int jtype) const {
  return *model_with(itype, material_of_type_[jtype]);
}

int PairTamp::material_index(const std::string& name) const {
  const auto it = std::find(material_names_.begin(), material_names_.end(), name);
  return it == material_names_.end() ? -1 : static_cast<int>(it - material_names_.begin());
}

const contact::ContactModel* PairTamp::model_with(int itype, int material) const {
  const auto nm = material_names_.size();
  const auto a = static_cast<std::size_t>(material_of_type_[itype]);
  const int m = model_of_materials_[a * nm + static_cast<std::size_t>(material)];
  return m < 0 ? nullptr : &models_[static_cast<std::size_t>(m)];
}

void PairTamp::init_style() {
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR, "pair_style tamp requires atom_style sphere (radius, mass, omega, torque)");
  if (comm->ghost_velocity == 0)
    error->all(FLERR,
               "pair_style tamp requires ghost atoms to carry velocities: comm_modify vel yes");
  const int irequest = neighbor->request(this, instance_me);
  neighbor->requests[irequest]->size = 1;    // the cutoff follows the atoms' radii
  neighbor->requests[irequest]->history = 1; // per-contact history (fix NEIGH_HISTORY)
  if (!fix_history_) {
    fix_history_ = static_cast<FixNeighHistory*>(modify->add_fix(
        std::string(kHistoryFixId) + " all NEIGH_HISTORY " + std::to_string(kHistory)));
    fix_history_->pair = this;
  }
  beyond_contact = any_cohesive_ ? 1 : 0;
}

double PairTamp::init_one(int i, int j) {
  if (!allocated || setflag[i][j] == 0)
    error->all(FLERR, "pair_coeff * * has not been given for pair_style tamp");
  // The largest radius of each type decides how far apart two atoms may interact.
  double rmax_i = 0.0, rmax_j = 0.0;
  for (int k = 0; k < atom->nlocal; ++k) {
    if (atom->type[k] == i) rmax_i = std::max(rmax_i, atom->radius[k]);
    if (atom->type[k] == j) rmax_j = std::max(rmax_j, atom->radius[k]);
  }
  double local[2] = {rmax_i, rmax_j}, global[2] = {0.0, 0.0};
  MPI_Allreduce(local, global, 2, MPI_DOUBLE, MPI_MAX, world);
  const double r_eff =
      global[0] + global[1] > 0.0 ? global[0] * global[1] / (global[0] + global[1]) : 0.0;
  const double range = model_of(i, j).range(r_eff);
  largest_range_ = std::max(largest_range_, range);
  return global[0] + global[1] + range;
}

double PairTamp::atom2cut(int i) {
  return 2.0 * atom->radius[i] + largest_range_;
}

double PairTamp::radii2cut(double r1, double r2) {
  return r1 + r2 + largest_range_;
}

void PairTamp::transfer_history(double* source, double* target) {
  for (int k = 0; k < kHistory; ++k) target[k] = source[k];
  for (int k = 0; k < 3; ++k) target[k] = -source[k]; // xi of j relative to i changes sign
}

void PairTamp::compute(int eflag, int vflag) {
  ev_init(eflag, vflag);
  double** x = atom->x;
  double** v = atom->v;
  double** f = atom->f;
  double** omega = atom->omega;
  double** torque = atom->torque;
  const double* radius = atom->radius;
  const double* rmass = atom->rmass;
  const int* type = atom->type;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;
  const double dt = update->dt;
  const bool commit = update->setupflag == 0 || !history_begun_; // see history_begun_
  history_begun_ = true;

  int** firsttouch = fix_history_->firstflag;
  double** firsthistory = fix_history_->firstvalue;
  for (int ii = 0; ii < list->inum; ++ii) {
    const int i = list->ilist[ii];
    int* touch = firsttouch[i];
    double* all_history = firsthistory[i];
    const int* jlist = list->firstneigh[i];
    for (int jj = 0; jj < list->numneigh[i]; ++jj) {
      const int j = jlist[jj] & NEIGHMASK;
      double* history = &all_history[kHistory * jj];
      const contact::ContactModel& model = model_of(type[i], type[j]);
      const Vec3 d = vec(x[j]) - vec(x[i]);
      const double rsum = radius[i] + radius[j];
      const double dist2 = tamp::norm2(d);
      auto open = [&] {
        touch[jj] = 0;
        for (int k = 0; k < kHistory; ++k) history[k] = 0.0; // contact lost: history deleted
      };
      // Apart: open, unless a cohesive contact still holds the surfaces within its range.
      if (dist2 >= rsum * rsum && !(touch[jj] && model.acts_beyond_contact())) {
        open();
        continue;
      }
      const engine::SpherePair s =
          engine::sphere_pair(d, dist2, radius[i], radius[j], vec(v[i]), vec(v[j]), vec(omega[i]),
                              vec(omega[j]), rmass[i], rmass[j], dt);
      const double overlap = s.kin.overlap;
      const Vec3& n = s.kin.normal;
      const Vec3& arm_i = s.arm_i;
      const Vec3& arm_j = s.arm_j;
      const Evaluated e = evaluate_in_history(model, history, s.kin, commit);
      if (overlap <= 0.0 && !e.bonded) { // pulled beyond the range
        if (commit) open();
        continue;
      }
      touch[jj] = 1;
      const Vec3 fj = e.force.normal * n + e.force.tangential;
      const double inertia_i = 0.4 * rmass[i] * radius[i] * radius[i];
      const double inertia_j = 0.4 * rmass[j] * radius[j] * radius[j];
      const Vec3 ti =
          cross(arm_i, -fj) + contact::rolling_torque(model.rolling_friction, e.force.normal,
                                                      radius[i], vec(omega[i]), inertia_i, dt);
      const Vec3 tj =
          cross(arm_j, fj) + contact::rolling_torque(model.rolling_friction, e.force.normal,
                                                     radius[j], vec(omega[j]), inertia_j, dt);
      subtract(f[i], fj);
      add(torque[i], ti);
      if (newton_pair || j < nlocal) {
        add(f[j], fj);
        add(torque[j], tj);
      }
      if (evflag)
        ev_tally_xyz(i, j, nlocal, newton_pair, 0.0, 0.0, -fj.x, -fj.y, -fj.z, -d.x, -d.y, -d.z);
    }
  }
}
