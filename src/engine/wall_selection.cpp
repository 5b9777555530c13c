#include "engine/wall_selection.hpp"

#include <algorithm>
#include <cstring>
#include <immintrin.h>

#include "engine/avx512.hpp"
#include "engine/contact_geometry.hpp"
#include "engine/position_radius_rows.hpp"
#include "engine/triple_rows.hpp"

// GCC 12 warns that the AVX-512 intrinsics' own "undefined" source operands (avx512fintrin.h)
// may be used uninitialised: they are by design, and masked off.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace tamp::engine {

void select_wall_touching_one_by_one(const Wall& wall, const WallContacts& wc,
                                     const ParticleStore& p, const Vec3& v_wall, bool holds_apart,
                                     std::size_t begin, std::size_t end, PairBatch& b,
                                     std::uint32_t* entry, WallSelection& out) noexcept {
  std::size_t n = out.touching;
  for (std::size_t e = begin; e < end; ++e) {
    const std::size_t i = wc.particle[e];
    const WallGap g = wall_gap(wall, p.x[i], p.radius[i]);
    const bool held = !g.touching && wc.touching[e] && holds_apart;
    if (!g.touching && !held) {
      if (wc.touching[e]) out.opened_entry[out.opened++] = static_cast<std::uint32_t>(e);
      continue;
    }
    if (holds_apart) out.held[n] = held ? 1 : 0;
    // (dt is the batch kernels' argument: any value here.)
    const SphereWall s = sphere_wall(g, v_wall, p.radius[i], p.v[i], p.omega[i], p.mass[i], 0.0);
    out.worst = std::max(out.worst, g.overlap / s.kin.r_eff);
    entry[n] = static_cast<std::uint32_t>(e);
    b.overlap[n] = s.kin.overlap, b.overlap_rate[n] = s.kin.overlap_rate;
    b.nx[n] = s.kin.normal.x, b.ny[n] = s.kin.normal.y, b.nz[n] = s.kin.normal.z;
    b.vtx[n] = s.kin.v_tangential.x, b.vty[n] = s.kin.v_tangential.y;
    b.vtz[n] = s.kin.v_tangential.z;
    b.r_eff[n] = s.kin.r_eff, b.m_eff[n] = s.kin.m_eff;
    b.aix[n] = s.arm_i.x, b.aiy[n] = s.arm_i.y, b.aiz[n] = s.arm_i.z;
    b.ri[n] = p.radius[i], b.inertia_i[n] = p.inertia[i];
    b.wix[n] = p.omega[i].x, b.wiy[n] = p.omega[i].y, b.wiz[n] = p.omega[i].z;
    ++n;
  }
  out.touching = n;
}

namespace {
// The lanes of `now` of v, packed, at to[0 .. popcount(now)-1] (`first`: that many low lanes).
[[gnu::target("avx512f")]] inline void compress_store(double* to, __mmask8 now, __mmask8 first,
                                                      __m512d v) noexcept {
  _mm512_mask_storeu_pd(to, first, _mm512_maskz_compress_pd(now, v));
}
} // namespace

