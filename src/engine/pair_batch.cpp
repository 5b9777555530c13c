#include "engine/pair_batch.hpp"

#include <algorithm>
#include <cmath>

#include "engine/hertz_mindlin_lane.hpp"

// Clang reports an `omp simd` loop it could not vectorise (the fuzz build's coverage
// instrumentation prevents it); the loop is still correct, only scalar.
#if defined(__clang__)
#pragma clang diagnostic ignored "-Wpass-failed"
#endif

namespace tamp::engine {

namespace {

using contact::CoulombLimit;
using contact::HertzMindlin;

// The kinematics of contact q, as World::compute_pair_forces computes them.
struct Kinematics {
  double nx, ny, nz, overlap, aix, aiy, aiz, ajx, ajy, ajz, vn, vtx, vty, vtz, r_eff, m_eff;
};

[[gnu::always_inline]] inline Kinematics kinematics(const PairBatch& b, std::size_t q) noexcept {
  Kinematics k;
  const double dx = b.dx[q], dy = b.dy[q], dz = b.dz[q];
  const double ri = b.ri[q], rj = b.rj[q];
  const double rsum = ri + rj;
  const double dist = std::sqrt(dx * dx + dy * dy + dz * dz);
  const double inv = 1.0 / dist;
  k.nx = dx * inv, k.ny = dy * inv, k.nz = dz * inv;
  k.overlap = rsum - dist;
  const double li = ri - 0.5 * k.overlap, lj = -(rj - 0.5 * k.overlap);
  k.aix = li * k.nx, k.aiy = li * k.ny, k.aiz = li * k.nz; // arm of i
  k.ajx = lj * k.nx, k.ajy = lj * k.ny, k.ajz = lj * k.nz; // arm of j
  const double wix = b.wix[q], wiy = b.wiy[q], wiz = b.wiz[q];
  const double wjx = b.wjx[q], wjy = b.wjy[q], wjz = b.wjz[q];
  const double vjcx = b.vjx[q] + (wjy * k.ajz - wjz * k.ajy);
  const double vjcy = b.vjy[q] + (wjz * k.ajx - wjx * k.ajz);
  const double vjcz = b.vjz[q] + (wjx * k.ajy - wjy * k.ajx);
  const double vicx = b.vix[q] + (wiy * k.aiz - wiz * k.aiy);
  const double vicy = b.viy[q] + (wiz * k.aix - wix * k.aiz);
  const double vicz = b.viz[q] + (wix * k.aiy - wiy * k.aix);
  const double vrx = vjcx - vicx, vry = vjcy - vicy, vrz = vjcz - vicz;
  k.vn = vrx * k.nx + vry * k.ny + vrz * k.nz;
  k.vtx = vrx - k.nx * k.vn, k.vty = vry - k.ny * k.vn, k.vtz = vrz - k.nz * k.vn;
  k.r_eff = ri * rj / rsum;
  const double mi = b.mi[q], mj = b.mj[q];
  k.m_eff = mi * mj / (mi + mj);
  return k;
}

// The tangential spring of one contact (contact/tangential/spring.hpp, line by line): rotated into
// the tangent plane keeping its length, incremented, limited; a branch becomes a select.
template <CoulombLimit Mode>
[[gnu::always_inline]] inline void
spring_lane(double sx, double sy, double sz, double nx, double ny, double nz, double vtx,
            double vty, double vtz, double dt, double kt, double ct, double f_limit, double& xx,
            double& xy, double& xz, double& tx, double& ty, double& tz) noexcept {
  const double len2 = sx * sx + sy * sy + sz * sz;
  const double along = nx * sx + ny * sy + nz * sz;
  const double px = sx - nx * along, py = sy - ny * along, pz = sz - nz * along;
  const double plen2 = px * px + py * py + pz * pz;
  const double stretch = std::sqrt(len2 / plen2);
  const bool keep = len2 == 0.0, flat = plen2 == 0.0;
  const double rx = keep ? sx : (flat ? 0.0 : px * stretch);
  const double ry = keep ? sy : (flat ? 0.0 : py * stretch);
  const double rz = keep ? sz : (flat ? 0.0 : pz * stretch);
  xx = rx + vtx * dt, xy = ry + vty * dt, xz = rz + vtz * dt;
  const double limit2 = f_limit * f_limit;
  if constexpr (Mode == CoulombLimit::total) {
    tx = -kt * xx - vtx * ct;
    ty = -kt * xy - vty * ct;
    tz = -kt * xz - vtz * ct;
    const double flen2 = tx * tx + ty * ty + tz * tz;
    const bool slide = flen2 > limit2;
    const double scale = f_limit / std::sqrt(flen2);
    const double cx = tx * scale, cy = ty * scale, cz = tz * scale;
    const double back = -(1.0 / kt);
    xx = slide ? back * (cx + vtx * ct) : xx;
    xy = slide ? back * (cy + vty * ct) : xy;
    xz = slide ? back * (cz + vtz * ct) : xz;
    tx = slide ? cx : tx;
    ty = slide ? cy : ty;
    tz = slide ? cz : tz;
  } else {
    const double kx = -kt * xx, ky = -kt * xy, kz = -kt * xz;
    const double slen2 = kx * kx + ky * ky + kz * kz;
    const bool slide = slen2 > limit2;
    const double scale = f_limit / std::sqrt(slen2);
    const double cx = kx * scale, cy = ky * scale, cz = kz * scale;
    const double back = -(1.0 / kt);
    tx = slide ? cx : kx - vtx * ct;
    ty = slide ? cy : ky - vty * ct;
    tz = slide ? cz : kz - vtz * ct;
    xx = slide ? back * cx : xx;
    xy = slide ? back * cy : xy;
    xz = slide ? back * cz : xz;
  }
}

// One pass over the batch. Every line mirrors World::compute_pair_forces, HertzMindlin's
// evaluate() and tangential_spring() (the same products and sums in the same order; a branch
// becomes a select), so the bits are theirs.
template <CoulombLimit Mode, bool Clip>
[[gnu::always_inline]] inline void batch_pass(const HertzMindlin::Params& p, double dt,
                                              PairBatch& b) noexcept {
  const HertzMindlin::Params law_params = p; // (a local copy: no store to the batch aliases it)
  const std::size_t count = b.lanes();       // (PairBatch::lanes(): the last vector whole)
#pragma omp simd
  for (std::size_t q = 0; q < count; ++q) {
    const Kinematics k = kinematics(b, q);
    const double nx = k.nx, ny = k.ny, nz = k.nz, overlap = k.overlap, vn = k.vn;
    const double aix = k.aix, aiy = k.aiy, aiz = k.aiz, ajx = k.ajx, ajy = k.ajy, ajz = k.ajz;
    const double vtx = k.vtx, vty = k.vty, vtz = k.vtz, r_eff = k.r_eff, m_eff = k.m_eff;
    b.overlap_ratio[q] = overlap / r_eff;

    // The law (contact/hertz_mindlin.hpp; -v_n is the overlap's rate, exactly).
    const HertzMindlinNormal law =
        hertz_mindlin_normal_lane<Clip>(law_params, overlap, r_eff, m_eff, -vn);
    const double fn = law.fn;

    // The tangential spring (contact/tangential/spring.hpp).
    double xx, xy, xz, tx, ty, tz;
    spring_lane<Mode>(b.xix[q], b.xiy[q], b.xiz[q], nx, ny, nz, vtx, vty, vtz, dt, law.st, law.ct,
                      law.f_limit, xx, xy, xz, tx, ty, tz);
    b.ox[q] = xx;
    b.oy[q] = xy;
    b.oz[q] = xz;

    // Force on j and the torques (rolling friction off: its torque is +0).
    const double fjx = nx * fn + tx, fjy = ny * fn + ty, fjz = nz * fn + tz;
    b.fx[q] = fjx;
    b.fy[q] = fjy;
    b.fz[q] = fjz;
    b.fn[q] = fn;
    const double gx = -fjx, gy = -fjy, gz = -fjz;
    b.tix[q] = (aiy * gz - aiz * gy) + 0.0;
    b.tiy[q] = (aiz * gx - aix * gz) + 0.0;
    b.tiz[q] = (aix * gy - aiy * gx) + 0.0;
    b.tjx[q] = (ajy * fjz - ajz * fjy) + 0.0;
    b.tjy[q] = (ajz * fjx - ajx * fjz) + 0.0;
    b.tjz[q] = (ajx * fjy - ajy * fjx) + 0.0;
  }
}

} // namespace

// One copy per instruction set, chosen at load time (GCC's function multi-versioning); clang
// builds (the fuzz build) get the baseline. No copy contracts products into fused multiply-adds
// (-ffp-contract=off for the whole project), so all give the same bits.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
[[gnu::target_clones("avx512f", "avx2", "default")]]
#endif
void evaluate_hertz_mindlin_batch(const HertzMindlin::Params& params, double dt,
                                  PairBatch& batch) noexcept {
  const bool spring = params.coulomb_limit == CoulombLimit::spring;
  if (spring && params.clip_tensile)
    batch_pass<CoulombLimit::spring, true>(params, dt, batch);
  else if (spring)
    batch_pass<CoulombLimit::spring, false>(params, dt, batch);
  else if (params.clip_tensile)
    batch_pass<CoulombLimit::total, true>(params, dt, batch);
  else
    batch_pass<CoulombLimit::total, false>(params, dt, batch);
}

namespace {
template <CoulombLimit Mode, bool DropSoft>
[[gnu::always_inline]] inline void finish_pass(double dt, PairBatch& b) noexcept {
  const std::size_t count = b.lanes(); // (PairBatch::lanes(): the last vector whole)
#pragma omp simd
  for (std::size_t q = 0; q < count; ++q) {
    const double nx = b.nx[q], ny = b.ny[q], nz = b.nz[q];
    double xx, xy, xz, tx, ty, tz;
    spring_lane<Mode>(b.xix[q], b.xiy[q], b.xiz[q], nx, ny, nz, b.vtx[q], b.vty[q], b.vtz[q], dt,
                      b.kt[q], b.ct[q], b.limit[q], xx, xy, xz, tx, ty, tz);
    if constexpr (DropSoft) { // (a zero stiffness never slides: no division by it above)
      const bool soft = !(b.kt[q] > 0.0);
      xx = soft ? 0.0 : xx, xy = soft ? 0.0 : xy, xz = soft ? 0.0 : xz;
      tx = soft ? 0.0 : tx, ty = soft ? 0.0 : ty, tz = soft ? 0.0 : tz;
    }
    b.ox[q] = xx, b.oy[q] = xy, b.oz[q] = xz;
    // The force on j (f_n n + f_t, as Vec3's operators compute it) and the arms' moments of it;
    // the engine adds the rolling torques.
    const double fn = b.fn[q];
    const double fjx = fn * nx + tx, fjy = fn * ny + ty, fjz = fn * nz + tz;
    b.fx[q] = fjx, b.fy[q] = fjy, b.fz[q] = fjz;
    const double gx = -fjx, gy = -fjy, gz = -fjz;
    const double aix = b.aix[q], aiy = b.aiy[q], aiz = b.aiz[q];
    const double ajx = b.ajx[q], ajy = b.ajy[q], ajz = b.ajz[q];
    b.tix[q] = aiy * gz - aiz * gy;
    b.tiy[q] = aiz * gx - aix * gz;
    b.tiz[q] = aix * gy - aiy * gx;
    b.tjx[q] = ajy * fjz - ajz * fjy;
    b.tjy[q] = ajz * fjx - ajx * fjz;
    b.tjz[q] = ajx * fjy - ajy * fjx;
  }
}
} // namespace

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
[[gnu::target_clones("avx512f", "avx2", "default")]]
#endif
void finish_tangential_batch(double dt, contact::CoulombLimit mode, bool drop_soft_springs,
                             PairBatch& batch) noexcept {
  const bool spring = mode == CoulombLimit::spring;
  if (spring && drop_soft_springs)
    finish_pass<CoulombLimit::spring, true>(dt, batch);
  else if (spring)
    finish_pass<CoulombLimit::spring, false>(dt, batch);
  else if (drop_soft_springs)
    finish_pass<CoulombLimit::total, true>(dt, batch);
  else
    finish_pass<CoulombLimit::total, false>(dt, batch);
}

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
[[gnu::target_clones("avx512f", "avx2", "default")]]
#endif
void compute_batch_kinematics(PairBatch& b) noexcept {
  const std::size_t count = b.lanes(); // (PairBatch::lanes(): the last vector whole)
#pragma omp simd
  for (std::size_t q = 0; q < count; ++q) {
    const Kinematics k = kinematics(b, q);
    b.nx[q] = k.nx, b.ny[q] = k.ny, b.nz[q] = k.nz;
    b.overlap[q] = k.overlap;
    b.overlap_rate[q] = -k.vn;
    b.aix[q] = k.aix, b.aiy[q] = k.aiy, b.aiz[q] = k.aiz;
    b.ajx[q] = k.ajx, b.ajy[q] = k.ajy, b.ajz[q] = k.ajz;
    b.vtx[q] = k.vtx, b.vty[q] = k.vty, b.vtz[q] = k.vtz;
    b.r_eff[q] = k.r_eff, b.m_eff[q] = k.m_eff;
    b.overlap_ratio[q] = k.overlap / k.r_eff;
  }
}

namespace {
// contact::rolling_torque() at one end (spin w, radius r, moment of inertia i) with mu_r > 0,
// added to the end's torque t: the same operations, its early returns as a select.
[[gnu::always_inline]] inline void add_rolling(double mu_r, double dt, double fn, double wx,
                                               double wy, double wz, double r, double i, double& tx,
                                               double& ty, double& tz) noexcept {
  const double w = std::sqrt(wx * wx + wy * wy + wz * wz);
  const double magnitude = std::min(mu_r * fn * r, i * w / dt);
  const double s = -magnitude / w;
  const bool rolls = !(fn <= 0.0) && w != 0.0; // (else rolling_torque() returns zero)
  tx = tx + (rolls ? wx * s : 0.0);
  ty = ty + (rolls ? wy * s : 0.0);
  tz = tz + (rolls ? wz * s : 0.0);
}
} // namespace

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
[[gnu::target_clones("avx512f", "avx2", "default")]]
#endif
void add_rolling_torques_batch(double mu_r, double dt, PairBatch& b) noexcept {
  const std::size_t count = b.lanes(); // (PairBatch::lanes(): the last vector whole)
#pragma omp simd
  for (std::size_t q = 0; q < count; ++q) {
    const double fn = b.fn[q];
    add_rolling(mu_r, dt, fn, b.wix[q], b.wiy[q], b.wiz[q], b.ri[q], b.inertia_i[q], b.tix[q],
                b.tiy[q], b.tiz[q]);
    add_rolling(mu_r, dt, fn, b.wjx[q], b.wjy[q], b.wjz[q], b.rj[q], b.inertia_j[q], b.tjx[q],
                b.tjy[q], b.tjz[q]);
  }
}

} // namespace tamp::engine
