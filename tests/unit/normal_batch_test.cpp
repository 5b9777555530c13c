// The batched normal parts (engine/normal_batch.hpp) against the laws' own evaluate(): for random
// contacts on every branch of a law, every output must have the law's bits.
#include <gtest/gtest.h>

#include "contact/luding.hpp"
#include "core/rng.hpp"
#include "engine/normal_batch.hpp"
#include "support/same_bits.hpp"

using namespace tamp;
using contact::Luding;
using test::same_bits;

namespace {

// What the law passes to its spring: the engine's batch takes these (world_batched_pairs.cpp).
struct SpringInputs {
  double kt = 0, ct = 0, limit = 0;
};
struct RecordSpring {
  SpringInputs* out;
  contact::TangentialResult operator()(const Vec3& xi, const Vec3&, const Vec3&, double, double kt,
                                       double ct, double limit, contact::CoulombLimit) const {
    *out = {kt, ct, limit};
    return {Vec3{}, xi};
  }
};

Luding::Params luding(contact::DampingStiffness damping, bool hardens) {
  Luding::Params p;
  p.k1 = 1.0e4;
  p.k2_max = hardens ? 5.0e4 : p.k1;
  p.kc = 2.0e3;
  p.phi_f = 0.05;
  p.f0 = -1.0e-4;
  p.beta = 0.3;
  p.friction = 0.5;
  p.damping = damping;
  return p;
}

// Which branch of Luding's eq. 6 contact q is on, from the law's own numbers.
enum Branch { kVirgin, kElastic, kAdhesive, kHardened };

void check_luding(const Luding::Params& p, std::uint64_t seed) {
  Rng rng(seed);
  engine::PairBatch b;
  b.size = 61; // not a multiple of any vector width: the remainder loop too
  std::vector<Luding::State> states(b.size);
  std::vector<contact::Kinematics> kins(b.size);
  for (std::size_t q = 0; q < b.size; ++q) {
    contact::Kinematics& k = kins[q];
    k.r_eff = rng.uniform(1e-4, 5e-4);
    k.m_eff = rng.uniform(1e-7, 1e-6);
    const double reach = 0.1 * k.r_eff; // past delta*_max = 5/4 phi_f 2R* = 0.125 R* for some
    k.overlap = rng.uniform(0.0, reach);
    k.overlap_rate = rng.uniform(-0.05, 0.05);
    k.normal = {0, 0, 1};
    k.dt = 1e-6;
    // fresh, below the overlap (virgin loading), or above it (un/reloading or adhesive)
    const double kind = rng.uniform();
    states[q].delta_max =
        kind < 0.15 ? 0.0 : rng.uniform(0.0, kind < 0.4 ? k.overlap : 2.0 * reach);
    b.overlap[q] = k.overlap, b.overlap_rate[q] = k.overlap_rate;
    b.r_eff[q] = k.r_eff, b.m_eff[q] = k.m_eff;
    b.history[q] = states[q].delta_max;
  }
  engine::evaluate_luding_normal_batch(p, b);
  int branches[4] = {};
  for (std::size_t q = 0; q < b.size; ++q) {
    SpringInputs in;
    const auto [f, next] = contact::evaluate(p, states[q], kins[q], RecordSpring{&in});
    const double got[] = {b.fn[q], b.kt[q], b.ct[q], b.limit[q], b.history[q]};
    const double want[] = {f.normal, in.kt, in.ct, in.limit, next.delta_max};
    for (std::size_t v = 0; v < std::size(got); ++v)
      EXPECT_TRUE(same_bits(got[v], want[v]))
          << "contact " << q << " output " << v << ": " << got[v] << " vs " << want[v];
    const double branch_k = f.stiffness;
    ++branches[branch_k == p.k1 ? kVirgin : branch_k == p.kc ? kAdhesive : kElastic];
    const double star = p.k2_max / (p.k2_max - p.k1) * p.phi_f * 2.0 * kins[q].r_eff;
    branches[kHardened] += p.k2_max > p.k1 && next.delta_max >= star ? 1 : 0;
  }
  EXPECT_GT(branches[kVirgin], 0) << "no virgin loading drawn";
  if (p.k2_max == p.k1) return; // k2 = k1: every contact is on the virgin line
  EXPECT_GT(branches[kElastic], 0) << "no un/reloading drawn";
  EXPECT_GT(branches[kAdhesive], 0) << "no adhesive branch drawn";
  EXPECT_GT(branches[kHardened], 0) << "no contact past delta*_max drawn";
}

} // namespace

TEST(NormalBatch, LudingGivesTheLawsBitsOnEveryBranch) {
  for (const bool hardens : {true, false}) {
    check_luding(luding(contact::DampingStiffness::k1, hardens), 21);
    check_luding(luding(contact::DampingStiffness::branch, hardens), 22);
  }
}
