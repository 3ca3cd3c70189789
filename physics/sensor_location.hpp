// SPDX-License-Identifier: GPL-3.0-or-later
// Placing a sensor: its host triangle and barycentric weights in the reference configuration.
#pragma once
#include "components/samplers.hpp"
#include "components/world.hpp"

namespace gouge {

// Appends point (x, y) to the row with its host triangle among those of body b and its
// barycentric weights (reference configuration); false if no triangle of b contains it.
bool locate_sensor(const World& w, BodyId b, double x, double y, SensorRow& row);

}  // namespace gouge
