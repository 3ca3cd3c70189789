// Simulation: system selection, graph construction once per scene, and the step loop with its
// output channels, stages, checkpoints and clean stops.
#include "engine/simulation.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

#include "engine/checkpoint/checkpoint.hpp"
#include "engine/errors.hpp"
#include "engine/output/h5_output.hpp"
#include "physics/world_sums.hpp"
#include "systems/probes/probes.hpp"
#include "systems/sensors/sensors.hpp"

namespace gouge {

Simulation::Simulation(const SceneSpec& spec) : Simulation(spec, Registry::standard()) {}

Simulation::Simulation(const SceneSpec& spec, const Registry& registry)
    : spec_(spec), built_(build_scene(spec)) {
  World& w = *built_.world;
  // What the scene calls for, row by row (engine/registry.cpp), before dt: the plan decides
  // whether the contact limit counts and whether damping runs.
  const Plan plan = registry.plan(spec, built_);
  choices_ = plan.choices;
  if (!plan.facts.damping) std::fill(w.elements.eta.begin(), w.elements.eta.end(), 0.0);
  choose_time_step(spec, built_, plan.facts.contact);
  systems_ = registry.make(plan, w, spec, built_);
  for (auto& s : systems_) {
    if (auto* p = dynamic_cast<Probes*>(s.get())) probes_ = p;
    if (auto* p = dynamic_cast<Sensors*>(s.get())) sensors_ = p;
  }
  for (std::size_t e = 0; e < w.elements.size(); ++e)
    energy_floor_ += 1e-12 * (w.elements.lambda[e] + 2.0 * w.elements.mu[e]) * w.elements.area0[e];
  std::vector<System*> raw;
  for (auto& s : systems_) raw.push_back(s.get());
  graph_ = std::make_unique<StepGraph>(raw);
}

Simulation::~Simulation() = default;

std::vector<GraphNodeSpec> Simulation::graph_specs() const {
  std::vector<GraphNodeSpec> specs;
  for (const auto& s : systems_) specs.push_back({std::string(s->name()), s->access()});
  return specs;
}

std::vector<std::string> Simulation::system_names() const {
  std::vector<std::string> names;
  for (const auto& s : systems_) names.emplace_back(s->name());
  return names;
}

void Simulation::check_guards() const {
  const World& w = *built_.world;
  const GuardState& g = w.guard;
  const auto& limit = spec_.run.stop_on_balance_error;
  const bool balance = limit && w.energy.sampled_step == w.clock.step && balance_error() > *limit;
  if (!g.tripped() && !balance) return;
  std::ostringstream msg;
  msg << "step " << w.clock.step << " (t = " << w.clock.time() << " s): ";
  auto element = [&](std::int64_t e) {
    std::ostringstream o;
    o << "element " << e << " of body '"
      << w.bodies.name[w.elements.body[static_cast<std::size_t>(e)].index()] << "'";
    return o.str();
  };
  const auto e = g.first_bad_element.load();
  if (e != std::numeric_limits<std::int64_t>::max()) {
    msg << element(e) << " turned inside out (det F <= 0); the time step may be too large or "
        << "the element too distorted";
  } else if (g.first_bad_node.load() != std::numeric_limits<std::int64_t>::max()) {
    const auto n = static_cast<std::size_t>(g.first_bad_node.load());
    msg << "node " << n << " of body '" << w.bodies.name[w.nodes.body[n].index()]
        << "' has a non-finite position or velocity";
  } else if (g.stiff_element >= 0) {
    const auto se = static_cast<std::size_t>(g.stiff_element);
    const auto& el = w.elements;
    double area = 0;
    {
      const auto& p = w.nodes.position;
      const auto i0 = el.node[0][se], i1 = el.node[1][se], i2 = el.node[2][se];
      area = 0.5 * ((p.x[i1] - p.x[i0]) * (p.y[i2] - p.y[i0]) - (p.x[i2] - p.x[i0]) * (p.y[i1] - p.y[i0]));
    }
    msg << element(g.stiff_element) << ": its " << (g.stiff_contact ? "contact " : "")
        << "stable step in its current shape (area ratio J = " << area / el.area0[se] << ") is "
        << g.stiff_step << " s, below dt = " << w.clock.dt
        << " s; the run would go unstable there (the budget holds for the undeformed mesh: a "
        << "strongly compressed triangle needs a smaller run.dt_safety)";
  } else if (g.deep_elements[0] >= 0) {
    msg << "contact between " << element(g.deep_elements[0]) << " and "
        << element(g.deep_elements[1]) << ": penetration " << g.deep_depth << " m = "
        << g.deep_ratio << " x the smaller element altitude, above contact.max_penetration = "
        << spec_.contact.max_penetration
        << "; the penalty may be too soft for the load, or the impact too fast";
  } else if (g.fast_node >= 0) {
    const auto n = static_cast<std::size_t>(g.fast_node);
    msg << "node " << n << " of body '" << w.bodies.name[w.nodes.body[n].index()] << "' moves at "
        << g.fast_speed << " m/s, above run.max_speed = " << *spec_.run.max_speed << " m/s";
  } else {
    const EnergyState& en = w.energy;
    msg << "energy balance error " << balance_error() << " above run.stop_on_balance_error = "
        << *limit << " (E = " << en.total() << " J/m against E0 + W - D = "
        << en.initial_total + en.external_work - en.viscous - en.friction << " J/m)";
  }
  throw NumericalError(msg.str());
}

void Simulation::step() {
  World& w = *built_.world;
  sampled_ = (w.clock.step - rate_origin_) % sample_every_ == 0;
  graph_->run({w.clock.step, w.clock.time(), w.clock.dt, sampled_});
  check_guards();
  ++w.clock.step;
}

void Simulation::set_output_rates(std::size_t s, Step first_step) {
  rate_origin_ = first_step;
  sample_every_ = spec_.output.series_every;
  snapshot_every_ = spec_.output.snapshot_every;
  if (s < built_.stages.size()) {
    sample_every_ = built_.stages[s].series_every.value_or(sample_every_);
    snapshot_every_ = built_.stages[s].snapshot_every.value_or(snapshot_every_);
  }
}

void Simulation::begin_stage(std::size_t s, double t) {
  World& w = *built_.world;
  auto& c = w.constraints;
  for (std::size_t k = 0; k < c.size(); ++k)
    if (c.stage[k] == static_cast<std::int32_t>(s)) c.start[k] = t + c.offset[k];
  auto& tr = w.tractions;
  for (std::size_t k = 0; k < tr.size(); ++k)
    if (tr.stage[k] == static_cast<std::int32_t>(s)) tr.start[k] = t;
  w.drag.rate = built_.stages[s].drag;
  set_output_rates(s, w.clock.step);
  spdlog::info("stage '{}' begins at t = {:.6g} s (step {})", built_.stages[s].name, t, w.clock.step);
}

double Simulation::fault_thickness() const {
  // Mean distance between the two rows of tooth centres (the plates' tooth lines).
  if (!sensors_ || sensors_->rows().size() < 2) return 0.0;
  double mean[2] = {0, 0};
  for (std::size_t r = 0; r < 2; ++r) {
    const auto& row = sensors_->rows()[r];
    const auto& v = sensors_->values(r);
    const std::size_t n = row.nodes.size();
    for (std::size_t k = 0; k < n; ++k) mean[r] += (row.reference[k][1] + v[n + k]) / n;
  }
  return std::fabs(mean[0] - mean[1]);
}

double Simulation::balance_error() const {
  const EnergyState& e = built_.world->energy;
  if (std::isnan(e.initial_total)) return 0.0;
  energy_scale_ = std::max({energy_scale_, energy_floor_, std::abs(e.kinetic), std::abs(e.strain),
                            std::abs(e.contact), std::abs(e.external_work), std::abs(e.viscous),
                            std::abs(e.friction), std::abs(e.initial_total)});
  return energy_scale_ > 0 ? std::abs(e.balance_residual()) / energy_scale_ : 0.0;
}


namespace {

std::string format_duration(double s) {
  char buf[32];
  const long t = static_cast<long>(s + 0.5);
  std::snprintf(buf, sizeof buf, "%02ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  return buf;
}

std::vector<double> stress_columns(const World& w) {
  std::vector<double> s(3 * w.elements.size());
  for (std::size_t e = 0; e < w.elements.size(); ++e) {
    const auto st = element_stress(w, ElementId(e));
    s[3 * e] = st.xx;
    s[3 * e + 1] = st.yy;
    s[3 * e + 2] = st.xy;
  }
  return s;
}

// One time-series dataset of the results file: its name, width (0: a scalar per row), units,
// and the function that writes its max(1, width) values of the current sample. The table is
// the single place where a channel is declared: datasets are registered from it and every
// row is filled from it, in its order.
struct OutputChannel {
  std::string name;
  std::size_t width = 0;
  std::string units;
  std::function<void(double*)> fill;
};

// `balance_error` is read by the energy channel when a row is filled (the run loop computes it
// once per sample, since it also updates the running energy scale).
std::vector<OutputChannel> output_channels(const Simulation& sim, const Probes* probes,
                                           const Sensors* sensors, const double& balance_error) {
  const World& w = sim.world();
  std::vector<OutputChannel> ch;
  if (sim.spec().output.energy) {
    const EnergyState& e = w.energy;
    ch.push_back({"/energy/kinetic", 0, "J/m", [&e](double* o) { *o = e.kinetic; }});
    ch.push_back({"/energy/strain", 0, "J/m", [&e](double* o) { *o = e.strain; }});
    ch.push_back({"/energy/contact", 0, "J/m", [&e](double* o) { *o = e.contact; }});
    ch.push_back({"/energy/external_work", 0, "J/m", [&e](double* o) { *o = e.external_work; }});
    ch.push_back({"/energy/viscous", 0, "J/m", [&e](double* o) { *o = e.viscous; }});
    ch.push_back({"/energy/friction", 0, "J/m", [&e](double* o) { *o = e.friction; }});
    ch.push_back({"/energy/total", 0, "J/m", [&e](double* o) { *o = e.total(); }});
    ch.push_back({"/energy/balance_error", 0, "1", [&balance_error](double* o) { *o = balance_error; }});
  }
  if (probes)
    for (std::size_t k = 0; k < probes->points().size(); ++k) {
      const std::string base = "/probes/" + probes->points()[k].name + "/";
      const char* units[4] = {"m", "m", "m/s", "m/s"};
      const char* names[4] = {"x", "y", "vx", "vy"};
      for (std::size_t q = 0; q < 4; ++q)
        ch.push_back({base + names[q], 0, units[q],
                      [probes, i = 4 * k + q](double* o) { *o = probes->values()[i]; }});
    }
  if (sensors)
    for (std::size_t r = 0; r < sensors->rows().size(); ++r) {
      const std::size_t n = sensors->rows()[r].nodes.size();
      const std::string base = "/sensors/" + sensors->rows()[r].name + "/";
      const char* units[4] = {"m", "m", "m/s", "m/s"};
      const char* names[4] = {"ux", "uy", "vx", "vy"};
      for (std::size_t q = 0; q < 4; ++q)
        ch.push_back({base + names[q], n, units[q], [sensors, r, n, q](double* o) {
                        const double* v = sensors->values(r).data() + q * n;
                        std::copy(v, v + n, o);
                      }});
    }
  // Interface forces and the macroscopic friction coefficient mu = shear / normal = -fx / fy:
  // on either plate of a sheared fault the gouge pushes along y (up on the upper plate, down
  // on the lower) and drags in x against that plate's motion, so -fx / fy > 0 for both.
  for (std::size_t i = 0; i < w.interfaces.size(); ++i) {
    const std::string base = "/interface/" + w.interfaces[i].name + "/";
    const auto& f = w.contact.interface_force;
    ch.push_back({base + "fx", 0, "N/m", [&f, i](double* o) { *o = f[i][0]; }});
    ch.push_back({base + "fy", 0, "N/m", [&f, i](double* o) { *o = f[i][1]; }});
    ch.push_back({base + "mu", 0, "1",
                  [&f, i](double* o) { *o = f[i][1] != 0 ? -f[i][0] / f[i][1] : 0.0; }});
  }
  if (sim.fault().present)
    ch.push_back({"/fault/thickness", 0, "m", [&sim](double* o) { *o = sim.fault_thickness(); }});
  if (w.contact_laws.materials > 0) {
    ch.push_back({"/contact/pairs", 0, "1",
                  [&w](double* o) { *o = static_cast<double>(w.pairs.size()); }});
    ch.push_back({"/contact/detections", 0, "1",
                  [&w](double* o) { *o = static_cast<double>(w.contact.detections); }});
    ch.push_back({"/contact/late_detections", 0, "1",
                  [&w](double* o) { *o = static_cast<double>(w.contact.late_detections); }});
  }
  return ch;
}

std::string absolute_or_empty(const std::string& path) {
  if (path.empty()) return path;
  std::error_code ec;
  const auto abs = std::filesystem::absolute(path, ec);
  return ec ? path : abs.lexically_normal().string();
}

}  // namespace

RunSummary Simulation::run(const RunOptions& opt) {
  World& w = *built_.world;
  const Step steps = opt.max_steps ? std::min(*opt.max_steps, built_.steps) : built_.steps;
  const std::vector<std::string> names = system_names();
  RunSummary sum;
  RunCursor cur;  // the loop's state; what a checkpoint stores besides the world

  CheckpointHeader header;
  header.build = build_id();
  {
    std::error_code ec;
    const bool file = std::filesystem::is_regular_file(spec_.path, ec);
    header.scene_path = file ? absolute_or_empty(spec_.path) : spec_.path;
  }
  header.scene_text = spec_.text;
  header.overrides = spec_.overrides;
  header.scene_hash = scene_hash(spec_);
  header.world_hash = world_fingerprint(w);
  header.results_path = absolute_or_empty(opt.output_path);
  header.dt = w.clock.dt;
  header.threads = opt.threads;
  const std::string checkpoint_path =
      !opt.checkpoint_path.empty()       ? opt.checkpoint_path
      : !spec_.checkpoint.file.empty()   ? spec_.checkpoint.file
      : !opt.output_path.empty()         ? default_checkpoint_path(opt.output_path)
                                         : std::string();

  if (!checkpoint_path.empty()) {
    const std::filesystem::path cp(checkpoint_path);
    const auto dir = cp.has_parent_path() ? cp.parent_path() : std::filesystem::path(".");
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec))
      throw InputError("checkpoint file '" + checkpoint_path + "': directory '" + dir.string() +
                       "' does not exist");
    if (absolute_or_empty(checkpoint_path) == header.results_path)
      throw InputError("checkpoint file '" + checkpoint_path + "' is the results file");
  }

