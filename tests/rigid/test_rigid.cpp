// SPDX-License-Identifier: GPL-3.0-or-later
// Rigid and fixed bodies: free flight conserves momentum and angular momentum to round-off, a
// very stiff deformable body moves like the rigid one, collisions conserve momentum, sensors
// read the rigid motion, fixed bodies never move, and the scene rules for kinds.
#include <doctest/doctest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "engine/errors.hpp"
#include "physics/sensor_location.hpp"
#include "systems/sensors/sensors.hpp"
#include "tests/support.hpp"

using namespace gouge;

namespace {

const std::string& kMaterial = test::kSoftMaterial;

std::string rectangle(const std::string& kind, const std::string& extra = "") {
  return "[[body]]\nname = \"r\"\nmaterial = \"m\"\nkind = \"" + kind +
         "\"\nshape = \"rectangle\"\norigin = [0.1, 0.2]\nsize = [0.1, 0.05]\nelement_size = 0.0125\n" +
         extra;
}

struct Momenta {
  double px = 0, py = 0, l = 0;  // sum m v and sum m x cross v (about the origin)
};

Momenta momenta(const World& w) {
  Momenta m;
  const auto& n = w.nodes;
  for (std::size_t i = 0; i < n.size(); ++i) {
    m.px += n.mass[i] * n.velocity.x[i];
    m.py += n.mass[i] * n.velocity.y[i];
    m.l += n.mass[i] * (n.position.x[i] * n.velocity.y[i] - n.position.y[i] * n.velocity.x[i]);
  }
  return m;
}

// Mass-weighted centre and best-fit rotation angle of body b from its reference.
void pose(const World& w, std::size_t b, double& cx, double& cy, double& angle) {
  const auto& n = w.nodes;
  double m = 0, x = 0, y = 0, X = 0, Y = 0;
  for (auto i = w.bodies.node_begin[b]; i < w.bodies.node_end[b]; ++i) {
    m += n.mass[i];
    x += n.mass[i] * n.position.x[i];
    y += n.mass[i] * n.position.y[i];
    X += n.mass[i] * n.reference.x[i];
    Y += n.mass[i] * n.reference.y[i];
  }
  cx = x / m, cy = y / m, X /= m, Y /= m;
  double s = 0, c = 0;
  for (auto i = w.bodies.node_begin[b]; i < w.bodies.node_end[b]; ++i) {
    const double rx = n.reference.x[i] - X, ry = n.reference.y[i] - Y;
    const double qx = n.position.x[i] - cx, qy = n.position.y[i] - cy;
    s += n.mass[i] * (rx * qy - ry * qx);
    c += n.mass[i] * (rx * qx + ry * qy);
  }
  angle = std::atan2(s, c);
}

std::string error_of(const std::string& scene) {
  try {
    test::make_sim(scene);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_SUITE("rigid") {
  TEST_CASE("free flight: momentum and angular momentum conserved to round-off and the shape exact") {
    // 5000 steps of 0.1 ms at 30 rad/s: 15 rad, about 2.4 turns.
    const double dt = 1e-4, omega = 30;
    auto sim = test::make_sim("[run]\nsteps = 5000\ndt = 1e-4\n" + kMaterial +
                              rectangle("rigid", "velocity = [1, 0.5]\nangular_velocity = 30\n"));
    World& w = sim->world();
    CHECK(sim->system_names() == std::vector<std::string>{"rigid_force", "energy", "rigid_motion"});
    const auto& r = w.rigid;
    REQUIRE(r.size() == 1);
    const double m = r.mass[0], inertia = r.inertia[0];
    CHECK(m == doctest::Approx(1000 * 0.1 * 0.05).epsilon(1e-12));
    sim->step();
    const Momenta m0 = momenta(w);
    // The discrete angular momentum sum m x_{n+1} x v_{n+1/2} of a rigid rotation by omega dt per
    // step is I sin(omega dt) / dt + M c x v exactly (the velocities are the chords of the step).
    const double l_expected = inertia * std::sin(omega * dt) / dt + m * (r.cx[0] * 0.5 - r.cy[0] * 1.0);
    CHECK(m0.l == doctest::Approx(l_expected).epsilon(1e-12));
    CHECK(m0.px == doctest::Approx(m * 1.0).epsilon(1e-12));
    CHECK(m0.py == doctest::Approx(m * 0.5).epsilon(1e-12));
    const auto& n = w.nodes;
    auto dist = [&](std::size_t i, std::size_t j, const Vec2Column& p) {
      return std::hypot(p.x[i] - p.x[j], p.y[i] - p.y[j]);
    };
    const std::size_t last = n.size() - 1;
    double worst_p = 0, worst_l = 0, worst_shape = 0, worst_chord = 0;
    for (int s = 1; s < 5000; ++s) {
      const std::vector<double> x0 = n.position.x, y0 = n.position.y;
      sim->step();
      const Momenta mk = momenta(w);
      worst_p = std::max(worst_p, std::hypot(mk.px - m0.px, mk.py - m0.py) / std::hypot(m0.px, m0.py));
      worst_l = std::max(worst_l, std::fabs(mk.l - m0.l) / std::fabs(m0.l));
      for (std::size_t i : {std::size_t{1}, last / 2, last})
        worst_shape = std::max(worst_shape, std::fabs(dist(0, i, n.position) - dist(0, i, n.reference)));
      for (std::size_t i = 0; i < n.size(); i += 7)  // velocity = (x_{n+1} - x_n) / dt
        worst_chord = std::max(worst_chord, std::hypot((n.position.x[i] - x0[i]) / dt - n.velocity.x[i],
                                                       (n.position.y[i] - y0[i]) / dt - n.velocity.y[i]));
    }
    CHECK(r.angle[0] == doctest::Approx(omega * dt * 5000).epsilon(1e-12));
    // Round-off: 5000 steps of relative 1e-16 errors stay far below 1e-12.
    CHECK(worst_p < 1e-12);
    CHECK(worst_l < 1e-12);
    CHECK(worst_shape < 1e-13);  // m, on a 0.11 m body
    // The difference quotient loses |x| eps / dt ~ 0.5e-16 / 1e-4 ~ 1e-12 m/s to cancellation.
    CHECK(worst_chord < 1e-10);
  }

  TEST_CASE("a rigid body needs run.dt when nothing limits the step") {
    const std::string e = error_of("[run]\nsteps = 5\n" + kMaterial + rectangle("rigid"));
    CHECK(e.find("give run.dt") != std::string::npos);
  }

  TEST_CASE("a very stiff deformable body moves like the rigid one (1e-7 of the motion)") {
    // A spinning, translating block pushed by a traction on its right edge (a force and a
    // torque). With E = 1e11 Pa the elastic strains are below 1e-8 (t/E = 1e-8, centrifugal
    // rho omega^2 R^2 / E ~ 1e-10), so the deformable body's centre and rotation should follow
    // the rigid body's within about 1e-8 of their motion (measured: 3e-11 and 2e-9); the
    // tolerance is 1e-7. Both use the lumped nodal masses: the exact polygon moment is 3.5 %
    // below the lumped one on this mesh, which would change the angle by about 0.7 % and fail.
    const std::string scene =
        "[run]\nsteps = 30000\ndt = 3e-7\n[output]\nenergy = false\n" + kMaterial +
        "[[traction]]\nbody = \"r\"\nset = \"right\"\ntraction = [0, 1e3]\n";
    const std::string motion = "velocity = [1, 0]\nangular_velocity = 10\n";
    auto rigid = test::make_sim(scene + rectangle("rigid", motion));
    auto stiff = test::make_sim(scene + rectangle("deformable", motion), {"material.m.young=1e11"});
    double cx0, cy0, a0;
    pose(rigid->world(), 0, cx0, cy0, a0);
    for (int s = 0; s < 30000; ++s) {
      rigid->step();
      stiff->step();
    }
    double rx, ry, ra, sx, sy, sa;
    pose(rigid->world(), 0, rx, ry, ra);
    pose(stiff->world(), 0, sx, sy, sa);
    const double moved = std::hypot(rx - cx0, ry - cy0);
    CHECK(moved > 0.005);       // 1 m/s for 9 ms, plus the push
    CHECK(ra > 0.09);           // 10 rad/s for 9 ms, plus the torque
    CHECK(std::hypot(sx - rx, sy - ry) < 1e-7 * moved);
    CHECK(std::fabs(sa - ra) < 1e-7 * ra);
    // and the rigid body's own pose agrees with its state
    CHECK(ra == doctest::Approx(rigid->world().rigid.angle[0]).epsilon(1e-9));
  }

  TEST_CASE("two rigid discs colliding with friction: momentum conserved to round-off") {
    auto sim = test::make_sim(R"(
[run]
steps = 3000
[contact]
penalty = 1e8
friction = 0.3
[[material]]
name = "m"
density = 1000
young = 1e6
poisson = 0.3
[[body]]
name = "a"
material = "m"
kind = "rigid"
shape = "disk"
center = [0, 0]
radius = 0.01
element_size = 0.002
velocity = [2, 0]
angular_velocity = 40
[[body]]
name = "b"
material = "m"
kind = "rigid"
shape = "disk"
center = [0.0205, 0.008]
radius = 0.01
element_size = 0.002
velocity = [-1, 0]
)");
    World& w = sim->world();
    const Momenta m0 = momenta(w);
    const double p0 = std::hypot(m0.px, m0.py);
    double worst = 0;
    for (int s = 0; s < 3000; ++s) {
      sim->step();
      const Momenta mk = momenta(w);
      worst = std::max(worst, std::hypot(mk.px - m0.px, mk.py - m0.py) / p0);
    }
    CHECK(w.contact.detections >= 1);
    CHECK(w.energy.friction > 0);                     // they slid on each other
    CHECK(std::fabs(w.rigid.vy[1]) > 0.05);           // an oblique hit: b was pushed sideways
    CHECK(worst < 1e-12);                              // equal and opposite pair forces
  }

  TEST_CASE("a sensor on a rigid body reads the rigid motion (round-off)") {
    const double dt = 1e-4, omega = 5, vx = 0.3, vy = -0.2;
    auto sim = test::make_sim("[run]\nsteps = 400\ndt = 1e-4\n" + kMaterial +
                              rectangle("rigid", "velocity = [0.3, -0.2]\nangular_velocity = 5\n"));
    World& w = sim->world();
    SensorRow row;
    row.name = "s";
    const double points[2][2] = {{0.12, 0.21}, {0.19, 0.24}};
    for (const auto& p : points) REQUIRE(locate_sensor(w, BodyId(0), p[0], p[1], row));
    Sensors sensors(w, {row}, {});
    const double cx = w.rigid.cx[0], cy = w.rigid.cy[0];
    double worst = 0;
    for (int n = 0; n < 400; ++n) {
      sensors.run({w.clock.step, w.clock.time(), dt});  // the state of step n (free flight: no wrench)
      const double a = omega * dt * n, c = std::cos(a), s = std::sin(a);
      const auto& v = sensors.values(0);
      for (std::size_t k = 0; k < 2; ++k) {
        const double rx = points[k][0] - cx, ry = points[k][1] - cy;
        const double qx = c * rx - s * ry, qy = s * rx + c * ry;  // R(omega t) r0
        const double ux = cx + vx * n * dt + qx - points[k][0];
        const double uy = cy + vy * n * dt + qy - points[k][1];
        worst = std::max({worst, std::fabs(v[k] - ux), std::fabs(v[2 + k] - uy),
                          std::fabs(v[4 + k] - (vx - omega * qy)), std::fabs(v[6 + k] - (vy + omega * qx))});
      }
      sim->step();
    }
    CHECK(w.rigid.angle[0] > 0.19);
    CHECK(worst < 1e-12);  // m and m/s: round-off of the placement and interpolation
  }

  TEST_CASE("a fixed body never moves and a block comes to rest on it") {
    auto sim = test::make_sim(R"(
[run]
end_time = 0.15
[model]
gravity = [0, -9.81]
[contact]
penalty = 1e8
[[material]]
name = "m"
density = 1000
young = 1e6
poisson = 0.3
damping = 0.5
[[body]]
name = "base"
material = "m"
kind = "fixed"
shape = "rectangle"
origin = [0, 0]
size = [0.1, 0.02]
element_size = 0.01
[[body]]
name = "block"
material = "m"
shape = "rectangle"
origin = [0.025, 0.021]
size = [0.05, 0.02]
element_size = 0.005
)");
    World& w = sim->world();
    const auto block_nodes = w.bodies.node_end[1] - w.bodies.node_begin[1];
    const auto& choices = sim->choices();
    const auto integration = std::find_if(choices.begin(), choices.end(),
                                          [](const SystemChoice& c) { return c.name == "integration"; });
    REQUIRE(integration != choices.end());
    CHECK(integration->reason == std::to_string(block_nodes) + " nodes of 1 deformable body");
    for (Step s = 0; s < sim->planned_steps(); ++s) sim->step();
    for (auto i = w.bodies.node_begin[0]; i < w.bodies.node_end[0]; ++i) {
      CHECK(w.nodes.position.x[i] == w.nodes.reference.x[i]);  // exactly: no integration at all
      CHECK(w.nodes.position.y[i] == w.nodes.reference.y[i]);
      CHECK(w.nodes.velocity.x[i] == 0.0);
      CHECK(w.nodes.velocity.y[i] == 0.0);
    }
    double lowest = 1;
    for (auto i = w.bodies.node_begin[1]; i < w.bodies.node_end[1]; ++i)
      lowest = std::min(lowest, w.nodes.position.y[i]);
    // It fell 1 mm and rests on the base's top (y = 0.02) within 0.1 mm of penetration.
    CHECK(lowest == doctest::Approx(0.02).epsilon(5e-3));
    CHECK(std::fabs(test::body_mean(w, "block", w.nodes.velocity.y)) < 1e-3);
  }

  TEST_CASE("scene rules: no constraint on rigid or fixed bodies and no velocity or load on fixed ones") {
    std::string e = error_of("[run]\nsteps = 5\ndt = 1e-5\n" + kMaterial + rectangle("rigid") +
                             "[[constraint]]\nbody = \"r\"\nset = \"left\"\nvx = 0\n");
    CHECK(e.find("deformable bodies only") != std::string::npos);
    CHECK(e.find("is rigid") != std::string::npos);
    e = error_of("[run]\nsteps = 5\ndt = 1e-5\n" + kMaterial + rectangle("fixed", "velocity = [1, 0]\n"));
    CHECK(e.find("a fixed body never moves") != std::string::npos);
    e = error_of("[run]\nsteps = 5\ndt = 1e-5\n" + kMaterial + rectangle("fixed") +
                 "[[traction]]\nbody = \"r\"\nset = \"top\"\npressure = 1\n");
    CHECK(e.find("is fixed and never moves") != std::string::npos);
  }

  TEST_CASE("a scene built twice in one process has bitwise the same nodes whatever came before") {
    // Regression: after the scene-rule cases above had meshed their rectangles, the disc stack
    // built twice came out with coordinates one ulp apart (Gmsh kept state between meshes), and
    // the 1-and-2-thread comparison below failed when run in one process with them.
    std::string e = error_of("[run]\nsteps = 5\ndt = 1e-5\n" + kMaterial + rectangle("rigid") +
                             "[[constraint]]\nbody = \"r\"\nset = \"left\"\nvx = 0\n");
    CHECK(e.find("deformable bodies only") != std::string::npos);
    const auto a = test::load_sim("verification/disc_stack.toml");
    const auto b = test::load_sim("verification/disc_stack.toml");
    CHECK(a->world().nodes.position.x == b->world().nodes.position.x);
    CHECK(a->world().nodes.position.y == b->world().nodes.position.y);
  }

  TEST_CASE("rigid discs on a stack with friction: bitwise identical on 1 and 2 threads") {
    // Three of the five discs rigid, between deformable discs and on the clamped deformable
    // floor: rigid-rigid, rigid-deformable and deformable-deformable contacts with friction.
    const std::vector<std::string> set = {"run.end_time=\"5 ms\"", "body.disc0.kind=rigid",
                                          "body.disc2.kind=rigid", "body.disc4.kind=rigid"};
    auto state = [&](int threads) {
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
      auto sim = test::load_sim("verification/disc_stack.toml", set);
      for (Step n = 0; n < 6000; ++n) sim->step();
      const World& w = sim->world();
      CHECK(w.rigid.size() == 3);
      CHECK(w.pairs.size() > 10);
      std::vector<double> out = w.nodes.position.x;
      out.insert(out.end(), w.nodes.position.y.begin(), w.nodes.position.y.end());
      out.insert(out.end(), w.nodes.velocity.x.begin(), w.nodes.velocity.x.end());
      out.insert(out.end(), w.rigid.omega.begin(), w.rigid.omega.end());
      out.push_back(w.energy.total());
      return out;
    };
    const auto one = state(1), two = state(2);
    REQUIRE(one.size() == two.size());
    CHECK(std::memcmp(one.data(), two.data(), one.size() * sizeof(double)) == 0);
  }

  TEST_CASE("the fault with rigid particles: the particles are rigid and the rest deformable") {
    auto sim = test::load_sim("fault/reduced.toml", {"fault.particle_kind=rigid"});
    const World& w = sim->world();
    CHECK(w.rigid.size() == sim->fault().particles);
    CHECK(w.bodies.count(BodyKind::Deformable) == 6);  // plates, bars, foam
    const auto names = sim->system_names();
    CHECK(std::find(names.begin(), names.end(), "rigid_motion") != names.end());
    CHECK(std::find(names.begin(), names.end(), "internal_force") != names.end());
    std::size_t particle_triangles = 0;
    for (std::size_t b = 0; b < w.bodies.size(); ++b)
      if (w.bodies.kind[b] == BodyKind::Rigid)
        particle_triangles += static_cast<std::size_t>(w.bodies.element_end[b] - w.bodies.element_begin[b]);
    CHECK(w.elements.slot_fx.size() == 3 * (w.elements.size() - particle_triangles));
  }
}
