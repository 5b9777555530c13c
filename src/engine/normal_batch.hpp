#pragma once
// The normal parts of the laws for a whole batch at once: what a law's
// evaluate() computes before its tangential spring (the normal force, and the spring's stiffness,
// damping and Coulomb limit), for contacts 0 .. batch.size-1 after compute_batch_kinematics().
// The contact-by-contact call of the law (world_batched_pairs.cpp) cannot be vectorised: the law
// branches on which part of its curve a contact is on, at random from one contact to the next,
// and a call per contact keeps the compiler from evaluating several contacts per instruction.
// Written branch-free, operation by operation as the law's evaluate(), without contraction into
// fused multiply-adds, so the bits are the law's own (tests/unit/normal_batch_test.cpp, and the
// die's fast-path tests).
#include "contact/eepa.hpp"
#include "contact/hertz_mindlin.hpp"
#include "contact/luding.hpp"
#include "contact/so_equilibrium.hpp"
#include "contact/storakers.hpp"
#include "contact/tabulated.hpp"
#include "engine/pair_batch.hpp"

namespace tamp::engine {

// Hertz-Mindlin (contact/hertz_mindlin.hpp) from the batch's kinematics (overlap, overlap rate,
// R*, m*), for the walls (the particle pairs have the whole law in one kernel,
// evaluate_hertz_mindlin_batch): fn, kt, ct and limit are set for finish_tangential_batch, and
// stiffness[q] = dF_n/d(delta) (kCapacity values).
void evaluate_hertz_mindlin_normal_batch(const contact::HertzMindlin::Params& params,
                                         PairBatch& batch, double* stiffness) noexcept;

// Luding's hysteretic law (contact/luding.hpp): batch.history holds each contact's largest overlap
// delta_max on the way in and the new one on the way out; fn, kt, ct and limit are set for
// finish_tangential_batch.
void evaluate_luding_normal_batch(const contact::Luding::Params& params, PairBatch& batch) noexcept;

// EEPA with the Hertz-like exponents n = chi = 3/2 (contact/eepa.hpp, its FixedExponents<3, 3>):
// batch.history holds each contact's delta_max, delta_p and k_adh; fn, kt, ct and limit are set
// for finish_tangential_batch. Its cube roots stay libm's scalar calls, made only for the
// contacts that need one (a virgin contact with a surface energy, an adhesive one).
void evaluate_eepa_hertzian_normal_batch(const contact::Eepa::Params& params,
                                         PairBatch& batch) noexcept;

// The FE-tabulated law with Mesarovic-Johnson unloading (contact/tabulated.hpp): batch.history
// holds each contact's h_max, F0 = F_tab(h_max) and a0 = a_tab(h_max), updated where the contact
// loads; fn, kt, ct and limit are set for finish_tangential_batch. The table's search is
// std::upper_bound's, found branch-free: every contact's search halves the same table, so each
// halving is one pass over the batch (a gather per contact).
void evaluate_tabulated_normal_batch(const contact::Tabulated::Params& params,
                                     PairBatch& batch) noexcept;

// So et al.'s equilibrium-overlap law (contact/so_equilibrium.hpp) at time step dt:
// batch.history holds each contact's h_eq and fused flag on the way in and the new ones on the
// way out; fn, kt, ct and limit are set for finish_tangential_batch. The update of h_eq (Newton's
// method, to round-off) stays the law's own scalar call, made only for the contacts whose h_eq
// moves (the others are in the law's dead band).
void evaluate_so_equilibrium_normal_batch(const contact::SoEquilibrium::Params& params, double dt,
                                          PairBatch& batch) noexcept;

// Storakers' law (contact/storakers.hpp), bonds included: batch.history holds each contact's
// delta_max, force_max, delta_el, p0 and bonded flag on the way in and the new ones on the way
// out; fn, kt, ct and limit are set for finish_tangential_batch (with drop_soft_springs), and
// stiffness[q] = the law's |dF/d(delta)| (kCapacity values). Its pow, exp and cbrt stay libm's
// scalar calls, made only for the contacts whose branch needs them.
void evaluate_storakers_normal_batch(const contact::Storakers::Params& params, PairBatch& batch,
                                     double* stiffness) noexcept;

} // namespace tamp::engine
