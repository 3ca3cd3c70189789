// SPDX-License-Identifier: GPL-3.0-or-later
// The gouge command line: run, resume, check and graph a scene. Exit codes: 0 success (also a
// clean stop on SIGINT/SIGTERM, with a checkpoint), 2 bad input, 3 numerical failure. Reports
// go to standard output, log lines (progress and errors) to standard error.
#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <new>
#include <map>
#include <optional>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include "engine/check_report.hpp"
#include "engine/checkpoint/checkpoint.hpp"
#include "engine/errors.hpp"
#include "engine/input_file.hpp"
#include "engine/parallel/comm.hpp"
#include "engine/scene/key_docs.hpp"
#include "engine/scene/presets.hpp"
#include "engine/scene/scene_spec.hpp"
#include "engine/simulation.hpp"

namespace {

using namespace gouge;

// Set by SIGINT/SIGTERM; the run loop polls it after every step and stops with a checkpoint.
std::atomic<bool> g_stop{false};
volatile std::sig_atomic_t g_signal = 0;
static_assert(std::atomic<bool>::is_always_lock_free, "the stop flag is set in a signal handler");

extern "C" void on_stop_signal(int sig) {
  g_signal = sig;
  g_stop.store(true);
}

// While the scene is read and built (meshing and packing can take minutes) nothing polls
// g_stop and nothing has been written: SIGINT/SIGTERM end the process at once, with a line on
// standard error and the conventional status 128 + the signal. Only async-signal-safe calls.
extern "C" void on_signal_during_build(int sig) {
  const char* msg = sig == SIGINT ? "gouge: SIGINT during the build: stopped, nothing written\n"
                                  : "gouge: SIGTERM during the build: stopped, nothing written\n";
  std::size_t n = 0;
  while (msg[n] != '\0') ++n;
  [[maybe_unused]] const auto written = ::write(STDERR_FILENO, msg, n);
  ::_exit(128 + sig);
}

void install_build_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal_during_build;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

// Once the run starts (before its first file is opened): a clean stop with a checkpoint.
// SA_RESETHAND: a second SIGINT/SIGTERM ends the process at once (the default action).
void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND | SA_RESTART;  // interrupted writes resume
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

std::string shell_quote(const std::string& s) {
  std::string o = "'";
  for (char c : s) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return o + "'";
}

std::string json_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\', o += c;
    else if (c == '\n') o += "\\n";
    else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      o += buf;
    } else o += c;
  }
  return o;
}

// The accuracy preset's lines of `gouge check`: what it set and what it measured.
std::string numerics_text(const NumericsSpec& n) {
  const NumericsPreset& p = *find_numerics_preset(n.preset);
  std::ostringstream o;
  o << "numerics\n  preset \"" << n.preset << "\" set: ";
  for (std::size_t i = 0; i < n.set.size(); ++i) o << (i ? ", " : "") << n.set[i];
  if (n.set.empty()) o << "nothing";
  if (!n.kept.empty()) {
    o << "; the scene's own values kept: ";
    for (std::size_t i = 0; i < n.kept.size(); ++i) o << (i ? ", " : "") << n.kept[i];
  }
  o << "\n  measured on the reduced fault model (demo.toml as of commit d4f3ab1, 26 ms, docs/accuracy-cost.md): wall time "
    << p.cost_ratio << " x \"standard\" (element-steps " << p.work_ratio
    << " x); ";
  if (p.name == "reference")
    o << "it is the reference the errors are measured against\n";
  else
    o << "error against the reference preset's run: mean mu " << p.error_mu << ", stick dVs "
      << p.error_dvs_over_v << " V, KS distance of the Vc CCDF " << p.ks_vc
      << " (chaos alone: 0.035, 0.096 V, 0.62)\n";
  return o.str();
}

