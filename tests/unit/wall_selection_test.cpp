// The scan of a wall's entries (engine/wall_selection.hpp): eight at a time selects the same
// contacts, with the same bits of every kinematic value, the same opened entries and the same
// largest overlap ratio as one at a time, for a die wall (with particles above its rim and on its
// axis), a punch's disc and an unbounded plane, for every start and length of a run, with NaN
// positions and a sphere at rest, for a law that holds nothing beyond contact and for one that
// holds its contacts apart (the same held ones); and it returns with the vector registers' upper
// halves clean.
#include <cmath>
#include <gtest/gtest.h>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "engine/avx512.hpp"
#include "engine/position_radius_rows.hpp"
#include "engine/wall_selection.hpp"
#include "support/same_bits.hpp"
#include "support/vector_state.hpp"

namespace tamp_tests::unit_wall_selection_test {

using namespace tamp;
using namespace tamp::engine;
using test::same_bits;
using test::upper_vector_state_clean;

namespace {

struct Scene {
  Wall wall;
  ParticleStore p;
  WallContacts wc;
  PositionRadiusRows rows; // of p, for the scan eight at a time
};

// A die of radius 1 (rim at z = 1.5), a punch face at z = 0.2 facing up with a disc of radius
// 0.8, or the same plane unbounded, tilted; 120 spheres of radii 0.05-0.15 placed so that about
// half of the entries touch, every other particle an entry, a third touching "at the last
// evaluation". Sphere 10 has a NaN position; in the die, spheres 30 and 32 are above the rim (30
// touching it) and sphere 12 is on the axis.
Scene scene(WallShape shape, bool bounded, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Scene s;
  s.wall.shape = shape;
  s.wall.name = "w";
  if (shape == WallShape::cylinder_inner) {
    s.wall.point = {0.01, -0.02, 0.0};
    s.wall.radius = 1.0;
    s.wall.top = 1.5;
  } else {
    s.wall.point = {0.03, 0.01, 0.2};
    s.wall.inward = bounded ? Vec3{0.0, 0.0, 1.0} : Vec3{0.6, 0.0, 0.8};
    s.wall.disc_radius = bounded ? 0.8 : 0.0;
  }
  const std::size_t n = 120;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = 0.05 + 0.1 * u(rng);
    Vec3 x;
    if (shape == WallShape::cylinder_inner) {
      const double angle = 2.0 * M_PI * u(rng), rho = 1.0 - r + 0.1 * (u(rng) - 0.5);
      x = {s.wall.point.x + rho * std::cos(angle), s.wall.point.y + rho * std::sin(angle),
           1.4 * u(rng)};
    } else {
      const double lateral = 1.2 * u(rng), angle = 2.0 * M_PI * u(rng);
      const Vec3 along{lateral * std::cos(angle), lateral * std::sin(angle), 0.0};
      x = s.wall.point + along + (r + 0.1 * (u(rng) - 0.5)) * s.wall.inward;
    }
    s.p.add(static_cast<std::int64_t>(i), x, r, 1000.0, 0);
    s.p.v[i] = {u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5};
    s.p.omega[i] = {10 * (u(rng) - 0.5), 10 * (u(rng) - 0.5), 10 * (u(rng) - 0.5)};
  }
  s.p.x[10].x = std::numeric_limits<double>::quiet_NaN();
  s.p.v[14] = {}, s.p.omega[14] = {}; // at rest: against a wall at rest, a rate of -0
  if (shape == WallShape::cylinder_inner) {
    s.p.x[30] = {s.wall.point.x + 0.98, s.wall.point.y, 1.52};
    s.p.x[32].z = 1.6;
    s.p.x[12] = {s.wall.point.x, s.wall.point.y, 0.5};
    s.p.radius[12] = 1.01; // on the axis, and touching
  }
  for (std::uint32_t i = 0; i < n; i += 2) {
    s.wc.particle.push_back(i);
    s.wc.touching.push_back(u(rng) < 0.33 ? 1 : 0);
  }
  s.rows.resize(n);
  s.rows.copy(s.p, 0, n);
  return s;
}

void expect_same(bool holds_apart, const WallSelection& a, const PairBatch& ba,
                 const std::uint32_t* ea, const WallSelection& b, const PairBatch& bb,
                 const std::uint32_t* eb) {
  ASSERT_EQ(a.touching, b.touching);
  ASSERT_EQ(a.opened, b.opened);
  EXPECT_TRUE(same_bits(a.worst, b.worst)) << a.worst << " " << b.worst;
  for (std::size_t o = 0; o < a.opened; ++o) EXPECT_EQ(a.opened_entry[o], b.opened_entry[o]);
  const auto arrays = [](const PairBatch& x) {
    return std::vector<const double*>{
        x.overlap, x.overlap_rate, x.nx,  x.ny,  x.nz, x.vtx,       x.vty, x.vtz, x.r_eff,
        x.m_eff,   x.aix,          x.aiy, x.aiz, x.ri, x.inertia_i, x.wix, x.wiy, x.wiz};
  };
  const auto va = arrays(ba), vb = arrays(bb);
  for (std::size_t q = 0; q < a.touching; ++q) {
    EXPECT_EQ(ea[q], eb[q]) << "contact " << q;
    if (holds_apart && q >= 3) {
      EXPECT_EQ(a.held[q], b.held[q]) << "contact " << q;
    }
    for (std::size_t v = 0; v < va.size(); ++v)
      EXPECT_TRUE(same_bits(va[v][q], vb[v][q]))
          << "contact " << q << " value " << v << ": " << va[v][q] << " vs " << vb[v][q];
  }
}

} // namespace

