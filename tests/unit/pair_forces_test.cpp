// World::pair_forces, the pairs' forces the outputs report: evaluated at the present state without
// changing it (the stepping no longer stores them, engine/contact_store.hpp).
#include <gtest/gtest.h>

#include "contact/hertz_mindlin.hpp"
#include "engine/world.hpp"

namespace tamp_tests::unit_pair_forces_test {

using namespace tamp;

namespace {

// Three spheres in a row along x, pressed together and the last one sliding along y. Without
// damping (beta = 0) a contact's force depends on its overlap and spring only, so the forces of
// the present state are those of the step just made.
engine::World row_of_three(bool reference_paths) {
  contact::HertzMindlin::Params hm;
  hm.e_eff = 5.5e7, hm.g_eff = 2.2e7, hm.beta = 0.0, hm.friction = 0.5;
  engine::EngineSettings s{1e-7, {0.0, 0.0, 0.0}, 1e-5};
  engine::World w(s, 1, {contact::ContactModel{hm, 0.0}}, {0});
  w.use_reference_paths(reference_paths);
  const double r = 5e-4;
  w.add_particle(1, {0.0, 0.0, 0.0}, r, 2500.0, 0);
  w.add_particle(2, {2 * r - 2e-6, 0.0, 0.0}, r, 2500.0, 0);
  w.add_particle(3, {4 * r - 5e-6, 0.0, 0.0}, r, 2500.0, 0);
  w.particles.v[2] = {0.0, 0.01, 0.0};
  for (int k = 0; k < 20; ++k) w.step();
  return w;
}

} // namespace

TEST(PairForces, AreTheLastStepsForcesWithoutDampingAndChangeNothing) {
  engine::World w = row_of_three(false);
  engine::World untouched = row_of_three(false);
  ASSERT_EQ(w.touching_pairs(), 2u);
  const engine::World::PairForces f = w.pair_forces();
  ASSERT_EQ(f.force_on_j.size(), w.contacts().size());
  const auto& p = w.particles;
  // Particle 1 (slot 0) has one contact and no weight: its force is minus that pair's force on j,
  // the normal part bit for bit (it depends on the overlap only), the spring's to round-off (it
  // is turned into the same tangent plane again).
  std::size_t pair01 = w.contacts().size();
  for (std::size_t k = 0; k < w.contacts().size(); ++k)
    if (w.contacts().pairs[k].i == 0 && w.contacts().pairs[k].j == 1) pair01 = k;
  ASSERT_LT(pair01, w.contacts().size());
  EXPECT_EQ(-f.force_on_j[pair01].x, p.force[0].x);
  EXPECT_GT(f.normal_force[pair01], 0.0);
  // (the normal turns a little as the sliding sphere drags the middle one sideways)
  EXPECT_NEAR(f.normal_force[pair01], -p.force[0].x, 1e-8 * f.normal_force[pair01]);
  // Particle 3 slides: its pair pulls it back along y.
  double slide = 0.0;
  for (std::size_t k = 0; k < w.contacts().size(); ++k)
    if (w.contacts().pairs[k].j == 2) slide = f.force_on_j[k].y;
  EXPECT_LT(slide, 0.0);
  EXPECT_NEAR(slide, p.force[2].y, 1e-12 * std::abs(slide));
  // Nothing changed: the next steps are the same bits as those of a world never asked.
  for (int k = 0; k < 5; ++k) w.step(), untouched.step();
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(p.x[i].x, untouched.particles.x[i].x);
    EXPECT_EQ(p.v[i].y, untouched.particles.v[i].y);
    EXPECT_EQ(p.force[i].x, untouched.particles.force[i].x);
  }
}

TEST(PairForces, AreTheSameOnTheReferenceAndTheBatchedPaths) {
  const engine::World batched = row_of_three(false);
  const engine::World reference = row_of_three(true);
  const auto a = batched.pair_forces(), b = reference.pair_forces();
  ASSERT_EQ(a.force_on_j.size(), b.force_on_j.size());
  for (std::size_t k = 0; k < a.force_on_j.size(); ++k) {
    EXPECT_EQ(a.normal_force[k], b.normal_force[k]);
    EXPECT_EQ(a.force_on_j[k].x, b.force_on_j[k].x);
    EXPECT_EQ(a.force_on_j[k].y, b.force_on_j[k].y);
  }
}

} // namespace tamp_tests::unit_pair_forces_test
