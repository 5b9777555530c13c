#include "fix_tamp_carry.h"

#include <string>

#include "atom.h"
#include "error.h"
#include "memory.h"

using namespace LAMMPS_NS;
using namespace FixConst;

FixTampCarry::FixTampCarry(LAMMPS* instance, int narg, char** arg) : Fix(instance, narg, arg) {
  if (narg != 3)
    error->all(FLERR, "Illegal fix tamp/carry command: expected fix ID all tamp/carry");
  if (!atom->torque_flag)
    error->all(FLERR, "fix tamp/carry needs atoms with torques (atom_style sphere)");
  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  for (int i = 0; i < atom->nlocal; ++i) set_arrays(i);
}

FixTampCarry::~FixTampCarry() {
  atom->delete_callback(id, Atom::GROW);
  memory->destroy(carried_);
}

int FixTampCarry::setmask() {
  return END_OF_STEP;
}

// The fixes' setups run in the order they were defined: after the pair style and every force fix
// defined before this one, the forces of the last step replace what they evaluated.
void FixTampCarry::setup(int) {
  if (!have_step_) return;
  double** f = atom->f;
  double** torque = atom->torque;
  for (int i = 0; i < atom->nlocal; ++i) {
    if (!(atom->mask[i] & groupbit)) continue;
    for (int k = 0; k < 3; ++k) f[i][k] = carried_[i][k], torque[i][k] = carried_[i][3 + k];
  }
}

void FixTampCarry::end_of_step() {
  const double* const* f = atom->f;
  const double* const* torque = atom->torque;
  for (int i = 0; i < atom->nlocal; ++i)
    for (int k = 0; k < 3; ++k) carried_[i][k] = f[i][k], carried_[i][3 + k] = torque[i][k];
  have_step_ = true;
}

void FixTampCarry::grow_arrays(int nmax) {
  memory->grow(carried_, nmax, kCarried, "fix_tamp_carry:carried");
}

void FixTampCarry::copy_arrays(int i, int j, int) {
  for (int k = 0; k < kCarried; ++k) carried_[j][k] = carried_[i][k];
}

void FixTampCarry::set_arrays(int i) {
  for (int k = 0; k < kCarried; ++k) carried_[i][k] = 0.0;
}

int FixTampCarry::pack_exchange(int i, double* buf) {
  for (int k = 0; k < kCarried; ++k) buf[k] = carried_[i][k];
  return kCarried;
}

int FixTampCarry::unpack_exchange(int nlocal, double* buf) {
  for (int k = 0; k < kCarried; ++k) carried_[nlocal][k] = buf[k];
  return kCarried;
}

double FixTampCarry::memory_usage() {
  return static_cast<double>(atom->nmax) * kCarried * sizeof(double);
}
