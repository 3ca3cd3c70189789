// SPDX-License-Identifier: GPL-3.0-or-later
// Contact reach: whether a scene's bodies can ever meet, the automatic rule of the contact
// systems' row in the registry (engine/registry.cpp, which also reads effects.contact).
#pragma once
#include <string>
#include <vector>

#include "engine/scene/scene_builder.hpp"
#include "engine/scene/scene_spec.hpp"

namespace gouge {

// "1 body", "3 bodies": a count with its noun, for the reasons `gouge check` prints.
std::string counted(std::size_t n, const char* one, const char* many);

// Whether any two bodies of the built scene can ever touch during the run, and why.
//  - fewer than two bodies, or all bodies fixed (two fixed bodies are never paired): no;
//  - energy enters the scene (gravity, a traction, or a constraint with a non-zero velocity):
//    any body that is not fixed may go anywhere, so yes;
//  - otherwise the total energy never exceeds its initial value E0 (the kinetic energy of the
//    initial velocities: contact is conservative, friction and damping dissipate), so a node
//    of lumped mass m never moves faster than sqrt(2 E0 / m), with a factor 2 on E0 for the
//    bounded energy error of central differences; a rigid body's points no faster than
//    sqrt(4 E0 / M) + sqrt(4 E0 / I) r_max. Over the run's duration T each body stays inside its
//    initial bounding box grown by that speed times T; if no two such boxes (not both fixed)
//    come within the contact buffer, no two bodies can meet. The bound is loose (the lightest
//    node of a body sets it) but honest for a stable step; with run.allow_unstable_dt it is
//    not used.
struct ContactReach {
  bool possible = false;
  std::string reason;
};
ContactReach contact_reach(const SceneSpec& spec, const BuiltScene& built, double duration);

}  // namespace gouge
