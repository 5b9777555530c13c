#pragma once
// pair_style tamp: tamp's contact laws inside LAMMPS (docs/lammps.md).
//
//   pair_style tamp CASE.toml [KEY=VALUE ...]
//   pair_coeff * * MATERIAL_1 ... MATERIAL_N   (the tamp material of each atom type)
//
// KEY=VALUE replaces a key of the case file as `tamp run --set` does (`contacts[0].friction=0.4`),
// so that a deck of `tamp export-lammps --set ...` runs the case it was written for.
// The laws and their parameters come from the case file's [materials] and [[contacts]], resolved
// and validated by tamp's own parser, so a case runs with the same physics in both engines. Each
// contact's history (the law's State) lives in LAMMPS' neighbour history (fix NEIGH_HISTORY), and
// the contact geometry, the force and the torques are computed exactly as tamp's engine does
// (src/engine/world.cpp): normal from i to j, lever arms to the middle of the overlap, EDEM's
// rolling friction on each body.
#include <string>
#include <vector>

#include "contact/contact_model.hpp"
#include "pair.h"

namespace LAMMPS_NS {

class PairTamp : public Pair {
public:
  // Doubles of history per contact: the largest State of any law (Storakers: 8). Every State
  // starts with its tangential spring xi (3 doubles), the one part that changes sign when the
  // contact is seen from the other atom.
  static constexpr int kHistory = 8;

  // One contact through its law, its State read from (and, if commit, written back to) a
  // history slot of kHistory doubles. Shared with fix tamp/wall.
  struct Evaluated {
    tamp::contact::ContactForce force;
    bool bonded = true; // false once a cohesive contact has broken
  };
  static Evaluated evaluate_in_history(const tamp::contact::ContactModel& m, double* history,
                                       const tamp::contact::Kinematics& k, bool commit);

  explicit PairTamp(LAMMPS* instance);
  ~PairTamp() override;
  void compute(int eflag, int vflag) override;
  void settings(int narg, char** arg) override;
  void coeff(int narg, char** arg) override;
  void init_style() override;
  double init_one(int i, int j) override;
  void transfer_history(double* source, double* target) override;
  double atom2cut(int i) override;
  double radii2cut(double r1, double r2) override;

  // For fix tamp/wall: the index of a material of the case (-1 if it has none of that name), and
  // the law between an atom type and a material (nullptr without a [[contacts]] entry).
  int material_index(const std::string& name) const;
  const tamp::contact::ContactModel* model_with(int itype, int material) const;
  const std::vector<std::string>& material_names() const { return material_names_; }

private:
  void allocate();
  const tamp::contact::ContactModel& model_of(int itype, int jtype) const;

  std::vector<std::string> material_names_;
  std::vector<tamp::contact::ContactModel> models_;
  std::vector<int> model_of_materials_; // materials^2
  std::vector<int> material_of_type_;   // by atom type, 1-based
  double largest_range_ = 0.0; // how far a cohesive contact reaches beyond touching [m], at most
  bool any_cohesive_ = false;
  // Whether a force evaluation has been committed yet. The first setup pass commits, as tamp's
  // engine does when it first evaluates a bed: a contact present at the start has been loaded to
  // its overlap (its largest overlap is that, not zero). Later setup passes re-evaluate the
  // configuration of the last step and must not advance the history again.
  bool history_begun_ = false;
  class FixNeighHistory* fix_history_ = nullptr;
};

} // namespace LAMMPS_NS
