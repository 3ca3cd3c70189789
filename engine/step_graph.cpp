// SPDX-License-Identifier: GPL-3.0-or-later
// Step graph derivation (EnTT flow style: registration order plus declared access) and its
// tbb::flow::graph runner.
#include "engine/step_graph.hpp"

#include <tbb/flow_graph.h>

#include <algorithm>
#include <chrono>
#include <set>
#include <sstream>
#include <stdexcept>

#include "components/resources.hpp"

namespace gouge {

namespace {

std::vector<std::string> conflicts(const Access& first, const Access& later) {
  std::set<std::string> out;
  auto overlap = [&](const std::vector<std::string>& a, const std::vector<std::string>& b) {
    for (const auto& x : a)
      if (std::find(b.begin(), b.end(), x) != b.end()) out.insert(x);
  };
  overlap(first.writes, later.reads);
  overlap(first.reads, later.writes);
  overlap(first.writes, later.writes);
  return {out.begin(), out.end()};
}

}  // namespace

std::vector<std::pair<int, int>> derive_edges(const std::vector<GraphNodeSpec>& nodes) {
  const int n = static_cast<int>(nodes.size());
  std::vector<std::vector<bool>> dep(n, std::vector<bool>(n, false));
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < j; ++i) dep[i][j] = !conflicts(nodes[i].access, nodes[j].access).empty();
  // reach[i][j]: j is reachable from i through dependency edges (indices increase along paths).
  std::vector<std::vector<bool>> reach(n, std::vector<bool>(n, false));
  for (int i = n - 1; i >= 0; --i)
    for (int j = i + 1; j < n; ++j)
      if (dep[i][j]) {
        reach[i][j] = true;
        for (int k = j + 1; k < n; ++k)
          if (reach[j][k]) reach[i][k] = true;
      }
  std::vector<std::pair<int, int>> edges;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      if (!dep[i][j]) continue;
      bool implied = false;
      for (int k = i + 1; k < j && !implied; ++k) implied = reach[i][k] && reach[k][j];
      if (!implied) edges.emplace_back(i, j);
    }
  return edges;
}

void check_access(const std::vector<GraphNodeSpec>& nodes) {
  for (const auto& n : nodes)
    for (const auto* list : {&n.access.reads, &n.access.writes})
      for (const auto& r : *list) {
        if (res::find(r)) continue;
        std::string known;
        for (const auto& k : res::kCatalogue) known += (known.empty() ? "" : ", ") + std::string(k.name);
        throw std::logic_error("system '" + n.name + "' declares " + (list == &n.access.reads ? "a read" : "a write") +
                               " of '" + r + "', which is not a resource of components/resources.hpp (" +
                               known + ")");
      }
  for (const auto& n : nodes)
    for (const auto& r : n.access.writes)
      if (res::find(r)->immutable)
        throw std::logic_error("system '" + n.name + "' declares a write of '" + r +
                               "', which components/resources.hpp lists as immutable during a step");
}

std::string to_dot(const std::vector<GraphNodeSpec>& nodes) {
  std::ostringstream out;
  out << "digraph step {\n  rankdir=LR;\n  node [shape=box, fontname=\"monospace\"];\n";
  out << "  start [shape=circle, label=\"\"];\n";
  std::vector<bool> has_pred(nodes.size(), false);
  const auto edges = derive_edges(nodes);
  for (const auto& [i, j] : edges) has_pred[j] = true;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    out << "  " << nodes[i].name << ";\n";
    if (!has_pred[i]) out << "  start -> " << nodes[i].name << ";\n";
  }
  for (const auto& [i, j] : edges) {
    std::string label;
    for (const auto& r : conflicts(nodes[i].access, nodes[j].access))
      label += (label.empty() ? "" : "\\n") + r;
    out << "  " << nodes[i].name << " -> " << nodes[j].name << " [label=\"" << label << "\"];\n";
  }
  out << "}\n";
  return out.str();
}

struct StepGraph::Impl {
  tbb::flow::graph graph;
  tbb::flow::broadcast_node<tbb::flow::continue_msg> start{graph};
  std::vector<std::unique_ptr<tbb::flow::continue_node<tbb::flow::continue_msg>>> nodes;
  std::vector<double> seconds;      // each written only by its own node's body
  std::vector<std::int64_t> runs;   // likewise
  StepContext ctx;
};

StepGraph::StepGraph(std::vector<System*> systems) : impl_(std::make_unique<Impl>()) {
  std::vector<GraphNodeSpec> specs;
  for (auto* s : systems) specs.push_back({std::string(s->name()), s->access()});
  check_access(specs);
  edges_ = derive_edges(specs);
  std::vector<bool> has_pred(systems.size(), false);
  for (const auto& [i, j] : edges_) has_pred[j] = true;
  impl_->seconds.assign(systems.size(), 0.0);
  impl_->runs.assign(systems.size(), 0);
  for (std::size_t k = 0; k < systems.size(); ++k) {
    Impl* impl = impl_.get();
    System* s = systems[k];
    const Step every = std::max<Step>(1, s->every());
    const bool samples = s->samples();
    impl_->nodes.push_back(std::make_unique<tbb::flow::continue_node<tbb::flow::continue_msg>>(
        impl_->graph, [s, impl, k, every, samples](const tbb::flow::continue_msg&) {
          if (impl->ctx.step % every != 0) return;  // off-step: no call, no timer
          if (samples && !impl->ctx.sample) return;
          const auto t0 = std::chrono::steady_clock::now();
          s->run(impl->ctx);
          impl->seconds[k] +=
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          ++impl->runs[k];
        }));
  }
  for (std::size_t i = 0; i < systems.size(); ++i)
    if (!has_pred[i]) tbb::flow::make_edge(impl_->start, *impl_->nodes[i]);
  for (const auto& [i, j] : edges_) tbb::flow::make_edge(*impl_->nodes[i], *impl_->nodes[j]);
}

StepGraph::~StepGraph() = default;

std::vector<double> StepGraph::system_seconds() const { return impl_->seconds; }

std::vector<std::int64_t> StepGraph::system_runs() const { return impl_->runs; }

void StepGraph::reset_timers() {
  std::fill(impl_->seconds.begin(), impl_->seconds.end(), 0.0);
  std::fill(impl_->runs.begin(), impl_->runs.end(), 0);
}

void StepGraph::run(const StepContext& ctx) {
  impl_->ctx = ctx;
  impl_->start.try_put(tbb::flow::continue_msg());
  impl_->graph.wait_for_all();
}

}  // namespace gouge
