#include "io/progress.hpp"

#include <algorithm>
#include <cstdio>
#include <fmt/format.h>
#include <unistd.h>

namespace tamp::io {

namespace {
std::string clock_text(double seconds) {
  if (!(seconds >= 0) || seconds > 1e7) return "--:--";
  const long s = static_cast<long>(seconds + 0.5);
  return s >= 3600 ? fmt::format("{}:{:02}:{:02}", s / 3600, (s / 60) % 60, s % 60)
                   : fmt::format("{}:{:02}", s / 60, s % 60);
}
} // namespace

Progress::Progress(bool enabled) : enabled_(enabled), tty_(isatty(fileno(stderr)) != 0) {}

void Progress::start_stage(const std::string& name, std::size_t index, std::size_t count) {
  stage_ = name;
  index_ = index;
  count_ = count;
  stage_start_ = last_draw_ = std::chrono::steady_clock::now();
}

void Progress::update(double sim_time, double fraction) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_draw_).count();
  if (since < (tty_ ? 0.2 : 5.0)) return;
  last_draw_ = now;
  draw(sim_time, fraction, false);
}

void Progress::end_stage(double sim_time) {
  if (enabled_) draw(sim_time, 1.0, true);
}

void Progress::draw(double sim_time, double fraction, bool final) {
  fraction = std::clamp(fraction, 0.0, 1.0);
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - stage_start_).count();
  const double eta = fraction > 1e-3 ? elapsed * (1.0 - fraction) / fraction : -1.0;
  constexpr int kWidth = 24;
  const int filled = static_cast<int>(fraction * kWidth);
  const std::string bar = std::string(static_cast<std::size_t>(filled), '#') +
                          std::string(static_cast<std::size_t>(kWidth - filled), '-');
  const std::string line =
      final ? fmt::format("[{}/{}] {:<8} t = {:.6f} s  [{}] done in {}", index_, count_, stage_,
                          sim_time, bar, clock_text(elapsed))
            : fmt::format("[{}/{}] {:<8} t = {:.6f} s  [{}] {:3.0f}%  ETA {}", index_, count_,
                          stage_, sim_time, bar, 100.0 * fraction, clock_text(eta));
  if (tty_)
    fmt::print(stderr, "\r{:<80}{}", line, final ? "\n" : "");
  else
    fmt::print(stderr, "{}\n", line);
  std::fflush(stderr);
}

} // namespace tamp::io
