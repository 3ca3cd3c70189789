// A simulation: the built world, the systems the scene calls for (and why), the step graph,
// and the step loop with output, progress and numerical guards.
#pragma once
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/scene/scene_builder.hpp"
#include "engine/scene/scene_spec.hpp"
#include "engine/step_graph.hpp"
#include "systems/system.hpp"

namespace gouge {

class Probes;
class Sensors;

// One row of `gouge check`: a system and why it is in or out of the graph.
struct SystemChoice {
  std::string name;
  bool active = false;
  std::string reason;
};

struct RunOptions {
  std::string output_path;        // results file; empty: no output (tests, benchmarks)
  std::string command_line;
  int threads = 1;
  bool progress = true;           // progress lines on runs over a few seconds
  std::optional<Step> max_steps;  // stop early (tests)
};

struct RunSummary {
  Step steps = 0;
  double wall_seconds = 0;
  double steps_per_second = 0;
  double worst_balance_error = 0;  // largest |E - (E0 + W - D)| over the largest energy term
  std::vector<double> stage_begin;  // s, the time each stage began (stages run in order)
};

class Simulation {
 public:
  explicit Simulation(const SceneSpec& spec);
  ~Simulation();

  const SceneSpec& spec() const { return spec_; }
  World& world() { return *built_.world; }
  const World& world() const { return *built_.world; }
  const DtBudget& budget() const { return built_.budget; }
  Step planned_steps() const { return built_.steps; }
  const FaultSummary& fault() const { return built_.fault; }
  const std::vector<SystemChoice>& choices() const { return choices_; }
  std::vector<GraphNodeSpec> graph_specs() const;
  std::vector<std::string> system_names() const;

  // Advances one step (runs the graph once). Throws NumericalError if a guard trips.
  void step();
  // Runs the planned steps, writing output; throws NumericalError (after flushing output).
  RunSummary run(const RunOptions& options);

  // Seconds spent per system (system_names() order) since the last reset.
  std::vector<double> system_seconds() const { return graph_->system_seconds(); }
  void reset_timers() { graph_->reset_timers(); }

  // Energy balance error |E - (E0 + W - D)| / scale, scale the largest energy term seen so
  // far (the time series records this running value), but at least 1e-12 of the mesh's
  // stiffness energy sum (lambda + 2 mu) A0 (the strain energy at a strain of about 1e-6), so
  // that the round-off energies of a body at rest do not read as a large relative error.
  double balance_error() const;
  // Gouge thickness: mean distance between the upper and lower tooth-centre sensor rows, m.
  double fault_thickness() const;

 private:
  void check_guards() const;
  // Starts stage s at time t: its staged constraints and loads switch on.
  void begin_stage(std::size_t s, double t);

  SceneSpec spec_;
  BuiltScene built_;
  std::vector<std::unique_ptr<System>> systems_;
  std::vector<SystemChoice> choices_;
  Probes* probes_ = nullptr;
  Sensors* sensors_ = nullptr;
  std::unique_ptr<StepGraph> graph_;
  mutable double energy_scale_ = 0;
  double energy_floor_ = 0;  // J/m, see balance_error()
};

}  // namespace gouge
