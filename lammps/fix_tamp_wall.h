#pragma once
// fix tamp/wall: a die wall with tamp's contact laws (docs/lammps.md), for the atoms of a group.
//
//   fix ID group tamp/wall MATERIAL plane Z0 up|down [velocity VZ]
//   fix ID group tamp/wall MATERIAL cylinder RADIUS TOP
//
// `plane`: a punch face at z = Z0 (+ VZ t), the atoms above it (up: the lower punch) or below it
// (down: the upper punch). `cylinder`: the inside of the die about the z axis, open above TOP.
// The law between each atom's material (pair_coeff of pair_style tamp) and the wall's MATERIAL is
// the case file's, and the contact is computed exactly as tamp's engine computes a wall contact
// (src/engine/wall.hpp, world.cpp): the wall is body j with R and m infinite. Each atom keeps its
// contact's history with this wall. The global vector is the force of the atoms on the wall
// (x, y, z) [N] and the number of atoms touching it, summed over all ranks.
#include <vector>

#include "contact/contact_model.hpp"
#include "engine/wall.hpp"
#include "fix.h"

namespace LAMMPS_NS {

class FixTampWall : public Fix {
public:
  FixTampWall(LAMMPS* instance, int narg, char** arg);
  ~FixTampWall() override;
  int setmask() override;
  void init() override;
  void setup(int vflag) override;
  void post_force(int vflag) override;
  double compute_vector(int n) override;
  void grow_arrays(int nmax) override;
  void copy_arrays(int i, int j, int delflag) override;
  void set_arrays(int i) override;
  int pack_exchange(int i, double* buf) override;
  int unpack_exchange(int nlocal, double* buf) override;
  double memory_usage() override;

private:
  void apply(bool commit);
  double now() const;

  static constexpr int kHistory = 8; // as pair_style tamp's
  std::string material_name_;
  int material_ = -1;
  class PairTamp* pair_ = nullptr;
  tamp::engine::Wall wall_;
  double z0_ = 0.0, vz_ = 0.0, t0_ = 0.0;
  double** history_ = nullptr;
  int* touching_ = nullptr;
  double local_[4] = {0.0, 0.0, 0.0, 0.0}, global_[4] = {0.0, 0.0, 0.0, 0.0};
  bool summed_ = false;
};

} // namespace LAMMPS_NS
