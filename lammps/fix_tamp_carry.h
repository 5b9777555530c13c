#pragma once
// fix tamp/carry: the forces and torques of a run's last step carried into the next run
// (docs/lammps.md).
//
//   fix ID all tamp/carry      (after every fix that adds forces)
//
// LAMMPS evaluates the forces again at the setup of every run, with the full-step velocities of
// the last step, and the next step's first half-kick uses them; tamp's engine goes on from one
// stage to the next with the forces of the last step, which its contacts' damping evaluated with
// the half-step velocities. This fix keeps each atom's force and torque after every step and puts
// them back at the setup of every run after the first, so that a deck of stages (tamp
// export-lammps) follows tamp's trajectory step for step. fix tamp/wall then skips its own
// evaluation at those setups and keeps the last step's wall forces. The first run's setup is left
// as it is: that is tamp's first evaluation too.
#include "fix.h"

namespace LAMMPS_NS {

class FixTampCarry : public Fix {
public:
  FixTampCarry(LAMMPS* instance, int narg, char** arg);
  ~FixTampCarry() override;
  int setmask() override;
  void setup(int vflag) override;
  void end_of_step() override;
  void grow_arrays(int nmax) override;
  void copy_arrays(int i, int j, int delflag) override;
  void set_arrays(int i) override;
  int pack_exchange(int i, double* buf) override;
  int unpack_exchange(int nlocal, double* buf) override;
  double memory_usage() override;

private:
  static constexpr int kCarried = 6; // force, torque
  double** carried_ = nullptr;
  bool have_step_ = false; // a step has been taken since this fix was defined
};

} // namespace LAMMPS_NS
