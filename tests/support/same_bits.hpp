#pragma once
// Whether two doubles are the same bits (not only equal: -0.0 and 0.0 differ, a NaN matches its
// own bits). The batched kernels must give the scalar path's results exactly.
#include <cstring>

namespace tamp::test {

inline bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

} // namespace tamp::test
