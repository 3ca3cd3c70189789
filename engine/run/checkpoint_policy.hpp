// SPDX-License-Identifier: GPL-3.0-or-later
// The run's checkpoint policy: where checkpoints go, when they are due, writing them, warnings.
#pragma once
#include <chrono>
#include <cstddef>
#include <string>

#include "components/world.hpp"
#include "engine/checkpoint/checkpoint.hpp"
#include "engine/scene/scene_spec.hpp"

namespace gouge {

class RunOutput;
struct RunOptions;

// Checkpoints of one run session: to RunOptions::checkpoint_path, else [checkpoint] file,
// else beside the results file (RESULTS.checkpoint.h5), else none; due every
// [checkpoint] every_steps steps and every every_wall wall seconds, and at a clean stop.
class CheckpointPolicy {
 public:
  using Clock = std::chrono::steady_clock;

  // The header of this run's checkpoints (build, scene, world, results file, dt, threads) and
  // their path (check_run_files checks it against the run's other files).
  CheckpointPolicy(const SceneSpec& spec, const World& world, const RunOptions& options);

  // What a checkpoint of this run must fit (read_checkpoint's `expected`).
  const CheckpointHeader& header() const { return header_; }
  // "" without checkpoints.
  const std::string& path() const { return path_; }
  // The last one written this session ("" if none) and how many.
  const std::string& last() const { return last_; }
  std::size_t written() const { return written_; }

  // The wall interval counts from `t0`, the session's start.
  void start(Clock::time_point t0) { last_write_ = t0; }
  // Whether a checkpoint is due after step `done` of `steps`, at wall time `now` (none after
  // the last step: the run is over).
  bool due(Step done, Step steps, Clock::time_point now) const;
  // Writes one of the state after the last step, `world` and `cursor`, the results file
  // synced first so that every row the checkpoint counts is on disk. Throws
  // std::runtime_error if it cannot be written.
  void write(const World& world, const RunCursor& cursor, RunOutput& output);
  // Writes a due one; if that fails, warns and the run goes on (the previous checkpoint is
  // still there, the results file intact).
  void write_or_warn(const World& world, const RunCursor& cursor, RunOutput& output);
  // A clean stop: writes one, or warns that there is no checkpoint file.
  void write_at_stop(const World& world, const RunCursor& cursor, RunOutput& output);

 private:
  CheckpointHeader header_;
  std::string path_;
  Step every_steps_ = 0;
  double every_wall_ = 0;
  Clock::time_point last_write_;
  std::string last_;
  std::size_t written_ = 0;
};

}  // namespace gouge
