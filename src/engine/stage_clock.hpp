#pragma once
// Wall time spent in each stage of the force evaluation, for `tamp bench`: where a step's time
// goes, and a law's cost per contact from the pair stage alone (the per-particle work of the
// integration, the cells and the walls left out). Off by default: then a stage costs one branch.
#include <chrono>
#include <cstdint>
#if defined(__x86_64__) || defined(__i386__)
#include <x86intrin.h>
#endif

namespace tamp::engine {

struct StageSeconds {
  double neighbours = 0.0; // cell search, candidate pairs, history carried over, re-ordering
  double pairs = 0.0;      // pair kinematics, the laws and the forces' sums per particle
  // Of `pairs`, on the batched path: the scan of every candidate pair for touching ones (their
  // distances, the batch's positions and radii), the same for every law; the rest of `pairs` is
  // the touching pairs' own work (their kinematics, the law, the sums), a law's cost per contact.
  // The threads' average, from the time-stamp counter's share of the pair stage.
  double candidate_scan = 0.0;
  double walls = 0.0; // wall entries and forces, the clumps' sums
};

// A cheap clock for many short pieces of a stage: the time-stamp counter where there is one (a
// read costs a few nanoseconds; the system clock, read twice for every batch of pairs, took 3 % of
// a benchmark's run on this project's virtual machine). Ticks become seconds as a share of a stage
// timed by the steady clock.
inline std::uint64_t stage_ticks() noexcept {
#if defined(__x86_64__) || defined(__i386__)
  return __rdtsc();
#else
  return static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count());
#endif
}

// Adds the time from its construction to its destruction to `seconds`, if `on`.
class StageTimer {
public:
  StageTimer(bool on, double& seconds) noexcept : seconds_(on ? &seconds : nullptr) {
    if (seconds_) start_ = std::chrono::steady_clock::now();
  }
  ~StageTimer() {
    if (seconds_)
      *seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  StageTimer(const StageTimer&) = delete;
  StageTimer& operator=(const StageTimer&) = delete;

private:
  double* seconds_;
  std::chrono::steady_clock::time_point start_;
};

} // namespace tamp::engine
