#pragma once
// Whether this processor runs AVX-512 (F): the one test that chooses the hand-written kernels
// (the candidate pairs' scan, the walls' scan, the particles' pass) over their scalar twins.
namespace tamp::engine {

inline bool avx512_available() noexcept {
  static const bool available = __builtin_cpu_supports("avx512f");
  return available;
}

} // namespace tamp::engine
