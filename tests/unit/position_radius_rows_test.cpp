// The pair scan's rows of position and radius (engine/position_radius_rows.hpp): 32-byte aligned
// whatever the size, each row a particle's x, y, z and r.
#include <cstdint>
#include <gtest/gtest.h>

#include "engine/position_radius_rows.hpp"

namespace tamp_tests::unit_position_radius_rows_test {

using namespace tamp;
using namespace tamp::engine;

TEST(PositionRadiusRows, EachRowIsAParticlesPositionAndRadiusAligned) {
  ParticleStore p;
  PositionRadiusRows rows;
  for (const std::size_t n : {1u, 2u, 7u, 64u, 1000u, 3u}) { // growing, then shrinking
    p = ParticleStore{};
    for (std::size_t i = 0; i < n; ++i) {
      const double s = static_cast<double>(i);
      p.add(static_cast<std::int64_t>(i), {s, 2 * s, -s}, 0.5 + s, 1000.0, 0);
    }
    rows.resize(n);
    rows.copy(p, 0, n);
    ASSERT_EQ(rows.size(), n);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(rows.data()) % 32, 0u) << n;
    for (std::size_t i = 0; i < n; ++i) {
      const double* row = rows.data() + PositionRadiusRows::kWidth * i;
      EXPECT_EQ(row[0], p.x[i].x);
      EXPECT_EQ(row[1], p.x[i].y);
      EXPECT_EQ(row[2], p.x[i].z);
      EXPECT_EQ(row[3], p.radius[i]);
    }
  }
}

} // namespace tamp_tests::unit_position_radius_rows_test
