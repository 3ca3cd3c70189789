// SPDX-License-Identifier: GPL-3.0-or-later
// Throughput benchmarks, 1 and 2 threads, medians of repeats:
//   gouge_bench [slab] [element_size] [steps] [repeats]  internal force + integration on a slab
//   gouge_bench pack [disks] [steps] [repeats]           a confined dense pack of meshed disks:
//     contact pairs per second in the force pass, detections per 1000 steps, whole-step
//     element-steps per second and the time per system.
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "engine/scene/scene_spec.hpp"
#include "engine/simulation.hpp"

namespace {

// A box of three clamped walls holding `n` bi-disperse disks (0.6 / 0.8 mm radius, the paper's
// particle material, 4 GPa penalty, friction 0.15) on a chequerboard lattice with 5 um gaps,
// thrown down at 0.5 m/s so every disk presses on its neighbours within the first steps.
std::string pack_scene(int n) {
  const int cols = static_cast<int>(std::ceil(std::sqrt(n)));
  const double pitch = 1.405e-3, width = cols * pitch, height = ((n + cols - 1) / cols) * pitch;
  std::string s = R"(
[run]
steps = 1000000
[model]
gravity = [0, -2000]
[output]
energy = false
[[material]]
name = "particle"
density = "1150 kg/m^3"
young = "0.4 GPa"
poisson = 0.4
damping = 0.1
[contact]
penalty = "4 GPa"
friction = 0.15
)";
  auto wall = [&](const char* name, double x0, double y0, double w, double h) {
    s += "[[body]]\nname = \"" + std::string(name) + "\"\nmaterial = \"particle\"\nshape = \"rectangle\"\n" +
         "origin = [" + std::to_string(x0) + ", " + std::to_string(y0) + "]\nsize = [" +
         std::to_string(w) + ", " + std::to_string(h) + "]\nelement_size = 0.0008\n" +
         "[[constraint]]\nbody = \"" + name + "\"\nset = \"boundary\"\nvx = 0\nvy = 0\n";
  };
  wall("floor", -0.003, -0.003, width + 0.006, 0.00298);
  wall("left", -0.003, 0, 0.00298, height + 0.002);
  wall("right", width + 0.00002, 0, 0.00298, height + 0.002);
  for (int k = 0; k < n; ++k) {
    const double r = ((k % cols + k / cols) % 2 == 0) ? 0.6e-3 : 0.8e-3;
    const double cx = (k % cols + 0.5) * pitch, cy = (k / cols + 0.5) * pitch;
    s += "[[body]]\nname = \"d" + std::to_string(k) + "\"\ngroup = \"particles\"\nmaterial = \"particle\"\n" +
         "shape = \"disk\"\ncenter = [" + std::to_string(cx) + ", " + std::to_string(cy) +
         "]\nradius = " + std::to_string(r) + "\nelement_size = " + std::to_string(0.72 * r) +
         "\nvelocity = [0, -0.5]\n";
  }
  return s;
}