// Eight entries per step, each lane one entry. Every operation is wall_gap()'s or sphere_wall()'s,
// in their order (no fused multiply-adds: -ffp-contract=off; negation as a sign flip).
[[gnu::target("avx512f,avx512vl")]] void
select_wall_touching_by_eight(const Wall& wall, const WallContacts& wc, const ParticleStore& p,
                              const double* rows, const Vec3& v_wall, bool holds_apart,
                              std::size_t begin, std::size_t end, PairBatch& b,
                              std::uint32_t* entry, WallSelection& out) noexcept {
  static_assert(sizeof(Vec3) == 3 * sizeof(double));
  const std::uint32_t* particle = wc.particle.data();
  const double* vs = &p.v.data()->x;
  const double* ws = &p.omega.data()->x;
  const bool cylinder = wall.shape == WallShape::cylinder_inner;
  const bool disc = !cylinder && wall.disc_radius > 0.0;
  const __m512d zero = _mm512_setzero_pd(), half = _mm512_set1_pd(0.5);
  const __m512d px = _mm512_set1_pd(wall.point.x), py = _mm512_set1_pd(wall.point.y);
  const __m512d pz = _mm512_set1_pd(wall.point.z);
  const __m512d ix = _mm512_set1_pd(wall.inward.x), iy = _mm512_set1_pd(wall.inward.y);
  const __m512d iz = _mm512_set1_pd(wall.inward.z);
  const Vec3 outward = -wall.inward; // a plane's normal, from the sphere towards the wall
  const __m512d disc2 = _mm512_set1_pd(wall.disc_radius * wall.disc_radius);
  const __m512d die_radius = _mm512_set1_pd(wall.radius), top = _mm512_set1_pd(wall.top);
  const __m512d vwx = _mm512_set1_pd(v_wall.x), vwy = _mm512_set1_pd(v_wall.y);
  const __m512d vwz = _mm512_set1_pd(v_wall.z);
  const __m512i sign = _mm512_set1_epi64(static_cast<long long>(0x8000000000000000ULL));
  const __m512i lane_index = _mm512_set_epi32(0, 0, 0, 0, 0, 0, 0, 0, 7, 6, 5, 4, 3, 2, 1, 0);
  std::size_t n = out.touching;
  double worst = out.worst;
  for (std::size_t k = begin; k < end; k += 8) {
    const std::size_t left = end - k;
    const __mmask8 lanes = first_lanes(left);
    // (The eight indices through a 16-lane load.)
    const __m512i i = _mm512_cvtepu32_epi64(_mm512_castsi512_si256(
        _mm512_maskz_loadu_epi32(static_cast<__mmask16>(lanes), particle + k)));
    // The eight particles' rows of position and radius (masked lanes: particle 0's).
    alignas(64) std::uint64_t slots[8];
    _mm512_store_si512(slots, i);
    __m512d two[4];
    for (std::size_t q = 0; q < 4; ++q) two[q] = two_rows(rows, slots[2 * q], slots[2 * q + 1]);
    __m512d x, y, z, r;
    transpose_rows(two, x, y, z, r);
    __m512d overlap, nx, ny, nz;
    __mmask8 now;
    if (cylinder) {
      // Above the rim a particle meets the rim's circle (rare: an ejection): one at a time.
      if (_mm512_mask_cmp_pd_mask(lanes, z, top, _CMP_NLE_UQ) != 0) {
        _mm256_zeroupper(); // (the scalar code is SSE2: integration_pass.cpp says why)
        out.touching = n, out.worst = worst;
        select_wall_touching_one_by_one(wall, wc, p, v_wall, holds_apart, k, std::min(end, k + 8),
                                        b, entry, out);
        n = out.touching, worst = out.worst;
        continue;
      }
      const __m512d dx = _mm512_sub_pd(x, px), dy = _mm512_sub_pd(y, py);
      const __m512d rho =
          _mm512_sqrt_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)));
      const __mmask8 off_axis = _mm512_cmp_pd_mask(rho, zero, _CMP_GT_OQ);
      nx = _mm512_mask_div_pd(_mm512_set1_pd(1.0), off_axis, dx, rho);
      ny = _mm512_maskz_div_pd(off_axis, dy, rho);
      nz = zero;
      overlap = _mm512_sub_pd(_mm512_add_pd(r, rho), die_radius);
      now = _mm512_mask_cmp_pd_mask(lanes, overlap, zero, _CMP_GT_OQ);
    } else {
      const __m512d dx = _mm512_sub_pd(x, px), dy = _mm512_sub_pd(y, py);
      const __m512d dz = _mm512_sub_pd(z, pz);
      const __m512d s = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, ix), _mm512_mul_pd(dy, iy)),
                                      _mm512_mul_pd(dz, iz));
      overlap = _mm512_sub_pd(r, s);
      nx = _mm512_set1_pd(outward.x), ny = _mm512_set1_pd(outward.y);
      nz = _mm512_set1_pd(outward.z);
      now = _mm512_mask_cmp_pd_mask(lanes, overlap, zero, _CMP_GT_OQ);
      if (disc) { // off the disc: no contact (a NaN distance is not off it, as in wall_gap)
        const __m512d lx = _mm512_sub_pd(dx, _mm512_mul_pd(s, ix));
        const __m512d ly = _mm512_sub_pd(dy, _mm512_mul_pd(s, iy));
        const __m512d lz = _mm512_sub_pd(dz, _mm512_mul_pd(s, iz));
        const __m512d l2 = _mm512_add_pd(
            _mm512_add_pd(_mm512_mul_pd(lx, lx), _mm512_mul_pd(ly, ly)), _mm512_mul_pd(lz, lz));
        now = _mm512_mask_cmp_pd_mask(now, l2, disc2, _CMP_NGT_UQ);
      }
    }
    std::uint64_t flags = 0;
    std::memcpy(&flags, wc.touching.data() + k, left >= 8 ? 8 : left);
    const __m512i was_v = _mm512_cvtepu8_epi64(_mm_cvtsi64_si128(static_cast<long long>(flags)));
    const __mmask8 was = _mm512_mask_test_epi64_mask(lanes, was_v, was_v);
    const auto held = static_cast<__mmask8>(holds_apart ? was & ~now : 0);
    for (unsigned m = was & ~static_cast<unsigned>(now | held) & 0xffu; m != 0; m &= m - 1)
      out.opened_entry[out.opened++] =
          static_cast<std::uint32_t>(k + static_cast<std::size_t>(__builtin_ctz(m)));
    now |= held; // (from here: the lanes that are contacts of the batch)
    if (now == 0) continue;
    if (holds_apart) { // each contact's mark, in lane order as the values are compressed
      std::size_t q = n;
      for (unsigned m = now; m != 0; m &= m - 1, ++q) out.held[q] = (held >> __builtin_ctz(m)) & 1u;
    }
    // The contacts' velocities and spins, each loaded whole (engine/triple_rows.hpp: gathers
    // ran slower on the AMD host) for all eight lanes (a lane past `left` holds particle 0) and
    // kept for the contacts' alone, as are their masses and moments of inertia.
    std::size_t at[8];
    alignas(64) double masses[8] = {}, inertias[8] = {};
    for (std::size_t l = 0; l < 8; ++l) at[l] = 3 * std::size_t{slots[l]};
    for (unsigned m = now; m != 0; m &= m - 1) {
      const auto l = static_cast<std::size_t>(__builtin_ctz(m));
      masses[l] = p.mass[slots[l]], inertias[l] = p.inertia[slots[l]];
    }
    __m512d vx, vy, vz, wx, wy, wz;
    load_triples(vs, at, vx, vy, vz);
    load_triples(ws, at, wx, wy, wz);
    const __m512d mass = _mm512_load_pd(masses), inertia = _mm512_load_pd(inertias);
    // sphere_wall(): the arm, the relative velocity at the contact point, its parts.
    const __m512d arm = _mm512_sub_pd(r, _mm512_mul_pd(half, overlap));
    const __m512d ax = _mm512_mul_pd(arm, nx), ay = _mm512_mul_pd(arm, ny);
    const __m512d az = _mm512_mul_pd(arm, nz);
    const __m512d cx = _mm512_sub_pd(_mm512_mul_pd(wy, az), _mm512_mul_pd(wz, ay));
    const __m512d cy = _mm512_sub_pd(_mm512_mul_pd(wz, ax), _mm512_mul_pd(wx, az));
    const __m512d cz = _mm512_sub_pd(_mm512_mul_pd(wx, ay), _mm512_mul_pd(wy, ax));
    const __m512d rx = _mm512_sub_pd(vwx, _mm512_add_pd(vx, cx));
    const __m512d ry = _mm512_sub_pd(vwy, _mm512_add_pd(vy, cy));
    const __m512d rz = _mm512_sub_pd(vwz, _mm512_add_pd(vz, cz));
    const __m512d vn = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(rx, nx), _mm512_mul_pd(ry, ny)),
                                     _mm512_mul_pd(rz, nz));
    const __m512d rate = _mm512_castsi512_pd(_mm512_xor_epi64(_mm512_castpd_si512(vn), sign));
    const __m512d tx = _mm512_sub_pd(rx, _mm512_mul_pd(vn, nx));
    const __m512d ty = _mm512_sub_pd(ry, _mm512_mul_pd(vn, ny));
    const __m512d tz = _mm512_sub_pd(rz, _mm512_mul_pd(vn, nz));
    // (std::max keeps the worst so far against a NaN ratio, a held lane's: so does the mask)
    const __m512d ratio = _mm512_div_pd(overlap, r);
    const __mmask8 ordered = _mm512_mask_cmp_pd_mask(now, ratio, ratio, _CMP_ORD_Q);
    if (ordered != 0) worst = std::max(worst, _mm512_mask_reduce_max_pd(ordered, ratio));
    const int count = __builtin_popcount(now);
    const auto first = static_cast<__mmask8>((1u << count) - 1u);
    const auto put = [&](double* to, __m512d v) { compress_store(to + n, now, first, v); };
    put(b.overlap, overlap), put(b.overlap_rate, rate);
    put(b.nx, nx), put(b.ny, ny), put(b.nz, nz);
    put(b.vtx, tx), put(b.vty, ty), put(b.vtz, tz);
    put(b.r_eff, r), put(b.m_eff, mass);
    put(b.aix, ax), put(b.aiy, ay), put(b.aiz, az);
    put(b.ri, r), put(b.inertia_i, inertia);
    put(b.wix, wx), put(b.wiy, wy), put(b.wiz, wz);
    // The entries compressed as the values are (engine/pair_selection.cpp says why).
    const __m512i ks = _mm512_add_epi32(_mm512_set1_epi32(static_cast<int>(k)), lane_index);
    _mm512_mask_storeu_epi32(entry + n, first, _mm512_maskz_compress_epi32(now, ks));
    n += static_cast<std::size_t>(count);
  }
  out.touching = n;
  out.worst = worst;
  _mm256_zeroupper(); // (see above)
}

void select_wall_touching(const Wall& wall, const WallContacts& wc, const ParticleStore& p,
                          const double* rows, const Vec3& v_wall, bool holds_apart,
                          std::size_t begin, std::size_t end, PairBatch& batch,
                          std::uint32_t* entry, WallSelection& out) noexcept {
  if (avx512_available())
    select_wall_touching_by_eight(wall, wc, p, rows, v_wall, holds_apart, begin, end, batch, entry,
                                  out);
  else
    select_wall_touching_one_by_one(wall, wc, p, v_wall, holds_apart, begin, end, batch, entry,
                                    out);
}

} // namespace tamp::engine