std::string numerics_json(const NumericsSpec& n) {
  const NumericsPreset& p = *find_numerics_preset(n.preset);
  std::ostringstream o;
  o.precision(17);
  auto list = [&](const std::vector<std::string>& v) {
    o << "[";
    for (std::size_t i = 0; i < v.size(); ++i) o << (i ? ", " : "") << "\"" << json_escape(v[i]) << "\"";
    o << "]";
  };
  o << "  \"numerics\": {\"preset\": \"" << n.preset << "\", \"set\": ";
  list(n.set);
  o << ", \"kept\": ";
  list(n.kept);
  o << ", \"cost_ratio\": " << p.cost_ratio << ", \"work_ratio\": " << p.work_ratio
    << ", \"error_mu\": " << p.error_mu
    << ", \"error_dvs_over_v\": " << p.error_dvs_over_v << ", \"ks_vc\": " << p.ks_vc << "},\n";
  return o.str();
}

std::string mass_scaling_json(const Simulation& sim) {
  const MassScaling& ms = sim.mass_scaling();
  std::ostringstream o;
  o.precision(17);
  if (!ms.on) return "  \"mass_scaling\": null,\n";
  o << "  \"mass_scaling\": {\"target_dt\": " << ms.target_dt << ", \"unscaled_limit\": "
    << ms.unscaled_limit << ", \"added\": " << ms.added << ", \"fraction\": " << ms.fraction()
    << ", \"deformable_mass\": " << ms.deformable_mass << ", \"max_added_mass\": "
    << sim.spec().run.max_added_mass << ", \"nodes\": " << ms.nodes << ", \"units\": \"kg/m\", \"bodies\": [";
  bool first = true;
  for (std::size_t i = 0; i < ms.added_per_body.size(); ++i)
    if (ms.added_per_body[i] > 0) {
      o << (first ? "" : ", ") << "{\"name\": \"" << json_escape(sim.world().bodies.name[i])
        << "\", \"added\": " << ms.added_per_body[i] << "}";
      first = false;
    }
  o << "]},\n";
  return o.str();
}

