// The batched normal parts (engine/normal_batch.hpp) against the laws' own evaluate(): for random
// contacts on every branch of a law, every output must have the law's bits.
#include <gtest/gtest.h>
#include <initializer_list>
#include <vector>

#include "contact/eepa.hpp"
#include "contact/luding.hpp"
#include "contact/so_equilibrium.hpp"
#include "contact/storakers.hpp"
#include "contact/tabulated.hpp"
#include "core/rng.hpp"
#include "engine/normal_batch.hpp"
#include "support/same_bits.hpp"
#include "support/vector_state.hpp"

namespace tamp_tests::unit_normal_batch_test {

using namespace tamp;
using contact::Eepa;
using contact::Luding;
using contact::SoEquilibrium;
using contact::Storakers;
using contact::Tabulated;
using test::same_bits;
using test::upper_vector_state_clean;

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

// 61 contacts (not a multiple of any vector width: the remainder loop too): the batch, and each
// contact's State and the Kinematics its law's evaluate() sees.
template <class State> struct Draw {
  engine::PairBatch b;
  std::vector<State> states;
  std::vector<contact::Kinematics> kins;
  Draw() : states(61), kins(61) { b.size = 61; }
};

// A contact's kinematics, R* and m* drawn from the given ranges, and an overlap rate; the caller
// draws the overlap.
contact::Kinematics draw_kinematics(Rng& rng, double r_lo, double r_hi, double m_lo, double m_hi,
                                    double dt) {
  contact::Kinematics k;
  k.r_eff = rng.uniform(r_lo, r_hi);
  k.m_eff = rng.uniform(m_lo, m_hi);
  k.overlap_rate = rng.uniform(-0.05, 0.05);
  k.normal = {0, 0, 1};
  k.dt = dt;
  return k;
}

// What the kinematics kernel leaves in the batch for contact q.
void put_kinematics(engine::PairBatch& b, std::size_t q, const contact::Kinematics& k) {
  b.overlap[q] = k.overlap, b.overlap_rate[q] = k.overlap_rate;
  b.r_eff[q] = k.r_eff, b.m_eff[q] = k.m_eff;
}

// Each contact of `draw`: its kinematics (R* 0.1-0.5 mm, m* 0.1-1 mg, dt 1 us) drawn, then
// `draw_contact(q, kinematics, state)` draws its State and overlap and sets the batch's history
// values; the kinematics go into the batch.
template <class State, class DrawContact>
void draw_contacts(Rng& rng, Draw<State>& draw, DrawContact draw_contact) {
  for (std::size_t q = 0; q < draw.b.size; ++q) {
    contact::Kinematics& k = draw.kins[q];
    k = draw_kinematics(rng, 1e-4, 5e-4, 1e-7, 1e-6, 1e-6);
    draw_contact(q, k, draw.states[q]);
    put_kinematics(draw.b, q, k);
  }
}

// The batch's outputs for contact q (fn, kt, ct, limit, then the law's history values) against
// the law's own, bit for bit.
void expect_the_laws_bits(const engine::PairBatch& b, std::size_t q, const SpringInputs& in,
                          double fn, std::initializer_list<double> history) {
  std::vector<double> got = {b.fn[q], b.kt[q], b.ct[q], b.limit[q]};
  std::vector<double> want = {fn, in.kt, in.ct, in.limit};
  for (std::size_t v = 0; v < history.size(); ++v) got.push_back(b.history[v][q]);
  want.insert(want.end(), history);
  for (std::size_t v = 0; v < got.size(); ++v)
    EXPECT_TRUE(same_bits(got[v], want[v]))
        << "contact " << q << " output " << v << ": " << got[v] << " vs " << want[v];
}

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
  Draw<Luding::State> draw;
  auto& [b, states, kins] = draw;
  draw_contacts(rng, draw, [&](std::size_t q, contact::Kinematics& k, Luding::State& s) {
    const double reach = 0.1 * k.r_eff; // past delta*_max = 5/4 phi_f 2R* = 0.125 R* for some
    k.overlap = rng.uniform(0.0, reach);
    // fresh, below the overlap (virgin loading), or above it (un/reloading or adhesive)
    const double kind = rng.uniform();
    s.delta_max = kind < 0.15 ? 0.0 : rng.uniform(0.0, kind < 0.4 ? k.overlap : 2.0 * reach);
    b.history[0][q] = s.delta_max;
  });
  engine::evaluate_luding_normal_batch(p, b);
  EXPECT_TRUE(upper_vector_state_clean());
  int branches[4] = {};
  for (std::size_t q = 0; q < b.size; ++q) {
    SpringInputs in;
    const auto [f, next] = contact::evaluate(p, states[q], kins[q], RecordSpring{&in});
    expect_the_laws_bits(b, q, in, f.normal, {next.delta_max});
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

// A similarity-form table (seed 004 eq. 2: F ~ h (1 + 2 x^2), a^2 = 2 c^2 R h) of `rows` rows up to
// h = 0.3 R*, unevenly spaced, for the pair R* = 50 um.
Tabulated::Params tabulated(std::size_t rows) {
  auto t = std::make_shared<contact::ContactTable>();
  t->table_radius = 50e-6;
  for (std::size_t k = 0; k < rows; ++k) {
    const double x = 0.3 * std::pow(static_cast<double>(k) / static_cast<double>(rows - 1), 1.5);
    const double h = x * t->table_radius;
    t->overlap.push_back(h);
    t->force.push_back(5.6 * M_PI * 1.43 * 5.8e6 * t->table_radius * h * (1.0 + 2.0 * x * x));
    t->radius.push_back(std::sqrt(2.0 * 1.43 * t->table_radius * h));
  }
  Tabulated::Params p;
  p.table = std::move(t);
  p.e_eff = 3.14e9;
  p.contact_pressure = 2.8 * 5.8e6;
  p.kt = 1e4;
  p.friction = 0.58;
  return p;
}

// Which part of the law contact q is on.
enum TabulatedBranch { kLoading, kPastTheTable, kUnloading, kOpen, kAtHmax };

void check_tabulated(const Tabulated::Params& p, std::uint64_t seed) {
  Rng rng(seed);
  Draw<Tabulated::State> draw;
  auto& [b, states, kins] = draw;
  for (std::size_t q = 0; q < b.size; ++q) {
    contact::Kinematics& k = kins[q];
    k = draw_kinematics(rng, 20e-6, 80e-6, 1e-9, 1e-8, 1e-8); // R* scaled from the table's 50 um
    // a history reached on an earlier loading, at up to 0.4 R* (past the table's 0.3 R*)
    const double kind = rng.uniform();
    Tabulated::State& s = states[q];
    if (kind > 0.15) {
      s.h_max = rng.uniform(0.0, 0.4) * k.r_eff;
      const auto pt = p.table->at(s.h_max / (k.r_eff / p.table->table_radius));
      const double scale = k.r_eff / p.table->table_radius;
      s.f0 = pt.force * scale * scale, s.a0 = pt.radius * scale;
    }
    const double hu_star = 2.0 * p.contact_pressure * s.a0 / p.e_eff;
    // loading past h_max, exactly at it, on the unloading curve, or beyond it (open)
    k.overlap = kind < 0.4    ? s.h_max + rng.uniform(0.0, 0.05) * k.r_eff
                : kind < 0.5  ? s.h_max
                : kind < 0.85 ? s.h_max - rng.uniform() * std::min(hu_star, s.h_max)
                              : std::max(s.h_max - hu_star * rng.uniform(1.0, 1.5), 1e-9);
    if (k.overlap <= 0.0) k.overlap = 1e-9;
    put_kinematics(b, q, k);
    b.history[0][q] = s.h_max, b.history[1][q] = s.f0, b.history[2][q] = s.a0;
  }
  engine::evaluate_tabulated_normal_batch(p, b);
  EXPECT_TRUE(upper_vector_state_clean());
  int branches[5] = {};
  for (std::size_t q = 0; q < b.size; ++q) {
    SpringInputs in;
    const Tabulated::State& s = states[q];
    const auto [f, next] = contact::evaluate(p, s, kins[q], RecordSpring{&in});
    expect_the_laws_bits(b, q, in, f.normal, {next.h_max, next.f0, next.a0});
    const double h = kins[q].overlap, scaled = h / (kins[q].r_eff / p.table->table_radius);
    if (h == s.h_max)
      ++branches[kAtHmax];
    else if (h > s.h_max)
      ++branches[scaled > p.table->overlap.back() ? kPastTheTable : kLoading];
    else
      ++branches[f.normal > 0.0 ? kUnloading : kOpen];
  }
  EXPECT_GT(branches[kLoading], 0) << "no loading within the table drawn";
  EXPECT_GT(branches[kPastTheTable], 0) << "no loading past the table's end drawn";
  EXPECT_GT(branches[kUnloading], 0) << "no contact on the unloading curve drawn";
  EXPECT_GT(branches[kOpen], 0) << "no contact beyond h_u* drawn";
  EXPECT_GT(branches[kAtHmax], 0) << "no contact exactly at h_max drawn";
}

// EEPA at n = chi = 3/2 with the Hertz k1 (or a given one), a plasticity ratio of 0.5, a pull-off
// force, and either a surface energy (load-dependent adhesion) or a given adhesive stiffness.
Eepa::Params eepa(bool surface_energy, bool given_k1, contact::EepaDamping damping) {
  Eepa::Params p;
  p.e_eff = 5.5e7;
  p.k1 = given_k1 ? 2.0e4 : 0.0;
  p.n = 1.5;
  p.chi = 1.5;
  p.lambda_p = 0.5;
  p.f0 = -5e-6;
  p.surface_energy = surface_energy ? 0.05 : 0.0;
  p.k_adh = surface_energy ? 0.0 : 3.0e4;
  p.mt = 2.0 / 7.0;
  p.beta = 0.3;
  p.friction = 0.5;
  p.damping = damping;
  return p;
}

enum class EepaBranch { virgin, unloading, adhesive, virgin_without_adhesion };

void check_eepa(const Eepa::Params& p, std::uint64_t seed) {
  Rng rng(seed);
  Draw<Eepa::State> draw;
  auto& [b, states, kins] = draw;
  draw_contacts(rng, draw, [&](std::size_t q, contact::Kinematics& k, Eepa::State& s) {
    // fresh, or with a history: a largest overlap, its plastic overlap, an adhesive stiffness
    const double kind = rng.uniform();
    if (kind > 0.15) {
      s.delta_max = rng.uniform(1e-7, 2e-5);
      s.delta_p = 0.5 * s.delta_max * rng.uniform(0.9, 1.1);
      // from k2/1000 to k2: the adhesive term of the plastic overlap from negligible to dn's size
      const double k2 =
          (p.k1 > 0.0 ? p.k1 : 4.0 / 3.0 * p.e_eff * std::sqrt(k.r_eff)) / (1.0 - p.lambda_p);
      s.k_adh = rng.uniform() < 0.8 ? k2 * std::exp(rng.uniform(std::log(1e-3), 0.0)) : 0.0;
    }
    // past the largest overlap (virgin), just below it (k2), or near the plastic overlap, where
    // the k2 line falls below the adhesive one
    k.overlap = kind < 0.4   ? s.delta_max + rng.uniform(1e-8, 1e-5)
                : kind < 0.7 ? rng.uniform(s.delta_p, s.delta_max)
                             : std::max(s.delta_p * rng.uniform(0.5, 1.02), 1e-9);
    b.history[0][q] = s.delta_max, b.history[1][q] = s.delta_p, b.history[2][q] = s.k_adh;
  });
  engine::evaluate_eepa_hertzian_normal_batch(p, b);
  EXPECT_TRUE(upper_vector_state_clean());
  int branches[4] = {};
  for (std::size_t q = 0; q < b.size; ++q) {
    SpringInputs in;
    const auto [f, next] = contact::evaluate(p, states[q], kins[q], RecordSpring{&in},
                                             contact::eepa_detail::FixedExponents<3, 3>{});
    expect_the_laws_bits(b, q, in, f.normal, {next.delta_max, next.delta_p, next.k_adh});
    using enum EepaBranch;
    const EepaBranch branch =
        next.delta_max == kins[q].overlap
            ? (p.surface_energy > 0.0 && next.k_adh == 0.0 ? virgin_without_adhesion : virgin)
            : (in.limit == 0.0 ? adhesive : unloading);
    ++branches[static_cast<int>(branch)];
  }
  EXPECT_GT(branches[static_cast<int>(EepaBranch::virgin)], 0) << "no virgin loading drawn";
  EXPECT_GT(branches[static_cast<int>(EepaBranch::unloading)], 0)
      << "no un/reloading along k2 drawn";
  EXPECT_GT(branches[static_cast<int>(EepaBranch::adhesive)], 0)
      << "no contact on the adhesive branch drawn";
}

// So et al. on the benchmark's material (E* 5.5e7 Pa, first yield at h/R* = 0.005), fusion on,
// with or without the area and spring factors (Newton's iterations, or one step), in the plastic
// or the viscoelastic mode, with the exponential or the explicit update.
SoEquilibrium::Params so_equilibrium(bool factors, contact::SoMode mode, contact::SoUpdate update,
                                     contact::SoTensionFriction tension) {
  SoEquilibrium::Params p;
  p.e_eff = 5.5e7;
  p.g_eff = 2.2e7;
  p.hardness = 2.0 * p.e_eff * std::sqrt(0.005) / M_PI;
  p.t_rel = update == contact::SoUpdate::explicit_euler ? 5e-6 : 1e-6;
  p.c_area = factors ? 2.0 : 0.0;
  p.c_spring = factors ? 5.0 : 0.0;
  p.fusion = true;
  p.mode = mode;
  p.update = update;
  p.tension_friction = tension;
  p.beta = 0.3;
  p.friction = 0.5;
  return p;
}

// Which part of the law contact q is on, from the law's own numbers.
enum class SoBranch { dead_band, consolidating, detaching, open };

void check_so_equilibrium(const SoEquilibrium::Params& p, std::uint64_t seed) {
  Rng rng(seed);
  Draw<SoEquilibrium::State> draw;
  auto& [b, states, kins] = draw;
  draw_contacts(rng, draw, [&](std::size_t q, contact::Kinematics& k, SoEquilibrium::State& s) {
    // fresh, or consolidated (fused) to up to 2 % of R*; an overlap far below h_eq (a bond
    // pulled hard enough to detach), or from half of it to well past the yield (h/R* = 0.005)
    const double kind = rng.uniform();
    s.h_eq = kind < 0.3 ? 0.0 : rng.uniform(0.0, 0.02) * k.r_eff;
    s.fused = s.h_eq > 0.0 ? 1.0 : 0.0;
    k.overlap = rng.uniform() < 0.25
                    ? s.h_eq * rng.uniform(0.02, 0.5)
                    : s.h_eq * rng.uniform(0.5, 1.5) + rng.uniform(0.0, 0.01) * k.r_eff;
    k.overlap = std::max(k.overlap, 1e-9);
    b.history[0][q] = s.h_eq, b.history[1][q] = s.fused;
  });
  engine::evaluate_so_equilibrium_normal_batch(p, 1e-6, b);
  EXPECT_TRUE(upper_vector_state_clean());
  int branches[4] = {};
  for (std::size_t q = 0; q < b.size; ++q) {
    SpringInputs in;
    const auto [f, next] = contact::evaluate(p, states[q], kins[q], RecordSpring{&in});
    expect_the_laws_bits(b, q, in, f.normal, {next.h_eq, next.fused});
    using enum SoBranch;
    const SoBranch branch = next.h_eq > states[q].h_eq   ? consolidating
                            : next.h_eq < states[q].h_eq ? detaching
                            : f.normal == 0.0            ? open
                                                         : dead_band;
    ++branches[static_cast<int>(branch)];
  }
  EXPECT_GT(branches[static_cast<int>(SoBranch::consolidating)], 0) << "no consolidation drawn";
  EXPECT_GT(branches[static_cast<int>(SoBranch::detaching)], 0) << "no detaching bond drawn";
  if (p.mode == contact::SoMode::plastic) { // (viscoelastic: no threshold, every h_eq moves)
    EXPECT_GT(branches[static_cast<int>(SoBranch::dead_band)], 0) << "no dead band drawn";
  }
}

// Storakers' law on the benchmark's material (E* 5.5e7 Pa, sigma_y = E/100, alpha = 10: delta_e
// at about 1e-4 R*), bonds of c_b = 0.02 and x_c = 0.005 (or none), with the given bond function,
// pressure and area.
Storakers::Params storakers(bool bonds, contact::BondFunction function,
                            contact::BondPressure pressure, contact::BondArea area) {
  Storakers::Params p;
  p.e_eff = 5.5e7;
  p.g_eff = 2.2e7;
  p.alpha = 10.0;
  p.sigma_ref = contact::storakers_reference_stress(10.0, 1e8, 1e6, 1e8, 1e6);
  p.bond_ratio = bonds ? 0.02 : 0.0;
  p.bond_length = 0.005;
  p.bond_function = function;
  p.bond_pressure = pressure;
  p.bond_area = area;
  p.beta = 0.3;
  p.friction = 0.5;
  p.derive();
  return p;
}

enum class StorakersBranch { hertz, similarity, elastic, bond, broken, open };

void check_storakers(const Storakers::Params& p, std::uint64_t seed) {
  Rng rng(seed);
  Draw<Storakers::State> draw;
  auto& [b, states, kins] = draw;
  draw_contacts(rng, draw, [&](std::size_t q, contact::Kinematics& k, Storakers::State& s) {
    // fresh, or loaded earlier to delta_max (below delta_e: Hertz, or on the similarity branch)
    // with the law's own history of it, its bond intact or broken
    const double de = p.delta_e_ratio * k.r_eff, kind = rng.uniform();
    if (kind > 0.15) {
      s.delta_max = rng.uniform() < 0.3 ? rng.uniform(0.1, 1.0) * de : rng.uniform(1.0, 300.0) * de;
      const auto l = Storakers::loading(p, k.r_eff, s.delta_max);
      s.force_max = l.force;
      s.delta_el = std::cbrt(std::pow(3.0 * l.force / (4.0 * p.e_eff), 2.0) / k.r_eff);
      s.p0 = l.pressure *
             (p.bond_pressure == contact::BondPressure::history_max ? rng.uniform(1.0, 1.5) : 1.0);
      s.bonded = p.bond_ratio > 0.0 && rng.uniform() < 0.75 ? 1.0 : 0.0;
    }
    // virgin loading past delta_max; un/reloading; the bond's range, out to where it breaks
    const double residual = s.delta_max - s.delta_el, reach = p.bond_cutoff * p.bond_length;
    const double where = rng.uniform();
    k.overlap = where < 0.15   ? s.delta_max + rng.uniform(0.0, 1.0) * de
                : where < 0.35 ? s.delta_max + rng.uniform(0.0, 50.0) * de
                : where < 0.65 ? residual + rng.uniform(0.0, 1.0) * s.delta_el
                               : residual - rng.uniform(0.0, 1.3) * reach * k.r_eff;
    if (kind <= 0.15 && k.overlap <= 0.0) k.overlap = rng.uniform(0.0, 50.0) * de;
    b.history[0][q] = s.delta_max, b.history[1][q] = s.force_max, b.history[2][q] = s.delta_el;
    b.history[3][q] = s.p0, b.history[4][q] = s.bonded;
  });
  double stiffness[engine::PairBatch::kCapacity];
  engine::evaluate_storakers_normal_batch(p, b, stiffness);
  EXPECT_TRUE(upper_vector_state_clean());
  int branches[6] = {};
  for (std::size_t q = 0; q < b.size; ++q) {
    SpringInputs in;
    const Storakers::State& s = states[q];
    const auto [f, next] = contact::evaluate(p, s, kins[q], RecordSpring{&in});
    expect_the_laws_bits(b, q, in, f.normal,
                         {next.delta_max, next.force_max, next.delta_el, next.p0, next.bonded});
    EXPECT_TRUE(same_bits(stiffness[q], f.stiffness)) << "contact " << q << " stiffness";
    const double d = kins[q].overlap, shifted = d - (s.delta_max - s.delta_el);
    using enum StorakersBranch;
    const StorakersBranch branch = d > s.delta_max
                                       ? (d < p.delta_e_ratio * kins[q].r_eff ? hertz : similarity)
                                   : shifted > 0.0      ? elastic
                                   : next.bonded != 0.0 ? bond
                                   : s.bonded != 0.0    ? broken
                                                        : open;
    ++branches[static_cast<int>(branch)];
  }
  using enum StorakersBranch;
  EXPECT_GT(branches[static_cast<int>(hertz)], 0) << "no Hertzian virgin loading drawn";
  EXPECT_GT(branches[static_cast<int>(similarity)], 0) << "no loading on the similarity branch";
  EXPECT_GT(branches[static_cast<int>(elastic)], 0) << "no elastic un/reloading drawn";
  EXPECT_GT(branches[static_cast<int>(open)], 0) << "no unbonded contact past its residual";
  if (p.bond_ratio > 0.0) {
    EXPECT_GT(branches[static_cast<int>(bond)], 0) << "no bond in tension drawn";
    EXPECT_GT(branches[static_cast<int>(broken)], 0) << "no bond broken in this step drawn";
  }
}

} // namespace

TEST(NormalBatch, EepaAtThreeHalvesGivesTheLawsBitsOnEveryBranch) {
  std::uint64_t seed = 40;
  for (const bool energy : {true, false})
    for (const bool given_k1 : {true, false})
      for (const auto damping : {contact::EepaDamping::tangent, contact::EepaDamping::virgin})
        for (int draw = 0; draw < 8; ++draw) // (a rounding-level change shows in a few %)
          check_eepa(eepa(energy, given_k1, damping), ++seed);
}

TEST(NormalBatch, TabulatedGivesTheLawsBitsOnEveryBranch) {
  for (const std::size_t rows : {2, 3, 6, 61, 300}) // one halving and several, odd and even
    check_tabulated(tabulated(rows), 30 + rows);
}

TEST(NormalBatch, SoEquilibriumGivesTheLawsBitsOnEveryBranch) {
  using contact::SoMode, contact::SoUpdate, contact::SoTensionFriction;
  std::uint64_t seed = 60;
  for (const bool factors : {true, false})
    for (const auto mode : {SoMode::plastic, SoMode::viscoelastic})
      for (const auto update : {SoUpdate::exponential, SoUpdate::explicit_euler})
        for (const auto tension : {SoTensionFriction::literal, SoTensionFriction::none})
          check_so_equilibrium(so_equilibrium(factors, mode, update, tension), ++seed);
}

TEST(NormalBatch, LudingGivesTheLawsBitsOnEveryBranch) {
  for (const bool hardens : {true, false}) {
    check_luding(luding(contact::DampingStiffness::k1, hardens), 21);
    check_luding(luding(contact::DampingStiffness::branch, hardens), 22);
  }
}

TEST(NormalBatch, StorakersGivesTheLawsBitsOnEveryBranch) {
  using contact::BondFunction, contact::BondPressure, contact::BondArea;
  std::uint64_t seed = 80;
  for (const bool bonds : {true, false})
    for (const auto function : {BondFunction::universal, BondFunction::exponential})
      for (const auto pressure : {BondPressure::branch, BondPressure::history_max})
        for (const auto area : {BondArea::effective_radius, BondArea::contact})
          for (int draw = 0; draw < 3; ++draw)
            check_storakers(storakers(bonds, function, pressure, area), ++seed);
}

} // namespace tamp_tests::unit_normal_batch_test
