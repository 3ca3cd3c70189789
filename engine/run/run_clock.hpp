// SPDX-License-Identifier: GPL-3.0-or-later
// The run's wall clock: progress lines with an ETA, seconds summed over sessions, the profile.
#pragma once
#include <chrono>
#include <string>
#include <vector>

#include "components/world.hpp"
#include "engine/checkpoint/checkpoint.hpp"

namespace gouge {

// Started when the run's session starts stepping. Wall and per-system seconds count those of
// the sessions before (a resumed run's cursor) too.
class RunClock {
 public:
  using Clock = std::chrono::steady_clock;

  // `cursor`: the seconds so far (zero for a new run), for `systems` systems; the session
  // starts at step `first_step`. Progress lines (when `progress`) come every
  // `progress_interval` wall seconds.
  RunClock(const RunCursor& cursor, std::size_t systems, Step first_step, bool progress,
           double progress_interval);

  Clock::time_point start() const { return t0_; }
  // Wall seconds of this session so far.
  double elapsed() const;
  // Wall seconds of the sessions before this one.
  double wall_before() const { return wall_before_; }
  // The per-system seconds of this session (`session`) plus those of the sessions before.
  std::vector<double> system_seconds(std::vector<double> session) const;

  // After step `done` of `steps` (at time t, s; wall time `now`): a progress line when one
  // is due.
  void progress(Clock::time_point now, Step done, Step steps, double t);
  // The per-system profile line: wall seconds inside each system's run(), `systems` order,
  // over `steps` steps (systems that run side by side in the graph overlap, so the shares
  // need not add up to the step time).
  static void profile(const std::vector<std::string>& systems, const std::vector<double>& seconds,
                      Step steps);

 private:
  Clock::time_point t0_;
  Clock::time_point last_progress_;
  double wall_before_ = 0;
  std::vector<double> seconds_before_;
  Step first_step_ = 0;
  bool progress_ = true;
  double progress_interval_ = 0;
};

}  // namespace gouge
