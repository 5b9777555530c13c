#pragma once
// acos(r) for r in [0, 1] in plain arithmetic: no call and no branch, so that a loop over many r
// vectorises, and every caller (a law contact by contact, or its batched normal part) gets the
// same bits. Within 1.15 ulp of the exact value (libm's acos: 1 ulp); checked against std::acos
// in tests/unit/arc_cosine_test.cpp.
//
//   r <= 1/2: acos(r) = pi/2 - asin(r)
//   r >  1/2: acos(r) = 2 asin(s),  s = sqrt((1 - r)/2) <= 1/2
// with asin(x) = x + x z P(z), z = x^2 <= 1/4, and P the degree-12 polynomial interpolating
// (asin(x) - x)/x^3 at the Chebyshev points of [0, 1/4] (fitted at 50 digits; its own error is
// 1.5e-17 of P).
#include <cmath>

namespace tamp {

inline double arc_cosine(double r) noexcept {
  constexpr double kHalfPi = 1.5707963267948966;
  const bool small = r <= 0.5;
  // (both sides in every lane; on the small side the root's argument is >= 1/4)
  const double x = small ? r : std::sqrt((1.0 - r) * 0.5);
  const double z = x * x;
  // P by Estrin's scheme: pairs, then pairs of pairs, with z^2, z^4, z^8; a chain of 4
  // multiply-adds instead of Horner's 12 (the loop that calls it is bound by that latency).
  const double z2 = z * z, z4 = z2 * z2, z8 = z4 * z4;
  const double q0 = 0.16666666666666669 + 0.07499999999998433 * z;
  const double q1 = 0.04464285714635543 + 0.030381944138531247 * z;
  const double q2 = 0.02237217294214989 + 0.017352392720869973 * z;
  const double q3 = 0.013971212973552933 + 0.011479177415184906 * z;
  const double q4 = 0.01032281435018578 + 0.005457506718640358 * z;
  const double q5 = 0.01740087944269402 - 0.014851887071247204 * z;
  const double q6 = 0.028757851367421566;
  const double r0 = q0 + q1 * z2, r1 = q2 + q3 * z2, r2 = q4 + q5 * z2;
  const double p = (r0 + r1 * z4) + (r2 + q6 * z4) * z8;
  const double arc = x + x * z * p; // asin(x)
  return small ? kHalfPi - arc : 2.0 * arc;
}

} // namespace tamp