void print_check(Simulation& sim, bool json, bool timing) {
  const CheckTiming t = timing ? time_check_steps(sim) : CheckTiming{};
  const double projected = t.per_step() * static_cast<double>(sim.planned_steps());
  const World& w = sim.world();
  const DtBudget& b = sim.budget();
  if (json) {
    std::ostringstream o;
    o.precision(17);
    o << "{\n  \"scene\": \"" << json_escape(sim.spec().path) << "\",\n";
    o << "  \"bodies\": [";
    for (std::size_t i = 0; i < w.bodies.size(); ++i)
      o << (i ? ", " : "") << "{\"name\": \"" << json_escape(w.bodies.name[i]) << "\", \"group\": \""
        << json_escape(w.bodies.group[i]) << "\", \"kind\": \"" << body_kind_name(w.bodies.kind[i])
        << "\", \"nodes\": "
        << w.bodies.node_end[i] - w.bodies.node_begin[i]
        << ", \"elements\": " << w.bodies.element_end[i] - w.bodies.element_begin[i] << "}";
    o << "],\n  \"counts\": {\"bodies\": " << w.bodies.size() << ", \"nodes\": " << w.nodes.size()
      << ", \"elements\": " << w.elements.size() << "},\n";
    o << "  \"systems\": [";
    bool first = true;
    for (const auto& c : sim.choices()) {
      o << (first ? "" : ", ") << "{\"name\": \"" << c.name << "\", \"active\": "
        << (c.active ? "true" : "false") << ", \"reason\": \"" << json_escape(c.reason) << "\"}";
      first = false;
    }
    o << "],\n  \"dt\": {\"limit\": " << b.limit << ", \"dt\": " << b.dt << ", \"safety\": "
      << b.safety() << ", \"from_scene\": " << (b.dt_from_scene ? "true" : "false")
      << ", \"limited_by\": \"" << b.limited_by << "\", \"limiting_element\": " << b.element << ", \"limiting_body\": \""
      << json_escape(b.body) << "\", \"limiting_material\": \"" << json_escape(b.material)
      << "\", \"altitude\": " << b.altitude << ", \"wave_speed\": " << b.wave_speed
      << ", \"limits\": [";
    for (std::size_t k = 0; k < b.limits.size(); ++k) {
      const DtLimit& l = b.limits[k];
      o << (k ? ", " : "") << "{\"kind\": \"" << l.kind << "\", \"limit\": " << l.limit
        << ", \"element\": " << l.element << ", \"body\": \"" << json_escape(l.body)
        << "\", \"material\": \"" << json_escape(l.material) << "\", \"altitude\": " << l.altitude
        << ", \"wave_speed\": " << l.wave_speed << ", \"damping_ratio\": " << l.damping_ratio
        << ", \"penalty\": " << l.penalty << ", \"tangential_stiffness\": " << l.tangential_stiffness
        << ", \"tangential\": " << (l.tangential ? "true" : "false");
      if (l.kind == "contact")
        o << ", \"node\": " << l.node << ", \"node_mass\": " << l.node_mass << ", \"stiffness\": "
          << l.stiffness << ", \"partner_kind\": \"" << l.partner_kind << "\", \"triangle_rule\": "
          << l.triangle_rule;
      o << "}";
    }
    o << "]},\n";
    if (sim.fault().present) {
      const FaultSummary& f = sim.fault();
      o << "  \"fault\": {\"particles\": " << f.particles << ", \"large_particles\": "
        << f.large_particles << ", \"teeth_upper\": " << f.teeth_upper << ", \"teeth_lower\": "
        << f.teeth_lower << ", \"sensors_upper\": " << f.sensors_upper
        << ", \"sensors_lower\": " << f.sensors_lower << ", \"plate_width\": " << f.plate_width
        << ", \"plate_height\": " << f.plate_height << ", \"packing_fraction\": "
        << f.packing_fraction << ", \"foam_height\": " << f.foam_height << "},\n";
    }
    if (!sim.spec().numerics.preset.empty()) o << numerics_json(sim.spec().numerics);
    o << mass_scaling_json(sim);
    if (t.on)
      o << "  \"timing\": {\"steps\": " << t.steps << ", \"seconds\": " << t.seconds
        << ", \"steps_per_second\": " << (t.seconds > 0 ? t.steps / t.seconds : 0)
        << ", \"projected_wall_seconds\": " << projected << ", \"threads\": " << t.threads
        << ", \"stopped\": \"" << json_escape(t.stopped) << "\"},\n";
    else
      o << "  \"timing\": null,\n";
    o << "  \"steps\": " << sim.planned_steps() << ",\n  \"end_time\": "
      << static_cast<double>(sim.planned_steps()) * b.dt << "\n}\n";
    std::cout << o.str();
    return;
  }
  std::cout << "scene " << sim.spec().path << "\n";
  std::cout << "  " << w.bodies.size() << " bodies, " << w.nodes.size() << " nodes, "
            << w.elements.size() << " triangles\n";
  std::cout << "  kinds: " << w.bodies.count(BodyKind::Deformable) << " deformable, "
            << w.bodies.count(BodyKind::Rigid) << " rigid, " << w.bodies.count(BodyKind::Fixed)
            << " fixed\n";
  // Per group (in order of first appearance): bodies, nodes, triangles.
  std::vector<std::string> groups;
  std::map<std::string, std::array<long, 3>> per_group;
  for (std::size_t i = 0; i < w.bodies.size(); ++i) {
    const std::string& g = w.bodies.group[i];
    if (!per_group.count(g)) groups.push_back(g);
    auto& c = per_group[g];
    c[0] += 1;
    c[1] += w.bodies.node_end[i] - w.bodies.node_begin[i];
    c[2] += w.bodies.element_end[i] - w.bodies.element_begin[i];
  }
  for (const auto& g : groups)
    std::cout << "    " << g << ": " << per_group[g][0] << " bodies, " << per_group[g][1]
              << " nodes, " << per_group[g][2] << " triangles\n";
  if (sim.fault().present) {
    const FaultSummary& f = sim.fault();
    std::cout << "fault\n  " << f.particles << " particles (" << f.large_particles
              << " large), packing fraction " << f.packing_fraction << "\n  plates "
              << f.plate_width << " x " << f.plate_height << " m, teeth " << f.teeth_upper
              << " upper / " << f.teeth_lower << " lower, sensors " << f.sensors_upper
              << " upper / " << f.sensors_lower << " lower, foam blocks " << f.foam_height
              << " m tall\n";
  }
  std::cout << "systems\n";
  for (const auto& c : sim.choices())
    std::cout << "  " << (c.active ? "[in]  " : "[out] ") << c.name << ": " << c.reason << "\n";
  std::cout << "time step\n";
  for (const DtLimit& l : b.limits) {
    std::cout << "  " << (l.kind == "element" ? "element limit " : l.kind == "damping" ? "with damping  " : "contact limit ")
              << l.limit << " s: element " << l.element << " of body '" << l.body << "' (";
    if (l.kind == "contact" && l.tangential)  // the friction spring binds (docs/physics.md 4.7)
      std::cout << "materials '" << l.material << "', tangential stiffness " << l.tangential_stiffness
                << " Pa/m, node " << l.node << " of mass " << l.node_mass << " kg/m, stiffness "
                << l.stiffness << " N/m^2, partner " << l.partner_kind
                << ": 2 / sqrt(k / m + w_e^2); the triangle rule sqrt(rho h / (3 kt)) gives "
                << l.triangle_rule << " s)\n";
    else if (l.kind == "contact")
      std::cout << "materials '" << l.material << "', penalty " << l.penalty << " Pa, node " << l.node
                << " of mass " << l.node_mass << " kg/m, stiffness " << l.stiffness
                << " N/m^2, partner " << l.partner_kind << ": 2 / sqrt(k / m + w_e^2); the triangle rule "
                << "h sqrt(rho / p) / 3 gives " << l.triangle_rule << " s)\n";
    else if (l.kind == "damping")
      std::cout << "material '" << l.material << "', highest-mode damping ratio " << l.damping_ratio
                << ": (h / c) (sqrt(1 + z^2) - z))\n";
    else
      std::cout << "material '" << l.material << "', smallest altitude " << l.altitude
                << " m, P-wave speed " << l.wave_speed << " m/s: h / c)\n";
  }
  std::cout << "  stable limit " << b.limit << " s (" << b.limited_by << "), set by element "
            << b.element << " of body '" << b.body << "' (material '" << b.material << "')\n";
  std::cout << "  dt " << b.dt << " s = " << b.safety() << " x limit ("
            << (sim.mass_scaling().on ? "run.target_dt" : b.dt_from_scene ? "run.dt" : "run.dt_safety")
            << ")\n";
  std::cout << "  " << sim.planned_steps() << " steps to t = "
            << static_cast<double>(sim.planned_steps()) * b.dt << " s";
  if (t.on && t.steps > 0)
    std::cout << ", projected wall time " << wall_words(projected) << " (" << t.steps / t.seconds
              << " steps/s on " << t.threads << " threads, timed over " << t.steps << " steps)";
  std::cout << "\n";
  if (t.on && !t.stopped.empty()) std::cout << "  timing stopped: " << t.stopped << "\n";
  print_mass_scaling_text(sim);
  if (!sim.spec().numerics.preset.empty()) std::cout << numerics_text(sim.spec().numerics);
}

