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
// contact's history with this wall, across runs.
//
// A plane's motion changes between runs, from its position then, as tamp's stages change it:
//   fix_modify ID velocity VZ          at VZ [m/s] along z
//   fix_modify ID hold                 where it is
//   fix_modify ID start_above_bed GAP  down to GAP [m] above the group's top, if it is higher
//   fix_modify ID profile FILE         along tamp's profile CSV (time s, displacement m into the
//                                      atoms), from now
//   fix_modify ID servo F VMAX TAU     before every step, tamp's pressure servo: the speed into
//                                      the atoms that closes the error to the force F [N] in TAU
//                                      [s] at the stiffness the wall meets, within +-VMAX [m/s]
//   fix_modify ID rise_to Z V A TOL    tamp's ejection: towards the atoms at V [m/s] until Z [m],
//                                      slowing to sqrt(2 A s) [m/s] at a distance s [m] from Z,
//                                      and the run ends (the plane held) within TOL [m] of Z
//   fix_modify ID stop_if Q OP VALUE   end the run before a step (the first included) once Q OP
//                                      VALUE, Q one of fz (the force on the wall along z, N), z
//                                      (its position, m), free_time (s, as [6] below), OP <= or >=
// (velocity, hold, profile, start_above_bed and rise_to end a servo, a rise and the stop
// conditions.) This is how
// tamp's stages look at their punch: before every step, the first one included, the conditions
// that end the stage first, then the servo.
//
// The global vector, summed over all ranks: [1-3] the force of the atoms on the wall (x, y, z)
// [N]; [4] the number of atoms touching it; [5] its position along z [m] (a plane); [6] how long
// it has touched no atom [s] (-1 while it touches one; the clock restarts with each new motion);
// [7] the sum of its contacts' normal stiffnesses [N/m].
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
  void end_of_step() override;
  void post_run() override;
  int modify_param(int narg, char** arg) override;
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
  void sum();         // local_ over all ranks into global_, once per evaluation
  void before_step(); // the clock without contact, the stop conditions, the servo
  bool stop_now();
  void move(tamp::engine::WallMotion motion);

  static constexpr int kHistory = 8; // as pair_style tamp's
  std::string material_name_;
  int material_ = -1;
  class PairTamp* pair_ = nullptr;
  tamp::engine::Wall wall_;
  double z0_ = 0.0, vz_ = 0.0, t0_ = 0.0;
  double** history_ = nullptr;
  int* touching_ = nullptr;
  // fx, fy, fz, contacts, stiffness sum: this rank's, and summed.
  static constexpr int kSums = 5;
  double local_[kSums] = {}, global_[kSums] = {};
  bool summed_ = false;
  double free_since_ = -1.0; // when the wall last came free of all atoms [s]; -1: touching
  struct Stop {
    int quantity = 0; // 0: fz, 1: z, 2: free_time
    bool at_least = true;
    double value = 0.0;
  };
  std::vector<Stop> stops_;
  struct Rise {
    bool on = false;
    double to = 0.0, speed = 0.0, deceleration = 0.0, tolerance = 0.0;
  } rise_;
  bool stopped_ = false; // this fix ended the run (LAMMPS' timeout, reset after it)
  struct Servo {
    bool on = false;
    double force = 0.0, max_speed = 0.0, response_time = 0.0;
  } servo_;
  bool history_begun_ = false; // as pair_style tamp's: the first setup pass commits
};

} // namespace LAMMPS_NS
