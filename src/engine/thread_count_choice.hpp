#pragma once
// How many threads a World steps on, chosen by timing its own steps: a probe runs a few windows of
// steps on each candidate count (1, 2, 4, ... up to the most allowed), takes the one whose median
// window costs least per step, holds it a while, then probes again.
//
// Why measure instead of a rule: whether a second thread pays depends on the bed and on the host
// as much as on the work. On a host whose two cores are 440 ns apart (a cache line's round trip),
// a 3,255-particle die ran 15-25 % slower on two threads than on one (each step's barriers and the
// lines that cross between the cores cost more than half a step's work), while a 50,000-particle
// bed ran 2.1 times faster. No particle count marks the crossing on every host.
//
// The choice changes no result: the engine's results are the same bits on any number of threads.
// Only the wall-clock time depends on it.
#include <cstdint>
#include <vector>

namespace tamp::engine {

struct ThreadChoiceSettings {
  double window_seconds = 0.03;     // a probe's window lasts at least this long (of step time) ...
  std::int64_t window_steps = 8;    // ... and at least this many steps
  int rounds = 3;                   // windows per candidate in a probe (their median is compared)
  double first_hold_seconds = 20.0; // the choice held after a probe that changed it
  double longest_hold_seconds = 160.0; // doubled up to this while probes confirm it
  // And never less than this many times the probe's own time: on a bed whose step takes 0.2 s a
  // probe takes 10 s, half of it on the worse counts (about 2 % of the time held).
  double hold_per_probe = 50.0;
};

class ThreadCountChoice {
public:
  // Candidates 1, 2, 4, ... and `most` (at least 1).
  explicit ThreadCountChoice(int most, ThreadChoiceSettings settings = {});

  // The thread count for the next step.
  int threads() const noexcept { return candidates_[current_]; }
  // The step just run on threads() took `seconds`.
  void record(double seconds);
  // Probes at the next step (a new stage: the bed's work per step may have changed).
  void probe_now();

  int most() const noexcept { return candidates_.back(); }
  bool probing() const noexcept { return probing_; }
  const std::vector<int>& candidates() const noexcept { return candidates_; }
  // Steps run on each candidate so far, probes included.
  const std::vector<std::int64_t>& steps_on() const noexcept { return steps_on_; }
  std::int64_t probes() const noexcept { return probes_; }
  // How long the present choice is held, in seconds of steps (after a probe).
  double hold_seconds() const noexcept { return hold_seconds_; }

private:
  void start_probe();
  void next_window();
  void finish_probe();
  bool decided() const; // the probe's choice is known before its last rounds
  // The candidate of window w of the probe: the rounds alternate their order (A B, B A, A B, ...)
  // so that a drift of the host's speed falls on both alike and a switch is saved per round.
  std::size_t candidate_of_window(std::size_t w) const noexcept;

  std::vector<int> candidates_;
  ThreadChoiceSettings settings_;
  std::vector<std::int64_t> steps_on_;
  std::vector<std::vector<double>> per_step_; // per candidate, this probe's windows [s per step]
  std::size_t current_ = 0, chosen_ = 0, window_ = 0;
  bool probing_ = false, chosen_before_ = false, skip_step_ = false;
  double window_seconds_ = 0.0, held_seconds_ = 0.0, hold_seconds_ = 0.0, probe_seconds_ = 0.0;
  std::int64_t window_steps_ = 0, probes_ = 0;
};

} // namespace tamp::engine
