#include "engine/hertz_mindlin_batch.hpp"

#include <cmath>

namespace tamp::engine {

namespace {

using contact::CoulombLimit;
using contact::HertzMindlin;

// One pass over the batch. Every line mirrors World::compute_pair_forces, HertzMindlin's
// evaluate() and tangential_spring() (the same products and sums in the same order; a branch
// becomes a select), so the bits are theirs.
template <CoulombLimit Mode, bool Clip>
[[gnu::always_inline]] inline void batch_pass(const HertzMindlin::Params& p, double dt,
                                              HertzMindlinBatch& b) noexcept {
  const double e_eff = p.e_eff, g_eff = p.g_eff, beta = p.beta, friction = p.friction;
  const std::size_t count = b.size;
#pragma omp simd
  for (std::size_t q = 0; q < count; ++q) {
    const double dx = b.dx[q], dy = b.dy[q], dz = b.dz[q];
    const double ri = b.ri[q], rj = b.rj[q];
    const double rsum = ri + rj;
    const double dist = std::sqrt(dx * dx + dy * dy + dz * dz);
    const double inv = 1.0 / dist;
    const double nx = dx * inv, ny = dy * inv, nz = dz * inv;
    const double overlap = rsum - dist;
    const double li = ri - 0.5 * overlap, lj = -(rj - 0.5 * overlap);
    const double aix = li * nx, aiy = li * ny, aiz = li * nz; // arm of i
    const double ajx = lj * nx, ajy = lj * ny, ajz = lj * nz; // arm of j
    const double wix = b.wix[q], wiy = b.wiy[q], wiz = b.wiz[q];
    const double wjx = b.wjx[q], wjy = b.wjy[q], wjz = b.wjz[q];
    const double vjcx = b.vjx[q] + (wjy * ajz - wjz * ajy);
    const double vjcy = b.vjy[q] + (wjz * ajx - wjx * ajz);
    const double vjcz = b.vjz[q] + (wjx * ajy - wjy * ajx);
    const double vicx = b.vix[q] + (wiy * aiz - wiz * aiy);
    const double vicy = b.viy[q] + (wiz * aix - wix * aiz);
    const double vicz = b.viz[q] + (wix * aiy - wiy * aix);
    const double vrx = vjcx - vicx, vry = vjcy - vicy, vrz = vjcz - vicz;
    const double vn = vrx * nx + vry * ny + vrz * nz;
    const double vtx = vrx - nx * vn, vty = vry - ny * vn, vtz = vrz - nz * vn;
    const double r_eff = ri * rj / rsum;
    const double mi = b.mi[q], mj = b.mj[q];
    const double m_eff = mi * mj / (mi + mj);
    b.overlap_ratio[q] = overlap / r_eff;

    // The law (contact/hertz_mindlin.hpp).
    const double a = std::sqrt(r_eff * overlap);
    const double sn = 2.0 * e_eff * a;
    const double st = 8.0 * g_eff * a;
    const double elastic = (4.0 / 3.0) * e_eff * a * overlap;
    const double cn = 2.0 * contact::kSqrt5Over6 * beta * std::sqrt(sn * m_eff);
    double fn = elastic + cn * -vn;
    if constexpr (Clip) fn = fn < 0.0 ? 0.0 : fn;
    const double ct = 2.0 * contact::kSqrt5Over6 * beta * std::sqrt(st * m_eff);
    const double f_limit = friction * (fn < 0.0 ? 0.0 : fn);

    // The tangential spring (contact/tangential/spring.hpp): rotated into the tangent plane
    // keeping its length, incremented, limited.
    const double sx = b.xix[q], sy = b.xiy[q], sz = b.xiz[q];
    const double len2 = sx * sx + sy * sy + sz * sz;
    const double along = nx * sx + ny * sy + nz * sz;
    const double px = sx - nx * along, py = sy - ny * along, pz = sz - nz * along;
    const double plen2 = px * px + py * py + pz * pz;
    const double stretch = std::sqrt(len2 / plen2);
    const bool keep = len2 == 0.0, flat = plen2 == 0.0;
    const double rx = keep ? sx : (flat ? 0.0 : px * stretch);
    const double ry = keep ? sy : (flat ? 0.0 : py * stretch);
    const double rz = keep ? sz : (flat ? 0.0 : pz * stretch);
    double xx = rx + vtx * dt, xy = ry + vty * dt, xz = rz + vtz * dt;
    const double limit2 = f_limit * f_limit;
    const double kt = st;
    double tx, ty, tz;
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
                                  HertzMindlinBatch& batch) noexcept {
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

} // namespace tamp::engine