int run_main(int argc, char** argv) {
  CLI::App app{"gouge: a 2D combined finite-discrete element (FDEM) engine"};
  app.require_subcommand(1);
  std::string scene;
  std::vector<std::string> sets;
  std::string output, resume_from, checkpoint;
  std::optional<std::int64_t> stop_after;
  std::string stop_at_stage;
  int threads = 0;
  // Threads: 0 (all cores) up to 4 x the hardware threads (a higher count only oversubscribes).
  const int max_threads = 4 * static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const CLI::Validator thread_count(
      [max_threads](std::string& text) -> std::string {
        int value = -1;
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
        const std::string shown = text.size() > 40 ? text.substr(0, 40) + "..." : text;
        if (ec != std::errc() || end != text.data() + text.size())
          return "wants a whole number of threads, 0 (all cores) to " + std::to_string(max_threads) +
                 ", not '" + shown + "'";
        if (value < 0 || value > max_threads)
          return shown + " is out of range: 0 (all cores) to " + std::to_string(max_threads) +
                 " (4 x this machine's " + std::to_string(max_threads / 4) + " hardware threads)";
        return "";
      },
      "0 to " + std::to_string(max_threads));
  bool json = false, dot = false, quiet = false;
  auto add_common = [&](CLI::App* sub) {
    sub->add_option("scene", scene, "scene file (TOML)")->required();
    sub->add_option("--set", sets, "override a scene value: section.key=value")->take_all();
  };
  auto* run = app.add_subcommand("run", "run a scene");
  add_common(run);
  run->add_option("-o,--output", output, "results file (HDF5; default from the scene)");
  run->add_option("--threads", threads, "worker threads (0: all cores)")->check(thread_count);
  run->add_flag("-q,--quiet", quiet, "no progress lines");
  long long max_steps = -1;
  run->add_option("--max-steps", max_steps, "stop after this many steps (profiling, smoke runs)")
      ->check(CLI::PositiveNumber);
  auto add_run_options = [&](CLI::App* sub) {
    sub->add_option("--checkpoint", checkpoint,
                    "checkpoint file (default: [checkpoint] file, else RESULTS.checkpoint.h5)");
    sub->add_option("--stop-after", stop_after,
                    "stop cleanly with a checkpoint once this many steps are done in all")
        ->check(CLI::NonNegativeNumber);
    sub->add_option("--stop-at-stage", stop_at_stage,
                    "stop cleanly with a checkpoint as the stage of this name begins "
                    "(a state for run --from-state)");
  };
  add_run_options(run);
  auto* resume_option = run->add_option(
      "--resume", resume_from, "continue from this checkpoint (same scene and --set) into its results file");
  std::string from_state;
  run->add_option("--from-state", from_state,
                  "start this scene (its own dt and settings) from the state of another run's "
                  "checkpoint: same meshes and packing; a new results file, not bitwise")
      ->excludes(resume_option);
  auto* resume = app.add_subcommand(
      "resume", "continue a run from a checkpoint (its scene and --set, its results file)");
  resume->add_option("checkpoint", resume_from, "checkpoint file (HDF5)")->required();
  resume->add_option("-o,--output", output, "results file to continue (default: the run's)");
  resume->add_option("--threads", threads, "worker threads (0: all cores)")->check(thread_count);
  resume->add_flag("-q,--quiet", quiet, "no progress lines");
  bool allow_other_build = false;
  resume->add_flag("--allow-other-build", allow_other_build,
                   "continue a checkpoint of another gouge build (not bitwise; noted in /meta)");
  add_run_options(resume);
  auto* check = app.add_subcommand("check", "validate and build a scene without stepping");
  add_common(check);
  check->add_flag("--json", json, "print the report as JSON");
  bool no_timing = false;
  check->add_flag("--no-timing", no_timing,
                  "skip timing a few hundred steps for the projected wall time");
  auto* graph = app.add_subcommand("graph", "print the step graph of a scene");
  add_common(graph);
  graph->add_flag("--dot", dot, "Graphviz dot");
  // Hidden: the scene key tables (engine/scene/scene_keys.hpp) for scenarios/README.md.
  std::string readme;
  bool markdown = false;
  auto* keys = app.add_subcommand("keys", "print the scene key tables as Markdown")->group("");
  keys->add_flag("--markdown", markdown, "print every section's table between its README markers");
  keys->add_option("--readme", readme, "rewrite the generated key tables of this file in place");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }
  try {
    if (keys->parsed()) {
      if (readme.empty()) {
        std::cout << keys_markdown();
        return kExitOk;
      }
      std::ifstream in(readme, std::ios::binary);
      if (!in) throw InputError("cannot read '" + readme + "'");
      std::ostringstream text;
      text << in.rdbuf();
      const std::string updated = with_key_tables(text.str());
      if (updated == text.str()) return kExitOk;
      std::ofstream out(readme, std::ios::binary);
      out << updated;
      if (!out) throw InputError("cannot write '" + readme + "'");
      return kExitOk;
    }
    install_build_handlers();
    std::optional<CheckpointHeader> from;
    if (!resume_from.empty()) from = read_checkpoint_header(resume_from);
    if (!from_state.empty()) (void)read_checkpoint_header(from_state);  // its seal, before the build
    const SceneSpec spec = resume->parsed() ? parse_scene_file(from->scene_path, from->overrides)
                                            : parse_scene_file(scene, sets);
    if (from) {  // refuse a checkpoint of another build or scene before building this one
      CheckpointHeader expected;
      expected.build = build_id();
      expected.scene_path = spec.path;
      expected.overrides = spec.overrides;
      expected.scene_hash = scene_hash(spec);
      check_checkpoint_fits(resume_from, *from, expected, allow_other_build);
    }
    if (graph->parsed()) {
      const Simulation sim(spec);
      const auto specs = sim.graph_specs();
      if (dot) {
        std::cout << to_dot(specs);
      } else {
        const auto edges = derive_edges(specs);
        for (std::size_t i = 0; i < specs.size(); ++i) {
          std::cout << specs[i].name << " <- ";
          bool any = false;
          for (const auto& [a, b] : edges)
            if (b == static_cast<int>(i)) std::cout << (any ? ", " : "") << specs[a].name, any = true;
          std::cout << (any ? "" : "start") << "\n";
        }
      }
      return kExitOk;
    }
    if (check->parsed()) {
      Simulation sim(spec);
      print_check(sim, json, !no_timing);
      return kExitOk;
    }
    // --threads wins over the scene's run.threads; 0 in both: all cores.
    const int wanted = threads > 0 ? threads : spec.run.threads;
    if (wanted > max_threads)
      throw InputError(spec.path + ": run.threads = " + std::to_string(wanted) +
                       " is out of range: 0 (all cores) to " + std::to_string(max_threads) +
                       " (4 x this machine's " + std::to_string(max_threads / 4) + " hardware threads)");
    const int nthreads = wanted > 0 ? wanted : static_cast<int>(tbb::info::default_concurrency());
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                              static_cast<std::size_t>(nthreads));
    Simulation sim(spec);
    RunOptions opt;
    opt.output_path = !output.empty()                  ? output
                      : from && !from->results_path.empty() ? from->results_path
                      : !spec.output.file.empty()         ? spec.output.file
                                                          : spec.name + ".h5";
    opt.resume_from = resume_from;
    opt.from_state = from_state;
    opt.allow_other_build = allow_other_build;
    opt.checkpoint_path = checkpoint;
    opt.stop = &g_stop;
    opt.stop_after = stop_after;
    opt.stop_at_stage = stop_at_stage;
    std::ostringstream cmd;
    for (int i = 0; i < argc; ++i) cmd << (i ? " " : "") << argv[i];
    opt.command_line = cmd.str();
    opt.threads = nthreads;
    opt.progress = !quiet;
    if (max_steps > 0) opt.max_steps = static_cast<Step>(max_steps);
    spdlog::info("{}: {} nodes, {} triangles, dt {:.4g} s ({:.3g} x limit), {} steps, {} threads",
                 spec.path, sim.world().nodes.size(), sim.world().elements.size(), sim.budget().dt,
                 sim.budget().safety(), sim.planned_steps(), nthreads);
    install_stop_handlers();
    const RunSummary s = sim.run(opt);
    if (s.interrupted) {
      const char* why = g_signal == SIGINT    ? "SIGINT"
                        : g_signal == SIGTERM ? "SIGTERM"
                        : stop_at_stage.empty() ? "--stop-after"
                                                : "--stop-at-stage";
      const std::string ckpt = std::filesystem::absolute(s.checkpoint).string();
      spdlog::info("stopped ({}) at step {} (t = {:.6g} s); results so far: {}", why, s.steps,
                   sim.world().clock.time(),
                   std::filesystem::absolute(opt.output_path).string());
      spdlog::info("checkpoint written: {}", ckpt);
      spdlog::info("to continue: gouge resume {}", shell_quote(ckpt));
      return kExitOk;
    }
    spdlog::info("done: {} steps in {:.2f} s ({:.0f} steps/s), worst energy balance error {:.3g}",
                 s.steps, s.wall_seconds, s.steps_per_second, s.worst_balance_error);
    const World& w = sim.world();
    if (w.contact_laws.materials > 0) {
      spdlog::info("contact: {} detections, worst penetration {:.3g} x element altitude",
                   w.contact.detections, w.guard.worst_penetration);
      if (w.contact.pair_steps > 0) {
        const double all = static_cast<double>(w.contact.pair_steps);
        spdlog::info("contact pass: {:.4g} pair-steps, {:.1f} % skipped as still apart, {:.1f} % "
                     "settled apart, {:.1f} % to the kernel", all,
                     100.0 * static_cast<double>(w.contact.skipped_pairs) / all,
                     100.0 * static_cast<double>(w.contact.pair_steps - w.contact.skipped_pairs - w.contact.kernel_pairs) / all,
                     100.0 * static_cast<double>(w.contact.kernel_pairs) / all);
      }
      if (w.contact.late_detections > 0)
        spdlog::warn("{} late detections: contact pairs found already overlapping (missed "
                     "contact); lower dt or raise contact.buffer", w.contact.late_detections);
    }
    spdlog::info("results: {}", std::filesystem::absolute(opt.output_path).string());
    return kExitOk;
  } catch (const InputError& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  } catch (const NumericalError& e) {
    spdlog::error("numerical failure: {}", e.what());
    return kExitNumerical;
  }
}