int bench_pack(int disks, int steps, int repeats) {
  const auto t0 = std::chrono::steady_clock::now();
  gouge::Simulation sim(gouge::parse_scene_text(pack_scene(disks), "<pack>"));
  const double build = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const gouge::World& w = sim.world();
  const auto ne = static_cast<double>(w.elements.size());
  double particle_triangles = 0;
  for (std::size_t b = 0; b < w.bodies.size(); ++b)
    if (w.bodies.group[b] == "particles")
      particle_triangles += w.bodies.element_end[b] - w.bodies.element_begin[b];
  std::printf("pack: %d disks, %zu triangles (%.1f per disk), %zu nodes, built in %.1f s, dt %.3g s\n",
              disks, w.elements.size(), particle_triangles / disks, w.nodes.size(), build, w.clock.dt);
  for (int i = 0; i < 2000; ++i) sim.step();  // let the pack press together
  const auto names = sim.system_names();
  double rate1 = 0;
  for (int threads : {1, 2}) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    std::vector<double> rates, pair_rates, det_rates;
    std::vector<std::vector<double>> per_system;
    for (int r = 0; r < repeats; ++r) {
      sim.reset_timers();
      const auto det0 = w.contact.detections;
      double pair_steps = 0;
      const auto t1 = std::chrono::steady_clock::now();
      for (int i = 0; i < steps; ++i) {
        sim.step();
        pair_steps += static_cast<double>(w.pairs.size());
      }
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
      const auto sec = sim.system_seconds();
      double force_s = 0;
      for (std::size_t k = 0; k < names.size(); ++k)
        if (names[k].rfind("contact_force", 0) == 0) force_s = sec[k];
      rates.push_back(ne * steps / s);
      pair_rates.push_back(pair_steps / force_s);
      det_rates.push_back(1000.0 * static_cast<double>(w.contact.detections - det0) / steps);
      per_system.push_back(sec);
    }
    auto median = [](std::vector<double> v) { std::sort(v.begin(), v.end()); return v[v.size() / 2]; };
    const double m = median(rates);
    if (threads == 1) rate1 = m;
    std::printf("threads %d: whole step %.1f M element-steps/s (speed-up %.2f), contact force %.1f M pairs/s, "
                "%.1f detections per 1000 steps, %zu pairs\n", threads, m / 1e6, m / rate1,
                median(pair_rates) / 1e6, median(det_rates), w.pairs.size());
    std::printf("  per system (ms per step):");
    for (std::size_t k = 0; k < names.size(); ++k)
      std::printf(" %s %.3f", names[k].c_str(), 1e3 * per_system.back()[k] / steps);
    std::printf("\n");
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "pack")
    return bench_pack(argc > 2 ? std::atoi(argv[2]) : 2000, argc > 3 ? std::atoi(argv[3]) : 500,
                      argc > 4 ? std::atoi(argv[4]) : 3);
  if (argc > 1 && std::string(argv[1]) == "slab") ++argv, --argc;
  const double size = argc > 1 ? std::atof(argv[1]) : 0.003;  // element size, m
  const int steps = argc > 2 ? std::atoi(argv[2]) : 400;
  const int repeats = argc > 3 ? std::atoi(argv[3]) : 5;
  const std::string scene = R"(
[run]
steps = 1000000
[output]
energy = false
[[material]]
name = "rubber"
density = "1150 kg/m^3"
young = "2.5 MPa"
poisson = 0.49
[[body]]
name = "slab"
material = "rubber"
shape = "rectangle"
origin = [0, 0]
size = ["1 m", "0.5 m"]
element_size = )" + std::to_string(size) + R"(
velocity = ["1 mm/s", 0]
angular_velocity = 0.01
)";
  gouge::Simulation sim(gouge::parse_scene_text(scene, "<bench>"));
  const auto ne = static_cast<double>(sim.world().elements.size());
  std::printf("bench: internal_force + integration, %zu triangles, %zu nodes, %d steps x %d repeats\n",
              sim.world().elements.size(), sim.world().nodes.size(), steps, repeats);
  double rate1 = 0;
  for (int threads : {1, 2}) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    for (int i = 0; i < 20; ++i) sim.step();
    std::vector<double> rates;
    for (int r = 0; r < repeats; ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      for (int i = 0; i < steps; ++i) sim.step();
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      rates.push_back(ne * steps / s);
    }
    std::sort(rates.begin(), rates.end());
    const double median = rates[rates.size() / 2];
    if (threads == 1) rate1 = median;
    std::printf("threads %d: median %.1f M element-steps/s (min %.1f, max %.1f)%s\n", threads,
                median / 1e6, rates.front() / 1e6, rates.back() / 1e6,
                threads == 1 ? "" : ("  speed-up " + std::to_string(median / rate1)).c_str());
  }
  return 0;
}
