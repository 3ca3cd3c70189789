// SPDX-License-Identifier: GPL-3.0-or-later
// Sensor placement: the triangle of the body whose smallest barycentric weight is largest.
#include "physics/sensor_location.hpp"

#include <cmath>

namespace gouge {

bool locate_sensor(const World& w, BodyId b, double x, double y, SensorRow& row) {
  const auto& el = w.elements;
  const auto& p = w.nodes.reference;
  double best = -1e300;
  std::array<std::int32_t, 3> best_nodes{};
  std::array<double, 3> best_w{};
  for (auto e = w.bodies.element_begin[b.index()]; e < w.bodies.element_end[b.index()]; ++e) {
    const std::array<std::int32_t, 3> n = {el.node[0][e], el.node[1][e], el.node[2][e]};
    const double ax = p.x[n[0]], ay = p.y[n[0]], bx = p.x[n[1]], by = p.y[n[1]];
    const double cx = p.x[n[2]], cy = p.y[n[2]];
    const double det = (bx - ax) * (cy - ay) - (cx - ax) * (by - ay);
    const double w1 = ((x - ax) * (cy - ay) - (cx - ax) * (y - ay)) / det;
    const double w2 = ((bx - ax) * (y - ay) - (x - ax) * (by - ay)) / det;
    const double w0 = 1.0 - w1 - w2;
    const double worst = std::fmin(w0, std::fmin(w1, w2));
    if (worst > best) best = worst, best_nodes = n, best_w = {w0, w1, w2};
  }
  if (best < -1e-9) return false;
  row.nodes.push_back(best_nodes);
  row.weights.push_back(best_w);
  row.reference.push_back({x, y});
  return true;
}

}  // namespace gouge