TEST(WallSelection, EightAtATimeSelectsWhatOneAtATimeDoes) {
  if (!avx512_available()) GTEST_SKIP() << "no AVX-512 on this machine";
  for (const bool holds_apart : {false, true})
    for (const Vec3 v_wall : {Vec3{0.0, 0.0, -0.05}, Vec3{}})
      for (const auto& [shape, bounded] :
           {std::pair{WallShape::cylinder_inner, false}, std::pair{WallShape::plane, true},
            std::pair{WallShape::plane, false}}) {
        std::size_t selected = 0, opened = 0, entries = 0, held = 0;
        for (const unsigned seed : {1u, 2u}) {
          const Scene s = scene(shape, bounded, seed);
          entries += s.wc.size();
          for (std::size_t begin = 0; begin < 9; ++begin)
            for (std::size_t length = 0; begin + length <= s.wc.size() && length <= 44; ++length) {
              PairBatch ba, bb;
              std::uint32_t ea[PairBatch::kCapacity], eb[PairBatch::kCapacity];
              WallSelection a, b;
              a.touching = b.touching = 3; // appended after what the batch holds
              a.worst = b.worst = 1e-3;
              select_wall_touching_one_by_one(s.wall, s.wc, s.p, v_wall, holds_apart, begin,
                                              begin + length, ba, ea, a);
              select_wall_touching_by_eight(s.wall, s.wc, s.p, s.rows.data(), v_wall, holds_apart,
                                            begin, begin + length, bb, eb, b);
              EXPECT_TRUE(upper_vector_state_clean());
              expect_same(holds_apart, a, ba, ea, b, bb, eb);
              selected += a.touching - 3, opened += a.opened;
              for (std::size_t q = 3; holds_apart && q < a.touching; ++q) held += a.held[q];
            }
        }
        // The cases were there: contacts and open entries, opened ones.
        const std::string what = shape == WallShape::cylinder_inner ? "die"
                                 : bounded                          ? "disc"
                                                                    : "plane";
        EXPECT_GT(selected, 2000u) << what;
        // Held apart, an entry that touched is held, not opened.
        if (holds_apart) {
          EXPECT_EQ(opened, 0u) << what;
          EXPECT_GT(held, 300u) << what;
        } else {
          EXPECT_GT(opened, 300u) << what;
        }
        EXPECT_LT(selected, 9 * 45 * entries / 2) << what << ": not every entry touches";
      }
}

TEST(WallSelection, TheRimAndTheAxisAreMet) {
  const Scene s = scene(WallShape::cylinder_inner, false, 1);
  PairBatch b;
  std::uint32_t entry[PairBatch::kCapacity];
  WallSelection out;
  select_wall_touching(s.wall, s.wc, s.p, s.rows.data(), {}, false, 0, s.wc.size(), b, entry, out);
  bool axis = false, rim = false;
  for (std::size_t q = 0; q < out.touching; ++q) {
    const std::uint32_t i = s.wc.particle[entry[q]];
    axis = axis || (i == 12 && b.nx[q] == 1.0 && b.ny[q] == 0.0);
    rim = rim || i == 30;
  }
  EXPECT_TRUE(axis) << "the sphere on the axis touches along +x";
  EXPECT_TRUE(rim) << "the sphere above the rim touches the rim";
}

} // namespace tamp_tests::unit_wall_selection_test
