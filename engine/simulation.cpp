// Simulation: system selection, graph construction once per scene, and the step loop.
#include "engine/simulation.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "engine/errors.hpp"
#include "engine/output/h5_output.hpp"
#include "systems/contact_force/contact_force.hpp"
#include "systems/contact_search/contact_search.hpp"
#include "systems/energy/energy.hpp"
#include "systems/guards/guards.hpp"
#include "systems/integration/integration.hpp"
#include "systems/internal_force/internal_force.hpp"
#include "systems/loads/loads.hpp"
#include "systems/probes/probes.hpp"
#include "systems/sensors/sensors.hpp"

namespace gouge {

Simulation::Simulation(const SceneSpec& spec) : spec_(spec), built_(build_scene(spec)) {
  World& w = *built_.world;
  std::vector<ForceChannel> channels;
  // Registry order: contact_search, loads, internal_force, contact_force, energy, probes,
  // integration.
  const bool contact = needs_contact(w);
  if (contact) {
    auto search = std::make_unique<ContactSearch>(w);
    choices_.push_back({"contact_search", true,
                        std::to_string(w.bodies.size()) + " bodies, " +
                            std::to_string(search->candidates()) + " contact-capable triangles"});
    systems_.push_back(std::move(search));
  } else {
    choices_.push_back({"contact_search", false, "fewer than two bodies"});
  }
  if (needs_loads(w)) {
    systems_.push_back(std::make_unique<Loads>(w));
    channels.push_back(ForceChannel::External);
    choices_.push_back({"loads", true, w.gravity.active() ? "the scene has gravity"
                                                          : "the scene has tractions"});
  } else {
    choices_.push_back({"loads", false, "no gravity and no tractions"});
  }
  if (w.elements.size() > 0) {
    auto f = std::make_unique<InternalForce>(w, spec.output.energy);
    choices_.push_back({"internal_force", true,
                        std::to_string(w.elements.size()) + " deformable triangles" +
                            (f->damped() ? ", with viscous damping" : ", undamped")});
    systems_.push_back(std::move(f));
    channels.push_back(ForceChannel::Internal);
  } else {
    choices_.push_back({"internal_force", false, "no deformable triangles"});
  }
  if (contact) {
    const bool friction = w.contact_laws.any_friction();
    systems_.push_back(std::make_unique<ContactForce>(w, friction));
    channels.push_back(ForceChannel::Contact);
    choices_.push_back({friction ? "contact_force" : "contact_force_frictionless", true,
                        friction ? "a contact law has friction > 0"
                                 : "every contact law has friction 0"});
  } else {
    choices_.push_back({"contact_force", false, "fewer than two bodies"});
  }
  if (spec.output.energy) {
    systems_.push_back(std::make_unique<Energy>(w, channels, spec.output.series_every));
    choices_.push_back({"energy", true, "output.energy = true"});
  } else {
    choices_.push_back({"energy", false, "output.energy = false"});
  }
  if (!built_.probes.empty()) {
    auto p = std::make_unique<Probes>(w, built_.probes, channels, spec.output.series_every);
    probes_ = p.get();
    systems_.push_back(std::move(p));
    choices_.push_back({"probes", true, std::to_string(built_.probes.size()) + " probes"});
  } else {
    choices_.push_back({"probes", false, "no [[probe]] in the scene"});
  }
  if (!built_.sensors.empty()) {
    std::size_t count = 0;
    for (const auto& r : built_.sensors) count += r.nodes.size();
    auto s = std::make_unique<Sensors>(w, built_.sensors, channels, spec.output.series_every);
    sensors_ = s.get();
    systems_.push_back(std::move(s));
    choices_.push_back({"sensors", true, std::to_string(built_.sensors.size()) + " sensor rows, " +
                                             std::to_string(count) + " sensors"});
  } else {
    choices_.push_back({"sensors", false, "no [[sensors]] in the scene"});
  }
  // Guards: the current stable step of each triangle, the contact penetration cap (with
  // contact) and the speed cap (run.max_speed).
  if (w.elements.size() > 0 || contact || spec.run.max_speed) {
    GuardConfig g;
    g.every = spec.run.guard_every;
    g.max_speed = spec.run.max_speed.value_or(std::numeric_limits<double>::infinity());
    g.max_penetration = spec.contact.max_penetration;
    for (const DtLimit& l : built_.budget.limits)
      if (l.kind != "contact") g.element_limit = std::min(g.element_limit, l.limit);
      else g.contact_limit = l.limit;
    std::ostringstream why;
    why << "every " << g.every << " steps:";
    if (w.elements.size() > 0) why << " a triangle's current stable step below dt,";
    if (contact) why << " contact penetration above " << g.max_penetration << " x element altitude,";
    if (spec.run.max_speed) why << " node speed above " << g.max_speed << " m/s,";
    std::string reason = why.str();
    reason.pop_back();
    systems_.push_back(std::make_unique<Guards>(w, g));
    choices_.push_back({"guards", true, reason});
  } else {
    choices_.push_back({"guards", false, "no triangles, no contact and no run.max_speed"});
  }
  if (spec.run.stop_on_balance_error && !spec.output.energy)
    throw InputError(spec.path + ": run.stop_on_balance_error needs the energy balance: set "
                     "output.energy = true");
  systems_.push_back(std::make_unique<Integration>(w, channels, spec.output.energy));
  choices_.push_back({"integration", true, "always"});
  for (const auto& st : built_.stages)
    if (st.settle && !spec.output.energy)
      throw InputError(spec.path + ":" + std::to_string(st.line) + ": [[stage]] '" + st.name +
                       "' ends when settled, which needs the kinetic energy: set output.energy = true");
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
  graph_->run({w.clock.step, w.clock.time(), w.clock.dt});
  check_guards();
  ++w.clock.step;
}

void Simulation::begin_stage(std::size_t s, double t) {
  World& w = *built_.world;
  auto& c = w.constraints;
  for (std::size_t k = 0; k < c.size(); ++k)
    if (c.stage[k] == static_cast<std::int32_t>(s)) c.start[k] = t + c.offset[k];
  auto& tr = w.tractions;
  for (std::size_t k = 0; k < tr.size(); ++k)
    if (tr.stage[k] == static_cast<std::int32_t>(s)) tr.start[k] = t;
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

}  // namespace

RunSummary Simulation::run(const RunOptions& opt) {
  World& w = *built_.world;
  const Step steps = opt.max_steps ? std::min(*opt.max_steps, built_.steps) : built_.steps;
  std::unique_ptr<H5Output> out;
  if (!opt.output_path.empty()) {
    RunMetadata meta{spec_.path, spec_.text, GOUGE_VERSION, opt.threads, w.clock.dt, steps,
                     system_names(), opt.command_line};
    out = std::make_unique<H5Output>(opt.output_path, meta);
    if (spec_.output.energy)
      for (const char* name : {"kinetic", "strain", "contact", "external_work", "viscous",
                               "friction", "total"})
        out->add_series(std::string("/energy/") + name, 0, "J/m");
    if (spec_.output.energy) out->add_series("/energy/balance_error", 0, "1");
    if (probes_)
      for (const auto& p : probes_->points()) {
        out->add_series("/probes/" + p.name + "/x", 0, "m");
        out->add_series("/probes/" + p.name + "/y", 0, "m");
        out->add_series("/probes/" + p.name + "/vx", 0, "m/s");
        out->add_series("/probes/" + p.name + "/vy", 0, "m/s");
      }
    if (sensors_)
      for (const auto& r : sensors_->rows()) {
        const std::size_t n = r.nodes.size();
        out->add_series("/sensors/" + r.name + "/ux", n, "m");
        out->add_series("/sensors/" + r.name + "/uy", n, "m");
        out->add_series("/sensors/" + r.name + "/vx", n, "m/s");
        out->add_series("/sensors/" + r.name + "/vy", n, "m/s");
      }
    // Interface forces and the macroscopic friction coefficient mu = shear / normal = -fx / fy:
    // on either plate of a sheared fault the gouge pushes along y (up on the upper plate, down
    // on the lower) and drags in x against that plate's motion, so -fx / fy > 0 for both.
    for (const auto& f : w.interfaces) {
      out->add_series("/interface/" + f.name + "/fx", 0, "N/m");
      out->add_series("/interface/" + f.name + "/fy", 0, "N/m");
      out->add_series("/interface/" + f.name + "/mu", 0, "1");
    }
    if (built_.fault.present) out->add_series("/fault/thickness", 0, "m");
    if (w.contact_laws.materials > 0) {
      out->add_series("/contact/pairs", 0, "1");
      out->add_series("/contact/detections", 0, "1");
      out->add_series("/contact/late_detections", 0, "1");
    }
    std::vector<std::int32_t> tri(3 * w.elements.size()), body(w.elements.size());
    for (std::size_t e = 0; e < w.elements.size(); ++e) {
      for (int k = 0; k < 3; ++k) tri[3 * e + k] = w.elements.node[k][e];
      body[e] = w.elements.body[e].value;
    }
    out->write_mesh(w.nodes.reference.x, w.nodes.reference.y, tri, body);
  }
  auto snapshot = [&] {
    if (out)
      out->write_snapshot(w.clock.time(), w.clock.step, w.nodes.position.x, w.nodes.position.y,
                          w.nodes.velocity.x, w.nodes.velocity.y, stress_columns(w));
  };
  snapshot();
  RunSummary sum;
  double worst_residual = 0;  // J/m; scaled at the end by the largest energy term of the run
  std::vector<double> row;
  const auto t0 = std::chrono::steady_clock::now();
  auto last_progress = t0;
  const Step every = spec_.output.series_every;
  const Step snap_every = spec_.output.snapshot_every;
  std::size_t stage = 0;
  double stage_ke_max = 0;
  std::int64_t stage_interface = -1;  // index of the stage's load-criterion interface
  auto find_interface = [&](const std::string& name) -> std::int64_t {
    for (std::size_t i = 0; i < w.interfaces.size(); ++i)
      if (w.interfaces[i].name == name) return static_cast<std::int64_t>(i);
    return -1;
  };
  if (!built_.stages.empty()) {
    begin_stage(0, w.clock.time());
    sum.stage_begin.push_back(w.clock.time());
    stage_interface = find_interface(built_.stages[0].interface);
  }
  try {
    for (Step n = 0; n < steps; ++n) {
      step();
      const Step done = w.clock.step;  // the sampled state is that of step done - 1
      if ((done - 1) % every == 0) {
        const double err = balance_error();
        worst_residual = std::max(worst_residual, std::abs(w.energy.balance_residual()));
        if (out) {
          row.clear();
          if (spec_.output.energy) {
            const auto& e = w.energy;
            row.insert(row.end(), {e.kinetic, e.strain, e.contact, e.external_work, e.viscous,
                                   e.friction, e.total(), err});
          }
          if (probes_) row.insert(row.end(), probes_->values().begin(), probes_->values().end());
          if (sensors_)
            for (std::size_t r = 0; r < sensors_->rows().size(); ++r)
              row.insert(row.end(), sensors_->values(r).begin(), sensors_->values(r).end());
          for (const auto& f : w.contact.interface_force)
            row.insert(row.end(), {f[0], f[1], f[1] != 0 ? -f[0] / f[1] : 0.0});
          if (built_.fault.present) row.push_back(fault_thickness());
          if (w.contact_laws.materials > 0)
            row.insert(row.end(), {static_cast<double>(w.pairs.size()),
                                   static_cast<double>(w.contact.detections),
                                   static_cast<double>(w.contact.late_detections)});
          out->append_sample(static_cast<double>(done - 1) * w.clock.dt, done - 1, row);
        }
      }
      if (snap_every > 0 && done % snap_every == 0 && done != steps) snapshot();
      if (!built_.stages.empty()) {
        // Stage end: its duration is up, or (settle) past min_duration the kinetic energy,
        // sampled with the series, is below settle_ratio x its largest value in the stage.
        const StageSpec& st = built_.stages[stage];
        const double t = w.clock.time(), elapsed = t - sum.stage_begin.back();
        bool ended = elapsed >= st.duration - 0.5 * w.clock.dt;
        const bool criteria = st.settle || stage_interface >= 0;
        if (criteria && (done - 1) % every == 0) {
          stage_ke_max = std::max(stage_ke_max, w.energy.kinetic);
          const bool settled = !st.settle || (stage_ke_max > 0 &&
                                              w.energy.kinetic <= st.settle_ratio * stage_ke_max);
          const bool loaded =
              stage_interface < 0 ||
              std::abs(std::abs(w.contact.interface_force[static_cast<std::size_t>(stage_interface)][1]) -
                       st.normal_force) <= st.force_tolerance * st.normal_force;
          ended = ended || (elapsed >= st.min_duration && settled && loaded);
        }
        if (ended) {
          if (++stage == built_.stages.size()) {
            spdlog::info("last stage '{}' ended at t = {:.6g} s", st.name, t);
            break;
          }
          begin_stage(stage, t);
          sum.stage_begin.push_back(t);
          stage_ke_max = 0;
          stage_interface = find_interface(built_.stages[stage].interface);
        }
      }
      const auto now = std::chrono::steady_clock::now();
      if (opt.progress &&
          std::chrono::duration<double>(now - last_progress).count() > spec_.run.progress_interval) {
        last_progress = now;
        const double el = std::chrono::duration<double>(now - t0).count();
        const double rate = static_cast<double>(n + 1) / el;
        spdlog::info("t = {:.6g} s  step {}/{} ({:.1f} %)  {:.0f} steps/s  ETA {}", w.clock.time(),
                     done, steps, 100.0 * static_cast<double>(n + 1) / static_cast<double>(steps),
                     rate, format_duration(static_cast<double>(steps - n - 1) / rate));
      }
    }
  } catch (const NumericalError& err) {
    if (out) {
      out->set_meta("failure", err.what());
      out->flush();
    }
    throw;
  }
  snapshot();
  sum.steps = w.clock.step;
  if (spec_.output.energy && energy_scale_ > 0) sum.worst_balance_error = worst_residual / energy_scale_;
  sum.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  sum.steps_per_second =
      sum.wall_seconds > 0 ? static_cast<double>(sum.steps) / sum.wall_seconds : 0;
  // Per-system profile: wall seconds inside each system's run() (systems that run side by
  // side in the graph overlap, so the shares need not add up to the step time).
  const auto names = system_names();
  const auto seconds = system_seconds();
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
    out->set_meta("wall_seconds", sum.wall_seconds);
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
