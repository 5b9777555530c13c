#include "engine/thread_count_choice.hpp"

#include <algorithm>

namespace tamp::engine {

namespace {
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
} // namespace

ThreadCountChoice::ThreadCountChoice(int most, ThreadChoiceSettings settings)
    : settings_(settings) {
  most = std::max(most, 1);
  for (int t = 1; t < most; t *= 2) candidates_.push_back(t);
  candidates_.push_back(most);
  steps_on_.assign(candidates_.size(), 0);
  settings_.rounds = std::max(settings_.rounds, 1);
  hold_seconds_ = settings_.first_hold_seconds;
  chosen_ = candidates_.size() - 1; // until the first probe has measured: all of them
  current_ = chosen_;
  if (candidates_.size() > 1) start_probe();
}

std::size_t ThreadCountChoice::candidate_of_window(std::size_t w) const noexcept {
  const std::size_t n = candidates_.size(), round = w / n, k = w % n;
  return round % 2 == 0 ? k : n - 1 - k;
}

void ThreadCountChoice::start_probe() {
  probing_ = true;
  ++probes_;
  per_step_.assign(candidates_.size(), {});
  window_ = 0;
  window_seconds_ = 0.0;
  probe_seconds_ = 0.0;
  window_steps_ = 0;
  current_ = candidate_of_window(0);
  skip_step_ = true; // the first step on a new count pays for the switch (its splits, its caches)
}

void ThreadCountChoice::probe_now() {
  if (candidates_.size() > 1 && !probing_) start_probe();
}

void ThreadCountChoice::record(double seconds) {
  ++steps_on_[current_];
  if (!probing_) {
    held_seconds_ += seconds;
    if (held_seconds_ >= hold_seconds_) start_probe();
    return;
  }
  probe_seconds_ += seconds;
  if (skip_step_) {
    skip_step_ = false;
    return;
  }
  window_seconds_ += seconds;
  ++window_steps_;
  if (window_seconds_ >= settings_.window_seconds && window_steps_ >= settings_.window_steps)
    next_window();
}

void ThreadCountChoice::next_window() {
  per_step_[current_].push_back(window_seconds_ / static_cast<double>(window_steps_));
  window_seconds_ = 0.0;
  window_steps_ = 0;
  const std::size_t windows = candidates_.size() * static_cast<std::size_t>(settings_.rounds);
  if (++window_ == windows || decided()) {
    finish_probe();
    return;
  }
  const std::size_t next = candidate_of_window(window_);
  if (next != current_) skip_step_ = true;
  current_ = next;
}

bool ThreadCountChoice::decided() const {
  // After whole rounds, past half of them: a candidate whose every window so far cost less than
  // every other candidate's has the least median whatever the rounds left measure (more than half
  // of each one's windows are in), so they are not run.
  const std::size_t n = candidates_.size();
  const std::size_t rounds = static_cast<std::size_t>(settings_.rounds);
  if (window_ % n != 0 || 2 * (window_ / n) <= rounds) return false;
  for (std::size_t a = 0; a < n; ++a) {
    const double worst_a = *std::max_element(per_step_[a].begin(), per_step_[a].end());
    bool below_all = true;
    for (std::size_t b = 0; b < n && below_all; ++b)
      if (b != a) below_all = worst_a < *std::min_element(per_step_[b].begin(), per_step_[b].end());
    if (below_all) return true;
  }
  return false;
}

void ThreadCountChoice::finish_probe() {
  std::size_t best = 0;
  double best_cost = median(per_step_[0]);
  for (std::size_t k = 1; k < candidates_.size(); ++k) {
    const double cost = median(per_step_[k]);
    if (cost < best_cost) best = k, best_cost = cost;
  }
  // A choice that a probe confirms is held twice as long each time; a new one from the start.
  const double hold = chosen_before_ && best == chosen_
                          ? std::min(2.0 * hold_seconds_, settings_.longest_hold_seconds)
                          : settings_.first_hold_seconds;
  hold_seconds_ = std::max(hold, settings_.hold_per_probe * probe_seconds_);
  chosen_ = best;
  chosen_before_ = true;
  current_ = best;
  probing_ = false;
  held_seconds_ = 0.0;
}

} // namespace tamp::engine
