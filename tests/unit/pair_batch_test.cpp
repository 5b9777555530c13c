// The batched Hertz-Mindlin kernel against the law's own function: for random contacts (sticking,
// sliding, fresh and rotated springs, approaching and separating), both Coulomb limits and the
// tensile clip, every output must have the scalar path's bits.
#include <gtest/gtest.h>
#include <limits>

#include "contact/effective.hpp"
#include "contact/hertz_mindlin.hpp"
#include "contact/rolling/constant_torque.hpp"
#include "core/rng.hpp"
#include "engine/pair_batch.hpp"
#include "support/same_bits.hpp"
#include "support/vector_state.hpp"

namespace tamp_tests::unit_pair_batch_test {

using namespace tamp;
using contact::HertzMindlin;
using test::same_bits;
using test::upper_vector_state_clean;

namespace {

struct Contact {
  Vec3 d, vi, vj, wi, wj, xi;
  double ri, rj, mi, mj;
};

Contact random_contact(Rng& rng) {
  Contact c;
  c.ri = rng.uniform(2e-4, 6e-4);
  c.rj = rng.uniform(2e-4, 6e-4);
  c.mi = rng.uniform(1e-7, 1e-6);
  c.mj = rng.uniform(1e-7, 1e-6);
  const Vec3 dir{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
  const double dist = (c.ri + c.rj) * (1.0 - rng.uniform(0.0, 0.05));
  c.d = dir * (dist / norm(dir));
  auto vec = [&](double s) {
    return Vec3{rng.uniform(-s, s), rng.uniform(-s, s), rng.uniform(-s, s)};
  };
  c.vi = vec(0.1), c.vj = vec(0.1), c.wi = vec(200.0), c.wj = vec(200.0);
  const double kind = rng.uniform();
  c.xi = kind < 0.2 ? Vec3{} : vec(kind < 0.6 ? 1e-7 : 2e-5); // fresh, sticking, sliding
  return c;
}

// The engine's scalar path (World::compute_pair_forces) for one contact.
struct Reference {
  Vec3 force_on_j, torque_i, torque_j, xi;
  double fn, ratio;
};

Reference scalar_path(const HertzMindlin::Params& p, const Contact& c, double dt) {
  const double rsum = c.ri + c.rj;
  const double dist = std::sqrt(norm2(c.d));
  const Vec3 n = c.d * (1.0 / dist);
  const double overlap = rsum - dist;
  const Vec3 arm_i = (c.ri - 0.5 * overlap) * n;
  const Vec3 arm_j = -(c.rj - 0.5 * overlap) * n;
  const Vec3 v_rel = (c.vj + cross(c.wj, arm_j)) - (c.vi + cross(c.wi, arm_i));
  const double vn = dot(v_rel, n);
  contact::Kinematics kin;
  kin.overlap = overlap;
  kin.overlap_rate = -vn;
  kin.normal = n;
  kin.v_tangential = v_rel - vn * n;
  kin.r_eff = c.ri * c.rj / rsum;
  kin.m_eff = c.mi * c.mj / (c.mi + c.mj);
  kin.dt = dt;
  const auto [f, next] = contact::evaluate(p, HertzMindlin::State{c.xi}, kin);
  Reference r;
  r.force_on_j = f.normal * n + f.tangential;
  r.fn = f.normal;
  r.xi = next.xi;
  r.torque_i = cross(arm_i, -r.force_on_j) + contact::rolling_torque(0.0, 0, 0, {}, 0, dt);
  r.torque_j = cross(arm_j, r.force_on_j) + contact::rolling_torque(0.0, 0, 0, {}, 0, dt);
  r.ratio = overlap / kin.r_eff;
  return r;
}

void check_batch(const HertzMindlin::Params& p, std::uint64_t seed) {
  Rng rng(seed);
  const double dt = 2.5e-6;
  engine::PairBatch b;
  std::vector<Contact> contacts;
  b.size = 53; // not a multiple of any vector width: the remainder loop too
  for (std::size_t q = 0; q < b.size; ++q) {
    const Contact c = random_contact(rng);
    contacts.push_back(c);
    b.dx[q] = c.d.x, b.dy[q] = c.d.y, b.dz[q] = c.d.z;
    b.ri[q] = c.ri, b.rj[q] = c.rj, b.mi[q] = c.mi, b.mj[q] = c.mj;
    b.vix[q] = c.vi.x, b.viy[q] = c.vi.y, b.viz[q] = c.vi.z;
    b.vjx[q] = c.vj.x, b.vjy[q] = c.vj.y, b.vjz[q] = c.vj.z;
    b.wix[q] = c.wi.x, b.wiy[q] = c.wi.y, b.wiz[q] = c.wi.z;
    b.wjx[q] = c.wj.x, b.wjy[q] = c.wj.y, b.wjz[q] = c.wj.z;
    b.xix[q] = c.xi.x, b.xiy[q] = c.xi.y, b.xiz[q] = c.xi.z;
  }
  // The lanes up to the next multiple of 8 (PairBatch::lanes()) are computed too: whatever they
  // hold must not reach the contacts' results, and no lane past them is written.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ASSERT_EQ(b.lanes(), 56u);
  for (std::size_t q = b.size; q < b.lanes(); ++q) {
    for (double* in : {b.dx, b.dy, b.dz, b.vix, b.viy, b.viz, b.wix, b.wiy, b.wiz, b.xix})
      in[q] = nan;
    b.ri[q] = 0.0, b.rj[q] = -1e300, b.mi[q] = 0.0, b.mj[q] = 1e300;
  }
  for (std::size_t q = b.lanes(); q < engine::PairBatch::kCapacity; ++q) b.fx[q] = 123.0;
  engine::evaluate_hertz_mindlin_batch(p, dt, b);
  EXPECT_TRUE(upper_vector_state_clean());
  for (std::size_t q = b.lanes(); q < engine::PairBatch::kCapacity; ++q)
    EXPECT_EQ(b.fx[q], 123.0) << "lane " << q << " is past the last vector: not written";
  int sliding = 0;
  for (std::size_t q = 0; q < b.size; ++q) {
    const Reference r = scalar_path(p, contacts[q], dt);
    const double got[] = {b.fx[q],  b.fy[q],  b.fz[q],  b.fn[q],           b.tix[q],
                          b.tiy[q], b.tiz[q], b.tjx[q], b.tjy[q],          b.tjz[q],
                          b.ox[q],  b.oy[q],  b.oz[q],  b.overlap_ratio[q]};
    const double want[] = {r.force_on_j.x, r.force_on_j.y, r.force_on_j.z, r.fn,
                           r.torque_i.x,   r.torque_i.y,   r.torque_i.z,   r.torque_j.x,
                           r.torque_j.y,   r.torque_j.z,   r.xi.x,         r.xi.y,
                           r.xi.z,         r.ratio};
    for (std::size_t v = 0; v < std::size(got); ++v)
      EXPECT_TRUE(same_bits(got[v], want[v]))
          << "contact " << q << " output " << v << ": " << got[v] << " vs " << want[v];
    // Sliding contacts end with their spring at the Coulomb limit.
    sliding += norm(r.xi) < norm(contacts[q].xi + Vec3{1e-12, 0, 0}) * 0.99 ? 1 : 0;
  }
  EXPECT_GT(sliding, 0) << "no sliding contact drawn: the test would miss that branch";
}

HertzMindlin::Params law(contact::CoulombLimit limit, bool clip) {
  const contact::ElasticMaterial glass{1.0e8, 0.3, 2500.0};
  HertzMindlin::Params p;
  p.e_eff = contact::effective_youngs_modulus(glass, glass);
  p.g_eff = contact::effective_shear_modulus(glass, glass);
  p.beta = contact::damping_beta(0.5);
  p.friction = 0.5;
  p.coulomb_limit = limit;
  p.clip_tensile = clip;
  return p;
}

} // namespace

TEST(PairBatch, GivesTheScalarPathsBitsWithEitherCoulombLimit) {
  for (const bool clip : {false, true}) {
    check_batch(law(contact::CoulombLimit::total, clip), 11);
    check_batch(law(contact::CoulombLimit::spring, clip), 12);
  }
}

TEST(PairBatch, AnEmptyBatchWritesNothing) {
  engine::PairBatch b;
  b.size = 0;
  b.fx[0] = 123.0;
  engine::evaluate_hertz_mindlin_batch(law(contact::CoulombLimit::total, false), 1e-6, b);
  EXPECT_EQ(b.fx[0], 123.0);
}

// Rolling friction added to a batch's torques: contact::rolling_torque()'s bits at both ends, on
// rolling, resting (no spin), unloaded (fn <= 0) and capped (the spin's own limit) contacts.
TEST(PairBatch, RollingTorquesGiveRollingTorquesBits) {
  Rng rng(21);
  const double mu_r = 0.01, dt = 2.5e-6;
  engine::PairBatch b;
  b.size = 45;
  struct End {
    Vec3 w, t;
    double r, inertia;
  };
  std::vector<End> ends_i, ends_j;
  std::vector<double> fns;
  int capped = 0, rolling = 0;
  auto draw_end = [&] {
    End e;
    const double kind = rng.uniform();
    const double spin = kind < 0.3 ? 1e-3 : 200.0; // slow ends are capped by their spin
    e.w = kind < 0.1
              ? Vec3{}
              : Vec3{rng.uniform(-spin, spin), rng.uniform(-spin, spin), rng.uniform(-spin, spin)};
    e.t = {rng.uniform(-1e-6, 1e-6), rng.uniform(-1e-6, 1e-6), rng.uniform(-1e-6, 1e-6)};
    e.r = rng.uniform(2e-4, 6e-4);
    e.inertia = 0.4 * rng.uniform(1e-7, 1e-6) * e.r * e.r;
    return e;
  };
  for (std::size_t q = 0; q < b.size; ++q) {
    const End ei = draw_end(), ej = draw_end();
    const double u = rng.uniform();
    const double fn = u < 0.1 ? 0.0 : u < 0.2 ? -1e-3 : rng.uniform(1e-4, 1.0);
    ends_i.push_back(ei), ends_j.push_back(ej), fns.push_back(fn);
    b.fn[q] = fn;
    b.wix[q] = ei.w.x, b.wiy[q] = ei.w.y, b.wiz[q] = ei.w.z;
    b.wjx[q] = ej.w.x, b.wjy[q] = ej.w.y, b.wjz[q] = ej.w.z;
    b.tix[q] = ei.t.x, b.tiy[q] = ei.t.y, b.tiz[q] = ei.t.z;
    b.tjx[q] = ej.t.x, b.tjy[q] = ej.t.y, b.tjz[q] = ej.t.z;
    b.ri[q] = ei.r, b.rj[q] = ej.r, b.inertia_i[q] = ei.inertia, b.inertia_j[q] = ej.inertia;
  }
  engine::add_rolling_torques_batch(mu_r, dt, b);
  EXPECT_TRUE(upper_vector_state_clean());
  for (std::size_t q = 0; q < b.size; ++q) {
    const Vec3 ti = ends_i[q].t + contact::rolling_torque(mu_r, fns[q], ends_i[q].r, ends_i[q].w,
                                                          ends_i[q].inertia, dt);
    const Vec3 tj = ends_j[q].t + contact::rolling_torque(mu_r, fns[q], ends_j[q].r, ends_j[q].w,
                                                          ends_j[q].inertia, dt);
    const double got[] = {b.tix[q], b.tiy[q], b.tiz[q], b.tjx[q], b.tjy[q], b.tjz[q]};
    const double want[] = {ti.x, ti.y, ti.z, tj.x, tj.y, tj.z};
    for (std::size_t v = 0; v < std::size(got); ++v)
      EXPECT_TRUE(same_bits(got[v], want[v]))
          << "contact " << q << " output " << v << ": " << got[v] << " vs " << want[v];
    const double w = norm(ends_i[q].w);
    if (fns[q] > 0.0 && w > 0.0) {
      ++rolling;
      capped += ends_i[q].inertia * w / dt < mu_r * fns[q] * ends_i[q].r ? 1 : 0;
    }
  }
  EXPECT_GT(rolling, 10);
  EXPECT_GT(capped, 0) << "no end capped by its spin: the test would miss that branch";
}

} // namespace tamp_tests::unit_pair_batch_test
