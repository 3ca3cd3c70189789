// SPDX-License-Identifier: GPL-3.0-or-later
// The system interface: a named step of the simulation that declares the columns it reads and
// writes. The engine derives the step graph from these declarations; a system touches nothing
// it has not declared.
#pragma once
#include <string>
#include <string_view>
#include <vector>

#include "components/ids.hpp"
#include "physics/blocks.hpp"

namespace gouge {

// Resources are the column groups of components/resources.hpp (res::node_position, ...); the
// step graph refuses a name that is not in that catalogue. A system declares every column it
// reads during run(), the immutable ones included, and every column it writes.
struct Access {
  std::vector<std::string> reads;
  std::vector<std::string> writes;
};

struct StepContext {
  Step step = 0;     // the step being taken: state goes from step to step + 1
  double time = 0;   // s, time of the state at `step`
  double dt = 0;     // s
  bool sample = true;  // the state at `step` is a time-series sample: sampling systems
                       // (energy, probes, sensors) run; the run loop sets it per stage rate
};

class System {
 public:
  virtual ~System() = default;
  virtual std::string_view name() const = 0;
  virtual Access access() const = 0;
  // Runs one step. May use tbb::parallel_for inside; must be deterministic for any thread count.
  virtual void run(const StepContext& ctx) = 0;
  // Cadence: the graph calls run() only on steps that are multiples of every() (>= 1). The node
  // stays in the graph on the other steps and is passed through without calling run().
  virtual Step every() const { return 1; }
  // Sampling systems (energy, probes, sensors) run only on sample steps (StepContext::sample,
  // set by the run loop from the stage's output rate); the graph skips them on the others.
  virtual bool samples() const { return false; }
};

}  // namespace gouge
