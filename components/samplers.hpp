// SPDX-License-Identifier: GPL-3.0-or-later
// The points the sampling systems read, made by the scene builder: probes (one node each) and
// sensor rows (points interpolated in their host triangles).
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace gouge {

// A [[probe]]: the node nearest its point, written as /probes/NAME/{x,y,vx,vy}.
struct ProbePoint {
  std::string name;
  std::int32_t node = -1;
};

// A named row of sensors (e.g. "upper": the tooth centres of the upper plate), written as
// /sensors/NAME/{ux,uy,vx,vy} with one column per sensor.
struct SensorRow {
  std::string name;
  std::vector<std::array<std::int32_t, 3>> nodes;  // host triangle's nodes per sensor
  std::vector<std::array<double, 3>> weights;      // barycentric weights per sensor
  std::vector<std::array<double, 2>> reference;    // reference position per sensor, m
};

}  // namespace gouge
