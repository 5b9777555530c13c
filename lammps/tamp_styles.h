#pragma once
// The factories of tamp's LAMMPS styles, shared by the driver (tamp_lammps.cpp) and the plugin
// entry point (tamp_plugin.cpp): the signatures LAMMPS' style tables and plugin API expect.
#include "fix_tamp_carry.h"
#include "fix_tamp_wall.h"
#include "pair_tamp.h"

namespace LAMMPS_NS {

inline Pair* create_pair_tamp(LAMMPS* lmp) {
  return new PairTamp(lmp);
}

inline Fix* create_fix_tamp_wall(LAMMPS* lmp, int narg, char** arg) {
  return new FixTampWall(lmp, narg, arg);
}

inline Fix* create_fix_tamp_carry(LAMMPS* lmp, int narg, char** arg) {
  return new FixTampCarry(lmp, narg, arg);
}

} // namespace LAMMPS_NS
