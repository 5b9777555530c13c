#pragma once
// Whether this processor runs AVX-512 (F, and VL for the masked 256-bit loads of the pairs'
// gather): the one test that chooses the hand-written kernels (the candidate pairs' scan, the
// walls' scan, the pairs' gather, the particles' pass) over their scalar twins. Every AVX-512
// processor since Skylake's Xeons has both.
#include <cstddef>

namespace tamp::engine {

inline bool avx512_available() noexcept {
  static const bool available =
      __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl");
  return available;
}

// The mask of an eight's first `left` lanes (all eight where left >= 8): the last, partial eight
// of a kernel's run.
inline unsigned char first_lanes(std::size_t left) noexcept {
  return static_cast<unsigned char>(left >= 8 ? 0xffu : (1u << left) - 1u);
}

} // namespace tamp::engine
