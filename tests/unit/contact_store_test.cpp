// Contact history survives neighbour-list rebuilds; the per-particle contact lists are complete.
#include <cstring>
#include <gtest/gtest.h>
#include <variant>

#include "contact/effective.hpp"
#include "engine/contact_store.hpp"
#include "engine/world.hpp"

namespace tamp_tests::unit_contact_store_test {

using namespace tamp;

// A build reuses the arrays of the list before last: a new pair must start fresh even where
// those arrays held another pair's history.
TEST(ContactStore, ANewPairStartsFreshInTheReusedBuffers) {
  engine::ContactStore store;
  store.rebuild({{0, 1}, {1, 2}}, 3);
  for (std::size_t k = 0; k < store.size(); ++k) {
    contact::store_state(store.state[k], contact::HertzMindlin::State{{7.0, 7.0, 7.0}});
    store.touching[k] = 1;
  }
  store.rebuild({{0, 2}}, 3);         // both pairs gone: their histories are in the spare buffer
  store.rebuild({{0, 1}, {0, 2}}, 3); // (0,1) returns as a new pair
  ASSERT_EQ(store.size(), 2u);
  for (std::size_t k = 0; k < store.size(); ++k) {
    EXPECT_EQ(contact::tangential_spring_of(store.state[k]).x, 0.0);
    EXPECT_EQ(store.touching[k], 0);
  }
}

// The batched path keeps the results of the pairs with a shared end only; each of a shared
// particle's pairs then has a row (its sum reads them all), and no other pair does.
TEST(ContactStore, ResultsAreKeptOnlyForThePairsOfTheListedParticles) {
  engine::ContactStore store;
  store.rebuild({{0, 1}, {1, 2}, {2, 3}, {3, 4}}, 5);
  EXPECT_EQ(store.result_rows(), engine::ContactStore::ResultRows::none);
  store.keep_results_of({0, 0, 1, 0, 0}); // particle 2 is shared
  EXPECT_EQ(store.result_rows(), engine::ContactStore::ResultRows::listed);
  ASSERT_EQ(store.row_torque_i.size(), 2u);
  ASSERT_EQ(store.row_force.size(), 2u);
  EXPECT_EQ(store.result_row[0], engine::ContactStore::kNoRow);
  EXPECT_EQ(store.result_row[1], 0u);
  EXPECT_EQ(store.result_row[2], 1u);
  EXPECT_EQ(store.result_row[3], engine::ContactStore::kNoRow);
  store.row_force[1] = {1.0, 0.0, 0.0}; // pair 2
  store.row_torque_i[1] = {0.0, 2.0, 0.0};
  store.row_torque_j[1] = {0.0, 0.0, 3.0};
  store.row_force[0] = {5.0, 0.0, 0.0}; // pair 1
  store.row_torque_j[0] = {0.0, 7.0, 0.0};
  const engine::ContactStore::Sums sums = store.sums_of(2, {});
  EXPECT_EQ(sums.force.x, 5.0 - 1.0); // j of (1,2), i of (2,3)
  EXPECT_EQ(sums.torque.y, 7.0 + 2.0);
  store.clear_results(2);
  EXPECT_EQ(store.row_torque_i[1].y, 0.0);
  EXPECT_EQ(store.row_force[1].x, 0.0);
  EXPECT_EQ(store.row_force[0].x, 5.0); // another pair's row is left
  store.clear_results(3);               // no row: nothing to clear
  // The scalar path: every pair its own row, and a new list forgets the choice.
  store.keep_every_result();
  ASSERT_EQ(store.row_torque_i.size(), 4u);
  for (std::uint32_t k = 0; k < 4; ++k) EXPECT_EQ(store.result_row[k], k);
  store.rebuild({{0, 1}}, 5);
  EXPECT_EQ(store.result_rows(), engine::ContactStore::ResultRows::none);
}

TEST(ContactStore, RebuildCarriesHistoryOfSurvivingPairs) {
  engine::ContactStore store;
  store.rebuild({{0, 1}, {0, 3}, {1, 2}, {2, 3}}, 4);
  for (std::size_t k = 0; k < store.size(); ++k) {
    contact::store_state(store.state[k],
                         contact::HertzMindlin::State{{static_cast<double>(k + 1), 0.0, 0.0}});
    store.touching[k] = 1;
  }
  // (0,3) disappears, (1,3) and (0,2) are new.
  store.rebuild({{0, 1}, {0, 2}, {1, 2}, {1, 3}, {2, 3}}, 4);
  ASSERT_EQ(store.size(), 5u);
  EXPECT_EQ(contact::tangential_spring_of(store.state[0]).x, 1.0); // (0,1)
  EXPECT_EQ(contact::tangential_spring_of(store.state[1]).x, 0.0); // (0,2) new
  EXPECT_EQ(contact::tangential_spring_of(store.state[2]).x, 3.0); // (1,2)
  EXPECT_EQ(contact::tangential_spring_of(store.state[3]).x, 0.0); // (1,3) new
  EXPECT_EQ(contact::tangential_spring_of(store.state[4]).x, 4.0); // (2,3)
  EXPECT_EQ(store.touching[1], 0);
  // Each particle lists each of its pairs once, in increasing pair order.
  for (std::uint32_t p = 0; p < 4; ++p) {
    std::size_t expected = 0;
    for (const auto& pr : store.pairs) expected += (pr.i == p || pr.j == p);
    EXPECT_EQ(store.offset[p + 1] - store.offset[p], expected);
    for (std::uint32_t q = store.offset[p] + 1; q < store.offset[p + 1]; ++q)
      EXPECT_LT(store.pair_of[q - 1] >> 1, store.pair_of[q] >> 1);
    for (std::uint32_t q = store.offset[p]; q < store.offset[p + 1]; ++q) {
      const auto& pr = store.pairs[store.pair_of[q] >> 1];
      EXPECT_EQ(store.pair_of[q] & 1u ? pr.j : pr.i, p);
    }
  }
}

TEST(ContactStore, NoHistoryIsLostAcrossRebuildsInARun) {
  // A sheared column of touching spheres: the engine rebuilds its list many times while every
  // contact stays closed, so every tangential spring must keep growing smoothly.
  contact::HertzMindlin::Params p;
  p.e_eff = 5e7;
  p.g_eff = 2e7;
  p.beta = contact::damping_beta(0.5);
  p.friction = 100.0; // never slips
  engine::EngineSettings s;
  s.dt = 1e-6;
  s.skin = 2e-6;
  engine::World w(s, 1, {contact::ContactModel{p, 0.0}}, {0});
  const double r = 1e-4;
  for (int k = 0; k < 6; ++k) w.add_particle(k, {0.0, 0.0, k * (2 * r - 1e-7)}, r, 2500.0, 0);
  // No rotation, so the contact-point velocity is exactly the prescribed sliding velocity.
  for (auto& inertia : w.particles.inertia) inertia = 1e30;
  std::vector<double> last(5, 0.0);
  for (int step = 0; step < 400; ++step) {
    // Keep the column in contact normally: reset z and vz (a test rig, not physics).
    for (std::size_t k = 0; k < 6; ++k) {
      w.particles.x[k].z = static_cast<double>(k) * (2 * r - 1e-7);
      w.particles.v[k] = {0.01 * static_cast<double>(k), 0.0, 0.0};
    }
    w.step();
    const auto& c = w.contacts();
    std::size_t seen = 0;
    for (std::size_t k = 0; k < c.size(); ++k) {
      if (!c.touching[k] || c.pairs[k].j != c.pairs[k].i + 1) continue;
      const double xi = std::abs(contact::tangential_spring_of(c.state[k]).x);
      EXPECT_GT(xi, last[c.pairs[k].i]) << "spring " << c.pairs[k].i << " lost at step " << step;
      last[c.pairs[k].i] = xi;
      ++seen;
    }
    EXPECT_EQ(seen, 5u);
  }
  EXPECT_GT(w.rebuilds(), 5); // the list was rebuilt while the contacts stayed closed
}

namespace {
template <std::size_t I = 0> void expect_fresh_states_are_zero_words() {
  if constexpr (I < std::variant_size_v<contact::Law>) {
    using State = typename std::variant_alternative_t<I, contact::Law>::Law::State;
    const State fresh{};
    const contact::StateSlot zero{};
    EXPECT_EQ(std::memcmp(&fresh, zero.data(), sizeof(State)), 0) << "law " << I;
    expect_fresh_states_are_zero_words<I + 1>();
  }
}
} // namespace

TEST(LawStateArray, AFreshStateOfEveryLawIsAllZeroWords) {
  // The engine's slots carry no law tag: a zeroed slot must be a fresh history of any law.
  expect_fresh_states_are_zero_words();
}

TEST(LawStateArray, SlotsAreAsWideAsTheLargestStateOfTheLaws) {
  contact::HertzMindlin::Params hm;
  contact::Storakers::Params st;
  engine::EngineSettings s;
  s.dt = 1e-6;
  const engine::World alone(s, 1, {contact::ContactModel{hm, 0.0}}, {0});
  EXPECT_EQ(alone.contacts().state.words(), 3u); // the spring only
  const engine::World mixed(s, 2, {contact::ContactModel{hm, 0.0}, contact::ContactModel{st, 0.0}},
                            {0, 1, 1, 0});
  EXPECT_EQ(mixed.contacts().state.words(), sizeof(contact::Storakers::State) / sizeof(double));
}

TEST(ContactStore, RenumberTurnsOnlyTheSpringOfAPairWhoseEndsSwap) {
  engine::ContactStore store;
  store.state.set_words(4); // a spring and one scalar (Luding's largest overlap)
  store.rebuild({{0, 1}, {1, 2}}, 3);
  for (std::size_t k = 0; k < 2; ++k) {
    const double v = static_cast<double>(k + 1);
    contact::store_state(store.state[k], contact::Luding::State{{v, 2 * v, 3 * v}, 10 * v});
  }
  // Particle 0 becomes 2 and 2 becomes 0: (0,1) -> (1,2) seen from the other end, (1,2) -> (0,1).
  store.renumber({2, 1, 0});
  ASSERT_EQ(store.size(), 2u);
  const auto first = contact::load_state<contact::Luding::State>(store.state[0]);
  const auto second = contact::load_state<contact::Luding::State>(store.state[1]);
  EXPECT_EQ(first.xi, (Vec3{-2.0, -4.0, -6.0})); // was (1,2)
  EXPECT_EQ(first.delta_max, 20.0);
  EXPECT_EQ(second.xi, (Vec3{-1.0, -2.0, -3.0})); // was (0,1)
  EXPECT_EQ(second.delta_max, 10.0);
}

TEST(ContactStore, RenumberDropsThePairsOfRemovedParticlesAndKeepsTheOthersTouchFlags) {
  engine::ContactStore store;
  store.state.set_words(4);
  store.rebuild({{0, 1}, {0, 3}, {1, 2}, {2, 3}}, 4);
  for (std::size_t k = 0; k < 4; ++k) {
    const double v = static_cast<double>(k + 1);
    contact::store_state(store.state[k], contact::Luding::State{{v, 0.0, 0.0}, 10 * v});
  }
  store.touching = {1, 0, 1, 1};
  // Particle 1 is removed; 0 -> 2, 2 -> 0, 3 -> 1: (0,3) -> (1,2) swapped, (2,3) -> (0,1).
  const std::uint32_t gone = engine::ContactStore::kRemoved;
  store.renumber({2, gone, 0, 1});
  ASSERT_EQ(store.size(), 2u);
  EXPECT_EQ(store.pairs[0], (engine::PairIndex{0, 1}));
  EXPECT_EQ(store.pairs[1], (engine::PairIndex{1, 2}));
  EXPECT_EQ(store.touching, (std::vector<std::uint8_t>{1, 0}));
  EXPECT_EQ(contact::load_state<contact::Luding::State>(store.state[0]).delta_max, 40.0);
  const auto swapped = contact::load_state<contact::Luding::State>(store.state[1]);
  EXPECT_EQ(swapped.delta_max, 20.0);
  EXPECT_EQ(swapped.xi, (Vec3{-2.0, 0.0, 0.0}));
  // The next build carries the histories on from the re-numbered list.
  store.rebuild({{0, 1}, {1, 2}}, 3);
  EXPECT_EQ(contact::load_state<contact::Luding::State>(store.state[0]).delta_max, 40.0);
  EXPECT_EQ(store.touching, (std::vector<std::uint8_t>{1, 0}));
}

} // namespace tamp_tests::unit_contact_store_test
