// The choice of a World's thread count from its own step times (engine/thread_count_choice.hpp),
// fed made-up times: which count it picks, that one slow window or a switch's first step does not
// mislead it, how long it holds a choice, and when it probes again.
#include <gtest/gtest.h>

#include <functional>
#include <vector>

#include "engine/thread_count_choice.hpp"

namespace tamp::engine {
namespace {

// Windows of two steps at least (no least time), two rounds, holds of 1 s doubled up to 4 s
// whatever the probe's time.
ThreadChoiceSettings quick() {
  ThreadChoiceSettings s;
  s.window_seconds = 0.0;
  s.window_steps = 2;
  s.rounds = 2;
  s.first_hold_seconds = 1.0;
  s.longest_hold_seconds = 4.0;
  s.hold_per_probe = 0.0;
  return s;
}

// Steps the choice until its probe ends, each step taking cost(threads, step); returns the thread
// counts of the steps.
std::vector<int> run_probe(ThreadCountChoice& c, const std::function<double(int, int)>& cost) {
  std::vector<int> counts;
  for (int step = 0; c.probing() && step < 1000; ++step) {
    counts.push_back(c.threads());
    c.record(cost(c.threads(), step));
  }
  return counts;
}

TEST(ThreadCountChoice, CandidatesArePowersOfTwoAndTheMost) {
  EXPECT_EQ(ThreadCountChoice(1).candidates(), (std::vector<int>{1}));
  EXPECT_EQ(ThreadCountChoice(2).candidates(), (std::vector<int>{1, 2}));
  EXPECT_EQ(ThreadCountChoice(6).candidates(), (std::vector<int>{1, 2, 4, 6}));
  EXPECT_EQ(ThreadCountChoice(8).candidates(), (std::vector<int>{1, 2, 4, 8}));
  EXPECT_EQ(ThreadCountChoice(0).candidates(), (std::vector<int>{1}));
}

TEST(ThreadCountChoice, OneThreadAllowedNeverProbes) {
  ThreadCountChoice c(1, quick());
  EXPECT_FALSE(c.probing());
  for (int k = 0; k < 100; ++k) c.record(1.0);
  c.probe_now();
  EXPECT_FALSE(c.probing());
  EXPECT_EQ(c.threads(), 1);
  EXPECT_EQ(c.steps_on()[0], 100);
}

TEST(ThreadCountChoice, PicksTheCountWhoseStepsCostLeast) {
  for (const int faster : {1, 2}) {
    ThreadCountChoice c(2, quick());
    ASSERT_TRUE(c.probing());
    run_probe(c, [&](int threads, int) { return threads == faster ? 1e-3 : 1.3e-3; });
    EXPECT_FALSE(c.probing());
    EXPECT_EQ(c.threads(), faster);
  }
  ThreadCountChoice wide(6, quick()); // the middle of four candidates
  run_probe(wide, [](int threads, int) { return threads == 4 ? 0.5e-3 : 1e-3; });
  EXPECT_EQ(wide.threads(), 4);
}

TEST(ThreadCountChoice, RoundsAlternateTheirOrderAndSkipEachSwitchsFirstStep) {
  ThreadCountChoice c(2, quick());
  const std::vector<int> counts = run_probe(c, [](int, int) { return 1e-3; });
  // Round one: 1 then 2, round two: 2 then 1; each window two counted steps, with one uncounted
  // step first where the count changed (the first window's too).
  EXPECT_EQ(counts, (std::vector<int>{1, 1, 1, 2, 2, 2, 2, 2, 1, 1, 1}));
  EXPECT_EQ(c.steps_on()[0] + c.steps_on()[1], 11);
}

TEST(ThreadCountChoice, AProbeEndsOnceItsChoiceIsKnown) {
  ThreadChoiceSettings s = quick();
  s.rounds = 3;
  // Two threads faster in every window: after two of the three rounds no third window can change
  // the medians' order (11 steps: the rounds 1 2 and 2 1, each switch with an uncounted step).
  ThreadCountChoice clear(2, s);
  EXPECT_EQ(run_probe(clear, [](int threads, int) { return threads == 2 ? 1e-3 : 2e-3; }).size(),
            11u);
  EXPECT_EQ(clear.threads(), 2);
  // Windows that overlap: all three rounds (the third's 1 needs no switch, its 2 does).
  ThreadCountChoice close(2, s);
  EXPECT_EQ(
      run_probe(close, [](int threads,
                          int step) { return threads == 2 ? 1e-3 : (step < 3 ? 0.9e-3 : 1.1e-3); })
          .size(),
      16u);
  EXPECT_EQ(close.threads(), 2); // medians 1.1 against 1.0 ms
}

TEST(ThreadCountChoice, ASwitchsSlowFirstStepDoesNotCount) {
  ThreadCountChoice c(2, quick());
  int last = 0;
  run_probe(c, [&](int threads, int) {
    const bool switched = threads != last;
    last = threads;
    // Two threads are faster, but their first step after a switch costs a hundred steps.
    return threads == 2 ? (switched ? 0.1 : 1e-3) : 1.5e-3;
  });
  EXPECT_EQ(c.threads(), 2);
}

TEST(ThreadCountChoice, OneSlowWindowDoesNotOutvoteTheOthers) {
  ThreadChoiceSettings s = quick();
  s.rounds = 3;
  ThreadCountChoice c(2, s);
  int ones = 0;
  run_probe(c, [&](int threads, int) {
    if (threads != 1) return 1.2e-3;
    ++ones; // one thread is faster but for its first window (steps 2 and 3) on a busy host
    return ones == 2 || ones == 3 ? 50e-3 : 1e-3;
  });
  EXPECT_EQ(c.threads(), 1);
}

TEST(ThreadCountChoice, HoldsAChoiceThenProbesAgainLongerEachTimeItIsConfirmed) {
  ThreadCountChoice c(2, quick());
  const auto two_faster = [](int threads, int) { return threads == 2 ? 0.125 : 0.25; };
  run_probe(c, two_faster);
  EXPECT_EQ(c.probes(), 1);
  // Held for 1 s of steps: eight steps of 0.125 s.
  const auto hold_steps = [&](const std::function<double(int, int)>& cost) {
    int steps = 0;
    while (!c.probing() && steps < 1000) c.record(cost(c.threads(), steps)), ++steps;
    return steps;
  };
  EXPECT_EQ(hold_steps(two_faster), 8);
  EXPECT_EQ(c.probes(), 2);
  run_probe(c, two_faster); // confirmed: held twice as long, then four times, no longer
  EXPECT_EQ(hold_steps(two_faster), 16);
  run_probe(c, two_faster);
  EXPECT_EQ(hold_steps(two_faster), 32);
  run_probe(c, two_faster);
  EXPECT_EQ(hold_steps(two_faster), 32);
  // The bed changed: one thread is now faster; the new choice is held for the first hold again.
  const auto one_faster = [](int threads, int) { return threads == 1 ? 0.125 : 0.25; };
  run_probe(c, one_faster);
  EXPECT_EQ(c.threads(), 1);
  EXPECT_EQ(hold_steps(one_faster), 8);
}

TEST(ThreadCountChoice, ALongProbeIsHeldAtLeastItsTimesTheSettingsFactor) {
  ThreadChoiceSettings s = quick();
  s.hold_per_probe = 50.0;
  ThreadCountChoice c(2, s);
  // Steps of 0.5 s (a large bed): the probe's 11 steps take 5.5 s, so the choice is held for
  // 275 s, not the first hold's 1 s.
  run_probe(c, [](int, int) { return 0.5; });
  EXPECT_DOUBLE_EQ(c.hold_seconds(), 275.0);
  ThreadCountChoice quick_steps(2, s); // steps of 1 ms: the first hold
  run_probe(quick_steps, [](int, int) { return 1e-3; });
  EXPECT_DOUBLE_EQ(quick_steps.hold_seconds(), 1.0);
}

TEST(ThreadCountChoice, ProbeNowProbesAtTheNextStep) {
  ThreadCountChoice c(2, quick());
  run_probe(c, [](int threads, int) { return threads == 2 ? 1e-3 : 2e-3; });
  ASSERT_FALSE(c.probing());
  c.record(1e-3);
  c.probe_now();
  EXPECT_TRUE(c.probing());
  EXPECT_EQ(c.threads(), 1); // a probe starts from its first candidate
  EXPECT_EQ(c.probes(), 2);
  c.probe_now(); // already probing: no new probe
  EXPECT_EQ(c.probes(), 2);
}

} // namespace
} // namespace tamp::engine
