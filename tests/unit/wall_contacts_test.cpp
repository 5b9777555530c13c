// A wall's entries: the contacts of the particles that stay listed survive a new list, a touching
// particle is never dropped, and re-numbered particles keep their contacts.
#include <gtest/gtest.h>

#include "engine/wall_contacts.hpp"

namespace tamp_tests::unit_wall_contacts_test {

using namespace tamp;

namespace {
// Entries for `particles`, each touching, with its spring x, force z and normal force set to the
// particle's number + 1.
engine::WallContacts touching_entries(const std::vector<std::uint32_t>& particles) {
  engine::WallContacts wc;
  wc.state.set_words(3);
  wc.rebuild(particles, false);
  for (std::size_t e = 0; e < wc.size(); ++e) {
    const double v = wc.particle[e] + 1.0;
    wc.touching[e] = 1;
    wc.state[e][0] = v;
    wc.force_on_wall[e] = {0.0, 0.0, v};
    wc.normal_force[e] = v;
    wc.stiffness[e] = 2 * v;
  }
  return wc;
}
} // namespace

TEST(WallContacts, ANewListCarriesTheContactsOfParticlesInBoth) {
  engine::WallContacts wc = touching_entries({2, 5, 9});
  wc.open(0); // particle 2 has come apart: it may leave the list
  wc.rebuild({1, 5, 7}, false);
  ASSERT_EQ(wc.particle, (std::vector<std::uint32_t>{1, 5, 7, 9})); // 9 still touches: kept
  EXPECT_EQ(wc.touching, (std::vector<std::uint8_t>{0, 1, 0, 1}));
  EXPECT_EQ(wc.state[1][0], 6.0);
  EXPECT_EQ(wc.state[3][0], 10.0);
  EXPECT_EQ(wc.state[0][0], 0.0); // new entries are fresh
  EXPECT_EQ(wc.state[2][0], 0.0);
  EXPECT_EQ(wc.force_on_wall[1].z, 6.0);
  EXPECT_EQ(wc.stiffness[3], 20.0);
  EXPECT_EQ(wc.normal_force[2], 0.0);
  EXPECT_EQ(wc.entry_of(7), 2u);
  EXPECT_EQ(wc.entry_of(2), engine::WallContacts::kNone);
}

TEST(WallContacts, RenumberedParticlesKeepTheirContactsInOrder) {
  engine::WallContacts wc = touching_entries({0, 3, 4});
  // 0 -> 4, 3 removed, 4 -> 1.
  const auto none = engine::WallContacts::kNone;
  wc.renumber({4, 0, 2, none, 1});
  ASSERT_EQ(wc.particle, (std::vector<std::uint32_t>{1, 4}));
  EXPECT_EQ(wc.state[0][0], 5.0); // old particle 4
  EXPECT_EQ(wc.state[1][0], 1.0); // old particle 0
  EXPECT_EQ(wc.normal_force[0], 5.0);
  EXPECT_EQ(wc.touching, (std::vector<std::uint8_t>{1, 1}));
}

} // namespace tamp_tests::unit_wall_contacts_test
