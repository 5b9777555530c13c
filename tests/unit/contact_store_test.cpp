// Contact history survives neighbour-list rebuilds; the per-particle contact lists are complete.
#include <gtest/gtest.h>

#include "contact/effective.hpp"
#include "engine/contact_store.hpp"
#include "engine/world.hpp"

using namespace tamp;

TEST(ContactStore, RebuildCarriesHistoryOfSurvivingPairs) {
  engine::ContactStore store;
  store.rebuild({{0, 1}, {0, 3}, {1, 2}, {2, 3}}, 4);
  for (std::size_t k = 0; k < store.size(); ++k) {
    store.state[k] = contact::HertzMindlin::State{{static_cast<double>(k + 1), 0.0, 0.0}};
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
