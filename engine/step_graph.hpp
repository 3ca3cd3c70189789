// SPDX-License-Identifier: GPL-3.0-or-later
// The step graph: dependencies derived from what each system declares it reads and writes, in
// registry order, reduced to the edges that matter, and run as one tbb::flow::graph per step.
#pragma once
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "systems/system.hpp"

namespace gouge {

struct GraphNodeSpec {
  std::string name;
  Access access;
};

// Edges (i, j), i < j, meaning node i runs before node j: j reads what i writes, j writes what
// i reads, or both write the same resource. Transitively implied edges are dropped.
std::vector<std::pair<int, int>> derive_edges(const std::vector<GraphNodeSpec>& nodes);

// Throws std::logic_error naming the system and the name for a resource a system declares that
// is not in the catalogue (components/resources.hpp): a misspelt name would otherwise drop an
// edge silently, a data race no test would see. StepGraph calls it.
void check_access(const std::vector<GraphNodeSpec>& nodes);

// The graph in Graphviz dot, with each edge labelled by the resources that cause it.
std::string to_dot(const std::vector<GraphNodeSpec>& nodes);

// Owns the tbb::flow::graph over borrowed systems (which must outlive it). Built once per scene.
class StepGraph {
 public:
  explicit StepGraph(std::vector<System*> systems);
  ~StepGraph();
  StepGraph(const StepGraph&) = delete;
  StepGraph& operator=(const StepGraph&) = delete;
  // Runs every system once for this step, respecting the derived edges; waits for all.
  void run(const StepContext& ctx);
  const std::vector<std::pair<int, int>>& edges() const { return edges_; }
  // Wall time spent in each system's run() since construction (or reset), s, in system order.
  std::vector<double> system_seconds() const;
  // How many times each system's run() was called (its cadence skips the other steps).
  std::vector<std::int64_t> system_runs() const;
  void reset_timers();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<std::pair<int, int>> edges_;
};

}  // namespace gouge
