#pragma once
// The progress line a user watches: stage, simulated time, completion and ETA of the stage.
// On a terminal it redraws one line; otherwise (logs, CI) it prints a line every few seconds.
#include <chrono>
#include <string>

namespace tamp::io {

class Progress {
public:
  explicit Progress(bool enabled);
  void start_stage(const std::string& name, std::size_t index, std::size_t count);
  // fraction: the stage's own estimate of how far it is, in [0, 1].
  void update(double sim_time, double fraction);
  void end_stage(double sim_time);

private:
  void draw(double sim_time, double fraction, bool final);
  bool enabled_, tty_;
  std::string stage_;
  std::size_t index_ = 0, count_ = 0;
  std::chrono::steady_clock::time_point stage_start_, last_draw_;
};

} // namespace tamp::io
