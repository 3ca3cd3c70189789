// SPDX-License-Identifier: GPL-3.0-or-later
// The build-time check that no two bodies start inside each other (physics/initial_overlap.hpp
// finds them), unless the scene says contact.allow_initial_overlap = true.
#pragma once
#include "components/world.hpp"
#include "engine/scene/scene_spec.hpp"

namespace gouge {

// When contact is in (`contact`, the plan's choice) and the scene does not allow it, throws
// InputError naming the scene file, the first two overlapping bodies, their two elements (world
// index and triangle within the body) and the overlap area. Bodies the contact never sees (two
// fixed bodies; every body when contact is out) are not checked.
void refuse_initial_overlap(const SceneSpec& spec, const World& world, bool contact);

}  // namespace gouge
