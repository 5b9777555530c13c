#pragma once
// Particle-particle contacts in canonical (i < j) order, with per-contact law history that
// survives neighbour-list rebuilds, and the per-contact results a force sum needs. Each particle
// has a fixed-order list of its contacts (CSR) so that force sums do not depend on threads.
#include <cstdint>
#include <vector>

#include "engine/law_state_array.hpp"
#include "engine/neighbour_search.hpp"

namespace tamp::engine {

struct ContactStore {
  static constexpr std::uint32_t kRemoved = 0xffffffffu; // in renumber(): the particle is gone

  std::vector<PairIndex> pairs;
  LawStateArray state; // the World sets its width to its laws'
  std::vector<std::uint8_t> touching;

  // The pairs' results of the last force evaluation (force on j, torques on both ends), kept only
  // where a sum reads them (sums_of): for every pair on the scalar path, and on the batched path
  // only for the pairs with an end shared between threads (the others' results go straight to
  // their particles). Pair k's results are row result_row[k] of row_force, row_torque_i and
  // row_torque_j, or kNoRow. Storing every pair's force and normal force at every step, only for
  // the outputs, was 2-15 % of a dense die's run (their cache lines read and written back each
  // step); the outputs evaluate the forces when they are taken instead (World::pair_forces).
  static constexpr std::uint32_t kNoRow = 0xffffffffu; // result_row: the pair has no row
  std::vector<std::uint32_t> result_row;
  std::vector<Vec3> row_force, row_torque_i, row_torque_j; // the force on i is -row_force
  // Rows for every pair (row k = pair k), zeroed: what the scalar path needs. Does nothing when
  // the rows are already so.
  void keep_every_result();
  // Rows, zeroed, only for the pairs with an end for which `needs[p]` is non-zero.
  void keep_results_of(const std::vector<std::uint8_t>& needs);
  enum class ResultRows { none, every, listed };
  ResultRows result_rows() const noexcept { return result_rows_; }
  // Pair k has come apart: its results are zero.
  void clear_results(std::size_t k) noexcept {
    if (const std::uint32_t r = result_row[k]; r != kNoRow)
      row_force[r] = row_torque_i[r] = row_torque_j[r] = {};
  }
  // CSR: the pairs of particle p are entries offset[p] .. offset[p+1] of pair_of, in increasing
  // pair order; an entry is (pair index << 1) | (1 if p is the pair's j), so the force sum needs
  // no look-up of the pair itself.
  std::vector<std::uint32_t> offset, pair_of;

  std::size_t size() const noexcept { return pairs.size(); }

  struct Sums {
    Vec3 force, torque;
  };
  // Particle p's force and torque from its pairs' stored results: `force` (its gravity), then
  // every pair in pair order, as the bits of every path require. Every pair of p must have its
  // results kept.
  Sums sums_of(std::uint32_t p, Vec3 force) const noexcept {
    Vec3 torque{};
    for (std::uint32_t e = offset[p]; e < offset[p + 1]; ++e) {
      const std::uint32_t entry = pair_of[e], k = entry >> 1, r = result_row[k];
      if (entry & 1u) {
        force += row_force[r];
        torque += row_torque_j[r];
      } else {
        force -= row_force[r];
        torque += row_torque_i[r];
      }
    }
    return {force, torque};
  }

  // The next candidate list, filled by the neighbour search (sorted, canonical); rebuild() makes
  // it the current one and keeps the old one's buffer for the list after.
  std::vector<PairIndex> next_pairs;

  // Makes next_pairs the candidate list, carrying over the history of pairs present in both lists.
  // The old list's arrays become the buffers of the next build: a build allocates nothing once the
  // lists have reached their size, so the heap does not fill with freed lists of every size.
  void rebuild(std::size_t n_particles);
  // The same from a given list.
  void rebuild(std::vector<PairIndex> new_pairs, std::size_t n_particles) {
    next_pairs = std::move(new_pairs);
    rebuild(n_particles);
  }
  // Particles were re-numbered (new_of[old] = new): keeps every pair and its history, in canonical
  // order again. A pair whose ends swap has its history seen from the other body; a pair with a
  // removed end (kRemoved) is dropped.
  void renumber(const std::vector<std::uint32_t>& new_of);
  // The results' rows are to be chosen again (keep_every_result or keep_results_of) before the
  // next force evaluation, as after rebuild().
  void forget_results() noexcept { result_rows_ = ResultRows::none; }

private:
  ResultRows result_rows_ = ResultRows::none; // none: to be chosen before the next evaluation
  LawStateArray spare_state_;                 // the buffer of the next build's histories
  std::vector<std::uint8_t> spare_touching_;
  std::vector<std::uint32_t> cursor_; // per particle, while the CSR lists are filled
};

} // namespace tamp::engine
