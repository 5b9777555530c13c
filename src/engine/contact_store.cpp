#include "engine/contact_store.hpp"

#include <algorithm>
#include <numeric>

#include "engine/buffer_growth.hpp"

namespace tamp::engine {

void ContactStore::rebuild(std::size_t n_particles) {
  if (spare_state_.words() != state.words()) spare_state_ = LawStateArray(state.words());
  const std::size_t np = next_pairs.size();
  spare_state_.assign(np);
  reserve_with_headroom(spare_touching_, np);
  spare_touching_.assign(np, 0);
  // Both lists are sorted: one merge pass carries the history over.
  std::size_t a = 0;
  for (std::size_t b = 0; b < next_pairs.size(); ++b) {
    while (a < pairs.size() && pairs[a] < next_pairs[b]) ++a;
    if (a < pairs.size() && pairs[a] == next_pairs[b]) {
      spare_state_.copy_from(b, state, a);
      spare_touching_[b] = touching[a];
    }
  }
  pairs.swap(next_pairs);
  state.swap(spare_state_);
  touching.swap(spare_touching_);
  reserve_with_headroom(pair_of, 2 * np);
  forget_results();

  offset.assign(n_particles + 1, 0);
  for (const auto& p : pairs) {
    ++offset[p.i + 1];
    ++offset[p.j + 1];
  }
  for (std::size_t k = 0; k < n_particles; ++k) offset[k + 1] += offset[k];
  pair_of.resize(offset[n_particles]);
  cursor_.assign(offset.begin(), offset.end() - 1);
  for (std::uint32_t k = 0; k < pairs.size(); ++k) {
    pair_of[cursor_[pairs[k].i]++] = k << 1;
    pair_of[cursor_[pairs[k].j]++] = (k << 1) | 1u;
  }
}

void ContactStore::keep_every_result() {
  if (result_rows_ == ResultRows::every) return; // (rebuild and renumber reset it)
  const std::size_t np = pairs.size();
  reserve_with_headroom(result_row, np);
  result_row.resize(np);
  std::iota(result_row.begin(), result_row.end(), 0u);
  for (auto* v : {&row_force, &row_torque_i, &row_torque_j}) {
    reserve_with_headroom(*v, np);
    v->assign(np, Vec3{});
  }
  result_rows_ = ResultRows::every;
}

void ContactStore::keep_results_of(const std::vector<std::uint8_t>& needs) {
  const std::size_t np = pairs.size();
  reserve_with_headroom(result_row, np);
  result_row.resize(np);
  std::uint32_t rows = 0;
  for (std::size_t k = 0; k < np; ++k)
    result_row[k] = (needs[pairs[k].i] | needs[pairs[k].j]) ? rows++ : kNoRow;
  // The rows are few (the pairs at the threads' borders): the arrays shrink to them once the
  // scalar path's full rows are no longer needed.
  for (auto* v : {&row_force, &row_torque_i, &row_torque_j}) {
    if (v->capacity() > 2 * static_cast<std::size_t>(rows) + 1024) std::vector<Vec3>().swap(*v);
    reserve_with_headroom(*v, rows);
    v->assign(rows, Vec3{});
  }
  result_rows_ = ResultRows::listed;
}

void ContactStore::renumber(const std::vector<std::uint32_t>& new_of) {
  // Built in the next build's buffers (next_pairs, the spare history and touching flags), which
  // are free until the rebuild() that follows a re-numbering: the re-ordering of the particles
  // every few builds set the run's peak memory when it made fresh copies of the whole store
  // (53 bytes a pair on top of it; now 8, the sort's order and the pairs' sources).
  std::vector<PairIndex>& renamed = next_pairs;
  renamed.clear();
  reserve_with_headroom(renamed, pairs.size());
  std::vector<std::uint32_t> source; // index of each kept pair in the old list
  source.reserve(pairs.size());
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    std::uint32_t a = new_of[pairs[k].i], b = new_of[pairs[k].j];
    if (a == kRemoved || b == kRemoved) continue;
    if (a > b) {
      std::swap(a, b);
      contact::swap_sides(state[k]);
    }
    renamed.push_back({a, b});
    source.push_back(static_cast<std::uint32_t>(k));
  }
  const std::size_t np = renamed.size();
  std::vector<std::uint32_t> order(np);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(),
            [&](std::uint32_t x, std::uint32_t y) { return renamed[x] < renamed[y]; });
  pairs.resize(np); // (no more than before: in place)
  for (std::size_t k = 0; k < np; ++k) {
    pairs[k] = renamed[order[k]];
    order[k] = source[order[k]]; // now the old index of the k-th pair
  }
  renamed.clear();
  reserve_with_headroom(spare_touching_, np);
  spare_touching_.resize(np);
  if (spare_state_.words() != state.words()) spare_state_ = LawStateArray(state.words());
  spare_state_.assign(np);
  for (std::size_t k = 0; k < np; ++k) {
    spare_touching_[k] = touching[order[k]];
    spare_state_.copy_from(k, state, order[k]);
  }
  touching.swap(spare_touching_);
  state.swap(spare_state_);
  // The per-step results and the CSR lists are rebuilt by the rebuild() that follows.
  forget_results();
}

} // namespace tamp::engine