// What the exception in flight is, for the handlers of last resort.
std::string current_exception_text() {
  const std::exception_ptr e = std::current_exception();
  if (!e) return "no exception (std::terminate called)";
  try {
    std::rethrow_exception(e);
  } catch (const std::exception& x) {
    return cut(x.what(), 2000);
  } catch (const std::string& x) {  // Gmsh throws its messages as std::string
    return cut(x, 2000);
  } catch (const char* x) {
    return x ? cut(x, 2000) : "a null C string";
  } catch (...) {
  }
  return "an exception of an unknown type";
}

// An exception that cannot reach main's handler (thrown inside a library's OpenMP region, or
// out of a noexcept function) ends the process with exit 1 and a message, not SIGABRT.
[[noreturn]] void on_terminate() {
  std::fputs(("gouge: internal error (terminate): " + current_exception_text() + "\n").c_str(),
             stderr);
  std::_Exit(1);
}

}  // namespace

int main(int argc, char** argv) {
  // Log lines (progress, warnings, errors) are diagnostics: standard error, so that
  // `gouge ... > log` still shows a failure and reports (check, graph, keys) stay on stdout.
  spdlog::set_default_logger(spdlog::stderr_color_mt("gouge"));
  spdlog::set_pattern("[%H:%M:%S] %^%l%$ %v");
  std::set_terminate(on_terminate);
  try {
    // Several processes (mpirun, srun): the distributed engine is not built yet (issue 18,
    // docs/mpi.md), and N copies of one run would each write the same results file. Refused
    // before anything is read or written, reported once (by rank 0), exit 2 on every rank.
    gouge::parallel::Comm comm(argc, argv);
    if (comm.size() > 1) {
      if (comm.root())
        spdlog::error("started as {} processes (an MPI launch or a Slurm step): gouge does not distribute a run "
                      "across processes yet (docs/mpi.md); run one process and give it cores "
                      "with --threads; for many runs at once, see tools/sweep --slurm",
                      comm.size());
      comm.barrier();
      return 2;
    }
    return run_main(argc, argv);
  } catch (const std::bad_alloc&) {
    spdlog::critical("out of memory (a scene too large for this machine? see run.max_elements)");
    return 1;
  } catch (const std::exception& e) {
    spdlog::critical("internal error: {}", cut(e.what(), 2000));
    return 1;
  } catch (...) {
    spdlog::critical("internal error: {}", current_exception_text());
    return 1;
  }
}