  double balance = 0;  // the sample's balance error, read by the energy channel
  const std::vector<OutputChannel> channels = output_channels(*this, probes_, sensors_, balance);
  std::size_t row_width = 0;
  for (const auto& c : channels) row_width += std::max<std::size_t>(1, c.width);
  std::vector<double> row(row_width);

  std::unique_ptr<H5Output> out;
  auto snapshot = [&] {
    if (out)
      out->write_snapshot(w.clock.time(), w.clock.step, w.nodes.position.x, w.nodes.position.y,
                          w.nodes.velocity.x, w.nodes.velocity.y, stress_columns(w));
    ++cur.snapshots;
  };
  std::size_t stage = 0;
  std::int64_t stage_interface = -1;  // index of the stage's load-criterion interface
  auto find_interface = [&](const std::string& name) -> std::int64_t {
    for (std::size_t i = 0; i < w.interfaces.size(); ++i)
      if (w.interfaces[i].name == name) return static_cast<std::int64_t>(i);
    return -1;
  };

  if (!opt.resume_from.empty()) {
    read_checkpoint(opt.resume_from, header, w, cur);
    energy_scale_ = cur.energy_scale;
    sum.stage_begin = cur.stage_begin;
    stage = static_cast<std::size_t>(cur.stage);
    if (!built_.stages.empty() && stage >= built_.stages.size())
      throw InputError("checkpoint '" + opt.resume_from + "': stage " + std::to_string(stage) +
                       " does not exist in the scene");
    set_output_rates(stage, cur.stage_first_step);
    if (!built_.stages.empty()) stage_interface = find_interface(built_.stages[stage].interface);
    if (!opt.output_path.empty()) {
      out = std::make_unique<H5Output>(opt.output_path, H5Output::Append{});
      if (out->meta_string("scene_hash") != header.scene_hash)
        throw InputError("results file '" + opt.output_path +
                         "' was not written by this scene (its /meta scene_hash differs)");
      for (const auto& c : channels) out->add_series(c.name, c.width, c.units);
      out->truncate(static_cast<std::size_t>(cur.rows), static_cast<std::size_t>(cur.snapshots));
      out->remove_meta("failure");
      out->set_meta("resumed_from", opt.resume_from + " at step " + std::to_string(w.clock.step));
    }
    spdlog::info("resuming at step {} (t = {:.6g} s) from {}", w.clock.step, w.clock.time(),
                 opt.resume_from);
  } else {
    if (!opt.output_path.empty()) {
      RunMetadata meta{spec_.path, spec_.text, GOUGE_VERSION, opt.threads, w.clock.dt, steps,
                       names, opt.command_line};
      out = std::make_unique<H5Output>(opt.output_path, meta);
      out->set_meta("scene_hash", header.scene_hash);
      out->set_meta("build", header.build);
      for (const auto& c : channels) out->add_series(c.name, c.width, c.units);
      std::vector<std::int32_t> tri(3 * w.elements.size()), body(w.elements.size());
      for (std::size_t e = 0; e < w.elements.size(); ++e) {
        for (int k = 0; k < 3; ++k) tri[3 * e + k] = w.elements.node[k][e];
        body[e] = w.elements.body[e].value;
      }
      out->write_mesh(w.nodes.reference.x, w.nodes.reference.y, tri, body);
    }
    snapshot();
    if (!built_.stages.empty()) {
      begin_stage(0, w.clock.time());
      sum.stage_begin.push_back(w.clock.time());
      stage_interface = find_interface(built_.stages[0].interface);
    }
  }

