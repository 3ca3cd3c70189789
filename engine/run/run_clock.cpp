// SPDX-License-Identifier: GPL-3.0-or-later
// The run's wall clock: progress lines with an ETA, seconds summed over sessions, the profile.
#include "engine/run/run_clock.hpp"

#include <spdlog/spdlog.h>

#include <cstdio>

namespace gouge {

namespace {

std::string format_duration(double s) {
  char buf[32];
  const long t = static_cast<long>(s + 0.5);
  std::snprintf(buf, sizeof buf, "%02ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  return buf;
}

}  // namespace

RunClock::RunClock(const RunCursor& cursor, std::size_t systems, Step first_step, bool progress,
                   double progress_interval)
    : wall_before_(cursor.wall_seconds),
      seconds_before_(cursor.system_seconds),
      first_step_(first_step),
      progress_(progress),
      progress_interval_(progress_interval) {
  seconds_before_.resize(systems, 0.0);
  t0_ = Clock::now();
  last_progress_ = t0_;
}

double RunClock::elapsed() const {
  return std::chrono::duration<double>(Clock::now() - t0_).count();
}

std::vector<double> RunClock::system_seconds(std::vector<double> session) const {
  for (std::size_t k = 0; k < session.size(); ++k) session[k] += seconds_before_[k];
  return session;
}

void RunClock::progress(Clock::time_point now, Step done, Step steps, double t) {
  if (progress_ && std::chrono::duration<double>(now - last_progress_).count() > progress_interval_) {
    last_progress_ = now;
    const double el = std::chrono::duration<double>(now - t0_).count();
    const double rate = static_cast<double>(done - first_step_) / el;
    spdlog::info("t = {:.6g} s  step {}/{} ({:.1f} %)  {:.0f} steps/s  ETA {}", t, done, steps,
                 100.0 * static_cast<double>(done) / static_cast<double>(steps), rate,
                 format_duration(static_cast<double>(steps - done) / rate));
  }
}

void RunClock::profile(const std::vector<std::string>& systems, const std::vector<double>& seconds,
                       Step steps) {
  std::string line;
  for (std::size_t k = 0; k < systems.size(); ++k) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s%s %.3g s (%.1f us/step)", k ? ", " : "", systems[k].c_str(),
                  seconds[k], steps > 0 ? 1e6 * seconds[k] / static_cast<double>(steps) : 0.0);
    line += buf;
  }
  spdlog::info("profile: {}", line);
}

}  // namespace gouge
