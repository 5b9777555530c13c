#include "engine/normal_batch.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "engine/hertz_mindlin_lane.hpp"

// Clang reports an `omp simd` loop it could not vectorise (the fuzz build's coverage
// instrumentation prevents it); the loop is still correct, only scalar.
#if defined(__clang__)
#pragma clang diagnostic ignored "-Wpass-failed"
#endif

namespace tamp::engine {

namespace {

using contact::DampingStiffness;
using contact::Eepa;
using contact::HertzMindlin;
using contact::Luding;
using contact::SoEquilibrium;
using contact::Storakers;
using contact::Tabulated;

// contact/luding.hpp's evaluate() up to its spring, line by line; its if-else chain on the branch
// becomes two selects. The factors that do not depend on the contact are taken out of the loop
// only where the law multiplies them first (left to right), so every product is the law's.
template <DampingStiffness Damping>
[[gnu::always_inline]] inline void luding_pass(const Luding::Params& p, PairBatch& b) noexcept {
  const double k1 = p.k1, k2_max = p.k2_max, kc = p.kc, f0 = p.f0, friction = p.friction;
  const bool hardens = k2_max > k1;
  // delta*_max = k2_max/(k2_max - k1) phi_f 2 R*: all but R* (zero when k2 never grows)
  const double star_factor = hardens ? k2_max / (k2_max - k1) * p.phi_f * 2.0 : 0.0;
  const double k2_growth = k2_max - k1;
  const double two_beta = 2.0 * p.beta;
  const double kt = p.kt_ratio * k1;
  const std::size_t count = b.lanes(); // (PairBatch::lanes(): the last vector whole)
#pragma omp simd
  for (std::size_t q = 0; q < count; ++q) {
    const double d = b.overlap[q];
    const double delta_max = std::max(b.history[0][q], d);
    const double delta_star = hardens ? star_factor * b.r_eff[q] : 0.0;
    // (the growth's quotient is computed in every lane; the select keeps k2_max where it is not
    // the law's value, and no floating-point trap is enabled)
    const double k2 = delta_max >= delta_star ? k2_max : k1 + k2_growth * delta_max / delta_star;
    const double delta0 = (1.0 - k1 / k2) * delta_max;
    const double f_load = k1 * d, f_unload = k2 * (d - delta0), f_adh = -kc * d;
    const bool virgin = f_unload >= f_load, elastic = f_unload > f_adh;
    const double f_hys = virgin ? f_load : (elastic ? f_unload : f_adh);
    double kd = k1;
    if constexpr (Damping == DampingStiffness::branch) kd = virgin ? k1 : (elastic ? k2 : kc);
    const double m_eff = b.m_eff[q];
    b.fn[q] = f_hys + f0 + two_beta * std::sqrt(m_eff * kd) * b.overlap_rate[q];
    b.kt[q] = kt;
    b.ct[q] = two_beta * std::sqrt(m_eff * kt);
    b.limit[q] = friction * std::max(f_hys + kc * d, 0.0);
    b.history[0][q] = delta_max;
  }
}

// contact/eepa.hpp's evaluate() at n = chi = 3/2 up to its spring, in two vectorised passes around
// the cube roots: pow_n(x, 3/2) = x sqrt(x), root_n(x, 3/2) = cbrt(x^2), as the law's
// FixedExponents fold them. Products of factors that do not depend on the contact are taken out
// of the loop only where the law multiplies them first.
[[gnu::always_inline]] inline void eepa_hertzian_pass(const Eepa::Params& p,
                                                      PairBatch& b) noexcept {
  using contact::eepa_detail::pow_n;
  using contact::eepa_detail::root_n;
  constexpr double n = 1.5, chi = 1.5;
  const bool k1_given = p.k1 > 0.0, energy = p.surface_energy > 0.0;
  const bool tangent = p.damping == contact::EepaDamping::tangent;
  const double k1_fixed = p.k1, k1_factor = (4.0 / 3.0) * p.e_eff; // Params::k1_for
  const double one_minus_lp = 1.0 - p.lambda_p, root_lp = root_n(p.lambda_p, n);
  const double reach_factor = 1.5 * M_PI * p.surface_energy;
  const double k_adh_default = p.k_adh, f0 = p.f0, friction = p.friction;
  const double two_beta = 2.0 * p.beta, mt_n = p.mt * n;
  const std::size_t count = b.lanes(); // (PairBatch::lanes(): the last vector whole)
  double* const delta_max = b.history[0];
  double* const delta_p = b.history[1];
  double* const k_adh = b.history[2];
  // Per contact for the cube roots: their argument, the virgin contact's reach, and which (0:
  // none, 1: the virgin contact's adhesive stiffness, 2: the adhesive contact's plastic overlap).
  alignas(64) double root_arg[PairBatch::kCapacity], reach_of[PairBatch::kCapacity];
  alignas(64) double f_hys_of[PairBatch::kCapacity], root_kind[PairBatch::kCapacity];
#pragma omp simd
  for (std::size_t q = 0; q < count; ++q) {
    const double d = b.overlap[q], sd = std::sqrt(d);
    const double k1 = k1_given ? k1_fixed : k1_factor * std::sqrt(b.r_eff[q]);
    const double k2 = k1 / one_minus_lp;
    const double dn = d * sd; // = pow_n(d, chi) too
    const double ka = k_adh[q] == 0.0 && !energy ? k_adh_default : k_adh[q];
    const double f_load = k1 * dn;
    const double dp = delta_p[q];
    const double f_unload = k2 * (dn - dp * std::sqrt(dp));
    const bool virgin = f_unload >= f_load;
    // virgin loading: the plastic overlap follows; with a surface energy, the adhesive stiffness
    const double dp_virgin = root_lp * d;
    const double reach = reach_factor * std::sqrt(b.r_eff[q] * dp_virgin);
    const double dmin_n = dp_virgin * std::sqrt(dp_virgin) - reach / k2;
    // un/reloading along k2, or on the adhesive branch
    const double f_adh = -ka * dn;
    const bool adhesive = !virgin && ka > 0.0 && !(f_unload > f_adh);
    const double f_hys = virgin ? f_load : (adhesive ? f_adh : f_unload);
    const double k_tan = virgin ? n * k1 * sd : adhesive ? chi * ka * sd : n * k2 * sd;
    const double kd = tangent ? k_tan : n * k1 * sd;
    b.fn[q] = f0 + f_hys + two_beta * std::sqrt(b.m_eff[q] * std::max(kd, 0.0)) * b.overlap_rate[q];
    const double kt = std::max(mt_n * k1 * sd, 1e-300);
    b.kt[q] = kt;
    b.ct[q] = two_beta * std::sqrt(b.m_eff[q] * kt);
    f_hys_of[q] = adhesive ? 0.0 : f_hys; // (the limit counts from the adhesive line: 0 there)
    root_kind[q] = virgin ? (energy ? 1.0 : 0.0) : (adhesive ? 2.0 : 0.0);
    root_arg[q] = virgin ? dmin_n : dn + ka / k2 * dn;
    reach_of[q] = reach;
    delta_max[q] = virgin ? d : delta_max[q];
    delta_p[q] = virgin ? dp_virgin : dp;
    k_adh[q] = ka;
  }
  for (std::size_t q = 0; q < b.size; ++q) { // (the contacts alone: scalar calls)
    if (root_kind[q] == 1.0) { // RECONSTRUCTED load-dependent adhesion (contact/eepa.hpp)
      const double dmin_n = root_arg[q];
      k_adh[q] = dmin_n > 0.0 ? reach_of[q] / pow_n(root_n(dmin_n, n), chi) : 0.0;
    } else if (root_kind[q] == 2.0) { // the k2 line moved through the current point
      delta_p[q] = root_n(root_arg[q], n);
    }
  }
#pragma omp simd
  for (std::size_t q = 0; q < count; ++q) {
    const double d = b.overlap[q];
    const double limit = friction * std::abs(f_hys_of[q] + k_adh[q] * (d * std::sqrt(d)));
    b.limit[q] = root_kind[q] == 2.0 ? 0.0 : limit;
  }
}

// contact/tabulated.hpp's evaluate() and ContactTable::at() up to the spring. Only the loading
// lanes need the table (about a fifth of them in the die benchmark: a settled bed's contacts sit
// on their unloading curves), so they are packed first and the table's search and interpolation
// run over them alone; then the loading and unloading curves are selects, with the arccosine.
[[gnu::always_inline]] inline void tabulated_pass(const Tabulated::Params& p,
                                                  PairBatch& b) noexcept {
  const contact::ContactTable& table = *p.table;
  const double* const overlap = table.overlap.data();
  const double* const force = table.force.data();
  const double* const radius = table.radius.data();
  const auto rows = static_cast<std::int64_t>(table.overlap.size()); // >= 2 (validated)
  const double table_radius = table.table_radius;
  const double two_p0 = 2.0 * p.contact_pressure, e_eff = p.e_eff;
  const double friction = p.friction, kt = p.kt;
  const std::size_t count = b.size, lanes = b.lanes();
  double* const h_max = b.history[0];
  double* const f0 = b.history[1];
  double* const a0 = b.history[2];
  // The loading lanes, packed: lane[m] is the batch's lane of the m-th (branch-free: every lane is
  // written at position m, which advances only if it loads).
  alignas(64) std::uint32_t lane[PairBatch::kCapacity];
  alignas(64) double f_load[PairBatch::kCapacity], a_load[PairBatch::kCapacity];
  std::size_t loading_count = 0;
  for (std::size_t q = 0; q < count; ++q) {
    lane[loading_count] = static_cast<std::uint32_t>(q);
    loading_count += b.overlap[q] >= h_max[q] ? 1 : 0;
  }
  std::fill_n(f_load, lanes, 0.0); // (read by the selects below, used in loading lanes only)
  std::fill_n(a_load, lanes, 0.0);
  alignas(64) double scale[PairBatch::kCapacity], scaled[PairBatch::kCapacity];
  alignas(64) std::int64_t row[PairBatch::kCapacity];
  for (std::size_t m = 0; m < loading_count; ++m) {
    const std::size_t q = lane[m];
    scale[m] = b.r_eff[q] / table_radius; // geometric similarity
    scaled[m] = b.overlap[q] / scale[m];  // the overlap of the table's own pair
    row[m] = 0;
  }
  // The first row whose overlap exceeds the scaled one (std::upper_bound's partition point; NaN
  // goes past the end as there): the answer lies in [row, row + len] at every halving.
  for (std::int64_t len = rows; len > 1;) {
    const std::int64_t half = len / 2;
#pragma omp simd
    for (std::size_t m = 0; m < loading_count; ++m)
      row[m] += !(scaled[m] < overlap[row[m] + half]) ? half : 0;
    len -= half;
  }
  // ContactTable::at() at the scaled overlap: the segment below the row, the first or the last
  // one outside the table; scaled back to the contact's pair, and put in the lane's place.
  for (std::size_t m = 0; m < loading_count; ++m) {
    const std::int64_t above = row[m] + (!(scaled[m] < overlap[row[m]]) ? 1 : 0);
    const std::int64_t k = std::min(std::max(above, std::int64_t{1}), rows - 1) - 1;
    const double span = overlap[k + 1] - overlap[k];
    const double t = (scaled[m] - overlap[k]) / span;
    const double s = scale[m];
    f_load[lane[m]] = (force[k] + t * (force[k + 1] - force[k])) * s * s;
    a_load[lane[m]] = (radius[k] + t * (radius[k + 1] - radius[k])) * s;
  }
  // The unloading curve from the last h_max (the values of a loading lane are not used: its h_u*
  // may be zero and its quotients infinite or NaN, and no floating-point trap is enabled).
#pragma omp simd
  for (std::size_t q = 0; q < lanes; ++q) { // (PairBatch::lanes(): the last vector whole)
    const double h = b.overlap[q];
    const bool loading = h >= h_max[q];
    const double hu_star = two_p0 * a0[q] / e_eff;
    const double ratio = (h_max[q] - h) / hu_star;
    const double c = std::sqrt(1.0 - ratio * ratio); // a/a0
    const double f_unload = contact::unloading_force(f0[q], ratio, c);
    // (open, ratio >= 1: no force, the residual overlap h_max - h_u*)
    const double fn = loading ? f_load[q] : (ratio < 1.0 ? f_unload : 0.0);
    b.fn[q] = fn;
    b.kt[q] = kt;
    b.ct[q] = 0.0; // no viscous damping: the unloading hysteresis is the damping
    b.limit[q] = friction * fn;
    h_max[q] = loading ? h : h_max[q];
    f0[q] = loading ? f_load[q] : f0[q];
    a0[q] = loading ? a_load[q] : a0[q];
  }
}

// contact/so_equilibrium.hpp's evaluate() up to its spring, in two vectorised passes around the
// update of h_eq. The first finds the contacts whose h_eq moves (|F_s| beyond the threshold, as
// update_h_eq() tests it); only those call the law's own update_h_eq() (its Newton iterations),
// the others keep their h_eq (the dead band). Products of factors that do not depend on the
// contact are taken out of the loop only where the law multiplies them first.
[[gnu::always_inline]] inline void so_equilibrium_pass(const SoEquilibrium::Params& p, double dt,
                                                       PairBatch& b) noexcept {
  const double four_thirds_e = (4.0 / 3.0) * p.e_eff, c_spring = p.c_spring;
  const double threshold_factor = (2.0 / 3.0) * p.hardness * M_PI, c_area = p.c_area;
  const double roughness = p.roughness;
  const bool viscoelastic = p.mode == contact::SoMode::viscoelastic, fusion = p.fusion;
  const bool literal = p.tension_friction == contact::SoTensionFriction::literal;
  const double two_beta = 2.0 * p.beta, mindlin = 8.0 * p.g_eff;
  const double damping_factor = 2.0 * contact::kSqrt5Over6 * p.beta, friction = p.friction;
  const std::size_t count = b.size, lanes = b.lanes();
  double* const h_eq = b.history[0];
  double* const fused_of = b.history[1];
  alignas(64) double sqrt_rh_of[PairBatch::kCapacity], moves_of[PairBatch::kCapacity];
#pragma omp simd
  for (std::size_t q = 0; q < lanes; ++q) {
    const double h = b.overlap[q], r = b.r_eff[q], e = h_eq[q];
    const double sqrt_rh = std::sqrt(r * h);
    const double k =
        four_thirds_e * sqrt_rh * SoEquilibrium::pow_three_halves(1.0 + c_spring * e / r);
    const double fs = k * (h - e);
    const double fth =
        viscoelastic ? 0.0 : threshold_factor * h * r * (1.0 + c_area * e / r) * roughness;
    const bool moves = fs > fth || (fusion && e > 0.0 && fs < -fth);
    sqrt_rh_of[q] = sqrt_rh;
    moves_of[q] = moves ? 1.0 : 0.0;
  }
  // The contacts whose h_eq moves, packed (branch-free: every lane is written at position m, which
  // advances only if it moves), then the law's update for each.
  alignas(64) std::uint32_t moving[PairBatch::kCapacity];
  std::size_t moving_count = 0;
  for (std::size_t q = 0; q < count; ++q) {
    moving[moving_count] = static_cast<std::uint32_t>(q);
    moving_count += moves_of[q] != 0.0 ? 1 : 0;
  }
  for (std::size_t m = 0; m < moving_count; ++m) {
    const std::size_t q = moving[m];
    h_eq[q] = SoEquilibrium::update_h_eq(p, b.r_eff[q], b.overlap[q], sqrt_rh_of[q], h_eq[q], dt);
  }
#pragma omp simd
  for (std::size_t q = 0; q < lanes; ++q) {
    const double h = b.overlap[q], r = b.r_eff[q], e = h_eq[q], sqrt_rh = sqrt_rh_of[q];
    // (`&` and `|`, not `&&` and `||`: a short circuit is control flow, and GCC 12 left the whole
    // loop scalar for it)
    const bool fused = fusion & (e > 0.0); // a bond breaks when h_eq returns to 0
    const double spring_factor = SoEquilibrium::pow_three_halves(1.0 + c_spring * e / r);
    const double kn = four_thirds_e * sqrt_rh * spring_factor;
    const double fs_spring = kn * (h - e);
    const bool open = !fused & (fs_spring <= 0.0); // only fusion bonds attract
    const double fs = open ? 0.0 : fs_spring;
    const double eta = two_beta * std::sqrt(b.m_eff[q] * kn);
    const double fn = open ? 0.0 : fs + eta * b.overlap_rate[q];
    const double st = mindlin * sqrt_rh;
    b.fn[q] = fn;
    b.kt[q] = st;
    b.ct[q] = damping_factor * std::sqrt(st * b.m_eff[q]);
    const double literal_limit = friction * std::abs(fn), limit = friction * std::max(fn, 0.0);
    b.limit[q] = literal ? literal_limit : limit;
    fused_of[q] = fused ? 1.0 : 0.0;
  }
}

// contact/storakers.hpp's evaluate() up to its spring. Most of a pressed bed's contacts are on the
// elastic branch (Hertz in the shifted overlap: a root and three products), a few load anew (pow
// and cbrt) or hold by their bonds (exp): a vectorised pass computes every contact's elastic branch
// and sorts them, the virgin and the bonding contacts (packed) then take their branches contact by
// contact, with the law's own functions (Storakers::virgin_loading, ::bond), and a second
// vectorised pass computes the damping, the spring's stiffness and damping and the Coulomb limit.
// Computing every branch in every lane, vectorised, cost as much as the law contact by contact.
[[gnu::always_inline]] inline void storakers_pass(const Storakers::Params& p, PairBatch& b,
                                                  double* stiffness_of) noexcept {
  const Storakers::Params law = p; // (a local copy: no store to the batch aliases it)
  const double damping = 2.0 * contact::kSqrt5Over6 * law.beta, eight_g = 8.0 * law.g_eff;
  const double friction = law.friction;
  const std::size_t count = b.size, lanes = b.lanes();
  double* const delta_max = b.history[0];
  double* const force_max = b.history[1];
  double* const delta_el = b.history[2];
  double* const p0 = b.history[3];
  double* const bonded = b.history[4];
  // Per contact: its branch's elastic force, stiffness and radius, and which branch (0 elastic,
  // 1 virgin loading, 2 the bond).
  alignas(64) double force_of[PairBatch::kCapacity], radius_of[PairBatch::kCapacity];
  alignas(64) double branch_of[PairBatch::kCapacity];
#pragma omp simd
  for (std::size_t q = 0; q < lanes; ++q) {
    const double d = b.overlap[q], shifted = d - (delta_max[q] - delta_el[q]);
    const Storakers::Branch unloading = Storakers::unloading(law, b.r_eff[q], shifted);
    force_of[q] = unloading.force, stiffness_of[q] = unloading.stiffness;
    radius_of[q] = unloading.radius;
    // (each select of its own comparison: GCC 12 left the loop scalar for selects of their
    // combinations)
    const double loads = d > delta_max[q] ? 1.0 : 0.0, unloads = shifted > 0.0 ? 0.0 : 2.0;
    branch_of[q] = loads != 0.0 ? loads : unloads;
  }
  // The others, packed (branch-free: every lane is written at position m, which advances only if
  // it is on that branch), and their branches with their history.
  alignas(64) std::uint32_t virgin[PairBatch::kCapacity], bonding[PairBatch::kCapacity];
  std::size_t virgins = 0, bonds = 0;
  for (std::size_t q = 0; q < count; ++q) {
    virgin[virgins] = bonding[bonds] = static_cast<std::uint32_t>(q);
    virgins += branch_of[q] == 1.0 ? 1 : 0;
    bonds += branch_of[q] == 2.0 ? 1 : 0;
  }
  const auto state_of = [&](std::size_t q) {
    Storakers::State s;
    s.delta_max = delta_max[q], s.force_max = force_max[q], s.delta_el = delta_el[q];
    s.p0 = p0[q], s.bonded = bonded[q];
    return s;
  };
  const auto put = [&](std::size_t q, const Storakers::Branch& branch, const Storakers::State& s) {
    force_of[q] = branch.force, stiffness_of[q] = branch.stiffness, radius_of[q] = branch.radius;
    delta_max[q] = s.delta_max, force_max[q] = s.force_max, delta_el[q] = s.delta_el;
    p0[q] = s.p0, bonded[q] = s.bonded;
  };
  for (std::size_t m = 0; m < virgins; ++m) {
    const std::size_t q = virgin[m];
    const Storakers::State s = state_of(q);
    Storakers::State next = s;
    const Storakers::Branch branch =
        Storakers::virgin_loading(law, s, b.r_eff[q], b.overlap[q], next);
    put(q, branch, next);
  }
  for (std::size_t m = 0; m < bonds; ++m) {
    const std::size_t q = bonding[m];
    const Storakers::State s = state_of(q);
    Storakers::State next = s;
    const double shifted = b.overlap[q] - (s.delta_max - s.delta_el);
    const Storakers::Branch branch = Storakers::bond(law, s, b.r_eff[q], shifted, next);
    put(q, branch, next);
  }
#pragma omp simd
  for (std::size_t q = 0; q < lanes; ++q) {
    const double cn = damping * std::sqrt(stiffness_of[q] * b.m_eff[q]);
    const double fn = force_of[q] + cn * b.overlap_rate[q];
    const double st = eight_g * radius_of[q];
    b.fn[q] = fn;
    b.kt[q] = st;
    b.ct[q] = damping * std::sqrt(st * b.m_eff[q]);
    b.limit[q] = friction * std::max(fn, 0.0);
  }
}

// contact/hertz_mindlin.hpp's evaluate() up to its spring (engine/hertz_mindlin_lane.hpp).
template <bool Clip>
[[gnu::always_inline]] inline void hertz_mindlin_pass(const HertzMindlin::Params& p, PairBatch& b,
                                                      double* stiffness) noexcept {
  const HertzMindlin::Params law_params = p; // (a local copy: no store to the batch aliases it)
  const std::size_t count = b.lanes();       // (PairBatch::lanes(): the last vector whole)
#pragma omp simd
  for (std::size_t q = 0; q < count; ++q) {
    const HertzMindlinNormal law = hertz_mindlin_normal_lane<Clip>(
        law_params, b.overlap[q], b.r_eff[q], b.m_eff[q], b.overlap_rate[q]);
    b.fn[q] = law.fn;
    b.kt[q] = law.st;
    b.ct[q] = law.ct;
    b.limit[q] = law.f_limit;
    stiffness[q] = law.sn;
  }
}

} // namespace

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
[[gnu::target_clones("avx512f", "avx2", "default")]]
#endif
void evaluate_hertz_mindlin_normal_batch(const HertzMindlin::Params& params, PairBatch& batch,
                                         double* stiffness) noexcept {
  if (params.clip_tensile)
    hertz_mindlin_pass<true>(params, batch, stiffness);
  else
    hertz_mindlin_pass<false>(params, batch, stiffness);
}

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
[[gnu::target_clones("avx512f", "avx2", "default")]]
#endif
void evaluate_luding_normal_batch(const Luding::Params& params, PairBatch& batch) noexcept {
  if (params.damping == DampingStiffness::k1)
    luding_pass<DampingStiffness::k1>(params, batch);
  else
    luding_pass<DampingStiffness::branch>(params, batch);
}

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
[[gnu::target_clones("avx512f", "avx2", "default")]]
#endif
void evaluate_tabulated_normal_batch(const Tabulated::Params& params, PairBatch& batch) noexcept {
  tabulated_pass(params, batch);
}

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
[[gnu::target_clones("avx512f", "avx2", "default")]]
#endif
void evaluate_so_equilibrium_normal_batch(const contact::SoEquilibrium::Params& params, double dt,
                                          PairBatch& batch) noexcept {
  so_equilibrium_pass(params, dt, batch);
}

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
[[gnu::target_clones("avx512f", "avx2", "default")]]
#endif
void evaluate_storakers_normal_batch(const Storakers::Params& params, PairBatch& batch,
                                     double* stiffness) noexcept {
  storakers_pass(params, batch, stiffness);
}

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
[[gnu::target_clones("avx512f", "avx2", "default")]]
#endif
void evaluate_eepa_hertzian_normal_batch(const Eepa::Params& params, PairBatch& batch) noexcept {
  eepa_hertzian_pass(params, batch);
}

} // namespace tamp::engine