  const Step first_step = w.clock.step;
  sum.first_step = first_step;
  const double wall_before = cur.wall_seconds;
  std::vector<double> seconds_before = cur.system_seconds;
  seconds_before.resize(names.size(), 0.0);
  const auto seconds_so_far = [&] {
    auto s = system_seconds();
    for (std::size_t k = 0; k < s.size(); ++k) s[k] += seconds_before[k];
    return s;
  };
  const auto t0 = std::chrono::steady_clock::now();
  auto last_progress = t0, last_checkpoint = t0;
  auto elapsed = [&](auto since) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
  };
  // Writes a checkpoint of the state after the last step; the results file is on disk first,
  // so every row the checkpoint counts is there.
  auto checkpoint = [&] {
    cur.stage = static_cast<std::int64_t>(stage);
    cur.stage_first_step = rate_origin_;
    cur.stage_begin = sum.stage_begin;
    cur.energy_scale = energy_scale_;
    cur.wall_seconds = wall_before + elapsed(t0);
    cur.system_seconds = seconds_so_far();
    header.step = w.clock.step;
    header.time = w.clock.time();
    const auto c0 = std::chrono::steady_clock::now();
    if (out) out->sync();
    write_checkpoint(checkpoint_path, header, w, cur);
    sum.checkpoint = checkpoint_path;
    ++sum.checkpoints;
    last_checkpoint = std::chrono::steady_clock::now();
    std::error_code ec;
    const auto bytes = std::filesystem::file_size(checkpoint_path, ec);
    spdlog::info("checkpoint at step {}: {} ({:.1f} MB in {:.2f} s)", w.clock.step, checkpoint_path,
                 ec ? 0.0 : static_cast<double>(bytes) / 1e6, elapsed(c0));
  };
  const Step checkpoint_every = spec_.checkpoint.every_steps;
  const double checkpoint_wall = spec_.checkpoint.every_wall;
  bool stopped = false;
  try {
    while (w.clock.step < steps) {
      if ((opt.stop && opt.stop->load()) || (opt.stop_after && w.clock.step >= *opt.stop_after)) {
        stopped = true;
        break;
      }
      step();
      const Step done = w.clock.step;  // the sampled state is that of step done - 1
      if (sampled_) {
        balance = balance_error();
        cur.worst_residual = std::max(cur.worst_residual, std::abs(w.energy.balance_residual()));
        if (out) {
          double* o = row.data();
          for (const auto& c : channels) {
            c.fill(o);
            o += std::max<std::size_t>(1, c.width);
          }
          out->append_sample(static_cast<double>(done - 1) * w.clock.dt, done - 1, row);
        }
        ++cur.rows;
      }
      if (snapshot_every_ > 0 && (done - rate_origin_) % snapshot_every_ == 0 && done != steps)
        snapshot();
      if (!built_.stages.empty()) {
        // Stage end: its duration is up, or (settle) past min_duration the kinetic energy,
        // sampled with the series, is below settle_ratio x its largest value in the stage.
        const StageSpec& st = built_.stages[stage];
        const double t = w.clock.time(), elapsed_in_stage = t - sum.stage_begin.back();
        bool ended = elapsed_in_stage >= st.duration - 0.5 * w.clock.dt;
        const bool criteria = st.settle || stage_interface >= 0;
        if (criteria && sampled_) {
          cur.stage_ke_max = std::max(cur.stage_ke_max, w.energy.kinetic);
          const bool settled = !st.settle || (cur.stage_ke_max > 0 &&
                                              w.energy.kinetic <= st.settle_ratio * cur.stage_ke_max);
          const bool loaded =
              stage_interface < 0 ||
              std::abs(std::abs(w.contact.interface_force[static_cast<std::size_t>(stage_interface)][1]) -
                       st.normal_force) <= st.force_tolerance * st.normal_force;
          ended = ended || (elapsed_in_stage >= st.min_duration && settled && loaded);
        }
        if (ended) {
          if (++stage == built_.stages.size()) {
            spdlog::info("last stage '{}' ended at t = {:.6g} s", st.name, t);
            break;
          }
          begin_stage(stage, t);
          sum.stage_begin.push_back(t);
          cur.stage_ke_max = 0;
          stage_interface = find_interface(built_.stages[stage].interface);
        }
      }
      const auto now = std::chrono::steady_clock::now();
      if (opt.progress &&
          std::chrono::duration<double>(now - last_progress).count() > spec_.run.progress_interval) {
        last_progress = now;
        const double el = std::chrono::duration<double>(now - t0).count();
        const double rate = static_cast<double>(done - first_step) / el;
        spdlog::info("t = {:.6g} s  step {}/{} ({:.1f} %)  {:.0f} steps/s  ETA {}", w.clock.time(),
                     done, steps, 100.0 * static_cast<double>(done) / static_cast<double>(steps),
                     rate, format_duration(static_cast<double>(steps - done) / rate));
      }
      const bool due = (checkpoint_every > 0 && done % checkpoint_every == 0) ||
                       (checkpoint_wall > 0 &&
                        std::chrono::duration<double>(now - last_checkpoint).count() >= checkpoint_wall);
      if (due && done < steps && !checkpoint_path.empty()) {
        try {
          checkpoint();
        } catch (const std::runtime_error& e) {
          // The run goes on: the previous checkpoint is still there, the results file intact.
          spdlog::warn("{}", e.what());
          last_checkpoint = std::chrono::steady_clock::now();
        }
      }
    }
  } catch (const NumericalError& err) {
    if (out) {
      out->set_meta("failure", err.what());
      out->flush();
    }
    throw;
  }
  sum.steps = w.clock.step;
  if (spec_.output.energy && energy_scale_ > 0) sum.worst_balance_error = cur.worst_residual / energy_scale_;
  sum.wall_seconds = elapsed(t0);
  sum.steps_per_second =
      sum.wall_seconds > 0 ? static_cast<double>(sum.steps - first_step) / sum.wall_seconds : 0;
  if (stopped) {
    sum.interrupted = true;
    if (checkpoint_path.empty())
      spdlog::warn("stopped at step {} without a checkpoint (no checkpoint file: no output)",
                   w.clock.step);
    else
      checkpoint();
    if (out) out->flush();
    return sum;
  }
  snapshot();
  // Per-system profile: wall seconds inside each system's run() (systems that run side by
  // side in the graph overlap, so the shares need not add up to the step time).
  const auto seconds = seconds_so_far();
  std::string profile;
  for (std::size_t k = 0; k < names.size(); ++k) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s%s %.3g s (%.1f us/step)", k ? ", " : "", names[k].c_str(),
                  seconds[k], sum.steps > 0 ? 1e6 * seconds[k] / static_cast<double>(sum.steps) : 0.0);
    profile += buf;
  }
  if (opt.progress) spdlog::info("profile: {}", profile);
  if (out) {
    for (std::size_t k = 0; k < names.size(); ++k)
      out->set_meta("seconds_" + names[k], seconds[k]);
    for (std::size_t k = 0; k < sum.stage_begin.size(); ++k)
      out->set_meta("stage_begin_" + built_.stages[k].name, sum.stage_begin[k]);
    out->set_meta("wall_seconds", wall_before + sum.wall_seconds);
    out->set_meta("worst_balance_error", sum.worst_balance_error);
    out->set_meta("contact_detections", static_cast<double>(w.contact.detections));
    out->set_meta("late_detections", static_cast<double>(w.contact.late_detections));
    out->set_meta("worst_penetration", w.guard.worst_penetration);
    out->set_meta("max_speed", w.guard.max_speed_seen);
    out->flush();
  }
  return sum;
}

}  // namespace gouge
