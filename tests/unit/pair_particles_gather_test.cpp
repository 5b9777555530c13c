// The gather of the touching pairs' particle data into the batch
// (engine/pair_particles_gather.hpp): eight at a time fills the lanes one at a time fills, with the
// same bits, for every count of pairs 0-64, slots anywhere in the list, with and without the
// springs and for two widths of the pairs' States; it leaves the lanes past the count as they were,
// and returns with the vector registers' upper halves clean.
#include <cstddef>
#include <cstring>
#include <gtest/gtest.h>
#include <random>
#include <vector>

#include "engine/avx512.hpp"
#include "engine/pair_particles_gather.hpp"
#include "support/vector_state.hpp"

namespace tamp_tests::unit_pair_particles_gather_test {

using namespace tamp;
using namespace tamp::engine;
using test::upper_vector_state_clean;

namespace {

// The batch's members this gather writes, and those it must leave alone.
using Member = double (PairBatch::*)[PairBatch::kCapacity];
constexpr Member kParticleData[] = {
    &PairBatch::mi,  &PairBatch::mj,  &PairBatch::vix, &PairBatch::viy, &PairBatch::viz,
    &PairBatch::vjx, &PairBatch::vjy, &PairBatch::vjz, &PairBatch::wix, &PairBatch::wiy,
    &PairBatch::wiz, &PairBatch::wjx, &PairBatch::wjy, &PairBatch::wjz};
constexpr Member kSpring[] = {&PairBatch::xix, &PairBatch::xiy, &PairBatch::xiz};
constexpr Member kOthers[] = {&PairBatch::dx, &PairBatch::ri, &PairBatch::fx, &PairBatch::ox};

struct Scene {
  ParticleStore p;
  ContactStore c;
};

// 50 spheres with random velocities, spins and masses, every pair a candidate, every State word
// drawn (`words` per State).
Scene scene(unsigned seed, std::size_t words) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Scene s;
  const std::size_t n = 50;
  for (std::size_t i = 0; i < n; ++i) {
    s.p.add(static_cast<std::int64_t>(i), {u(rng), u(rng), u(rng)}, 0.5 + 0.4 * u(rng),
            1000.0 * (2.0 + u(rng)), 0);
    s.p.v[i] = {u(rng), u(rng), u(rng)};
    s.p.omega[i] = {1e3 * u(rng), 1e3 * u(rng), 1e3 * u(rng)};
  }
  std::vector<PairIndex> pairs;
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t j = i + 1; j < n; ++j) pairs.push_back({i, j});
  s.c.state.set_words(words);
  s.c.rebuild(pairs, n);
  for (std::size_t k = 0; k < s.c.size(); ++k)
    for (std::size_t w = 0; w < words; ++w) s.c.state[k][w] = 1e-6 * u(rng);
  return s;
}

// A batch whose every lane of every member holds a value no particle has.
PairBatch marked_batch() {
  PairBatch b;
  for (const auto& list : {std::vector<Member>(std::begin(kParticleData), std::end(kParticleData)),
                           std::vector<Member>(std::begin(kSpring), std::end(kSpring)),
                           std::vector<Member>(std::begin(kOthers), std::end(kOthers))})
    for (const Member m : list)
      for (std::size_t q = 0; q < PairBatch::kCapacity; ++q) (b.*m)[q] = -7.0 - double(q);
  return b;
}

bool same_lane(const PairBatch& a, const PairBatch& b, Member m, std::size_t q) {
  return std::memcmp(&(a.*m)[q], &(b.*m)[q], sizeof(double)) == 0;
}

} // namespace

TEST(PairParticlesGather, EightAtATimeFillsWhatOneAtATimeDoes) {
  if (!avx512_available()) GTEST_SKIP() << "no AVX-512 on this machine";
  std::size_t compared = 0;
  for (const std::size_t words : {std::size_t{3}, std::size_t{11}}) {
    const Scene s = scene(static_cast<unsigned>(words), words);
    std::mt19937 rng(5);
    for (const bool spring : {false, true})
      for (std::size_t n = 0; n <= PairBatch::kCapacity; ++n) {
        // n slots in increasing order, anywhere in the list (as the scan lists them).
        std::uint32_t slot[PairBatch::kCapacity];
        std::uniform_int_distribution<std::uint32_t> step(1, 37);
        std::uint32_t k = step(rng) % 5;
        for (std::size_t q = 0; q < n; ++q, k += step(rng))
          slot[q] = k % static_cast<std::uint32_t>(s.c.size());
        PairBatch one = marked_batch(), eight = marked_batch();
        const PairBatch before = marked_batch();
        gather_pair_particles_one_by_one(s.c, s.p, slot, n, spring, one);
        gather_pair_particles_by_eight(s.c, s.p, slot, n, spring, eight);
        EXPECT_TRUE(upper_vector_state_clean()) << n;
        for (std::size_t q = 0; q < PairBatch::kCapacity; ++q) {
          for (const Member m : kParticleData) {
            EXPECT_TRUE(same_lane(one, eight, m, q)) << "n " << n << " lane " << q;
            EXPECT_EQ(q >= n, same_lane(eight, before, m, q)) << "n " << n << " lane " << q;
          }
          for (const Member m : kSpring) {
            EXPECT_TRUE(same_lane(one, eight, m, q)) << "spring, n " << n << " lane " << q;
            EXPECT_EQ(q >= n || !spring, same_lane(eight, before, m, q)) << "n " << n;
          }
          for (const Member m : kOthers) EXPECT_TRUE(same_lane(eight, before, m, q));
        }
        // And the values are the particles' own (one at a time is the reference).
        for (std::size_t q = 0; q < n; ++q) {
          const PairIndex pair = s.c.pairs[slot[q]];
          EXPECT_EQ(one.mj[q], s.p.mass[pair.j]);
          EXPECT_EQ(one.viy[q], s.p.v[pair.i].y);
          EXPECT_EQ(one.wjz[q], s.p.omega[pair.j].z);
          if (spring) {
            EXPECT_EQ(one.xiz[q], s.c.state[slot[q]][2]);
          }
          ++compared;
        }
      }
  }
  EXPECT_GT(compared, 4000u);
}

} // namespace tamp_tests::unit_pair_particles_gather_test
