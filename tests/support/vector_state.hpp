#pragma once
// Whether the upper halves of the vector registers (ymm/zmm 0-15 beyond their low 128 bits) are in
// their initial state, as after VZEROUPPER: a kernel that returns with them dirty makes every
// legacy-SSE instruction after it slow (the rest of the engine is compiled for SSE2): a kernel
// that returned so once doubled the time of the neighbour-list rebuild that followed it. Read
// from XINUSE (XGETBV with ECX = 1: bit 2, the upper YMM halves; bit 6, the upper ZMM halves);
// on a processor without it the answer is true.
#include <cpuid.h>
#include <cstdint>

namespace tamp::test {

inline bool upper_vector_state_clean() {
#if defined(__SANITIZE_ADDRESS__)
  // The sanitizer build is -O1, where GCC inserts no vzeroupper of its own (its pass runs with
  // -fexpensive-optimizations, -O2 and up): only the kernels' explicit ones would hold there,
  // and that build's speed is not what it tests.
  return true;
#else
  unsigned eax = 0, ebx = 0, ecx = 0, edx = 0;
  if (__get_cpuid_count(0xd, 1, &eax, &ebx, &ecx, &edx) == 0 || (eax & 0x4u) == 0) return true;
  std::uint32_t low = 0, high = 0;
  asm volatile("xgetbv" : "=a"(low), "=d"(high) : "c"(1));
  return (low & 0x44u) == 0;
#endif
}

} // namespace tamp::test
