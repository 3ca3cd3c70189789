// Effects: which systems a scene calls for, derived from what it contains and overridden by its
// [effects] section, each with the reason it is in or out (shown by `gouge check`).
#pragma once
#include <string>
#include <vector>

#include "engine/scene/scene_builder.hpp"
#include "engine/scene/scene_spec.hpp"

namespace gouge {

// One row of `gouge check`: a system and why it is in or out of the graph.
struct SystemChoice {
  std::string name;
  bool active = false;
  std::string reason;
};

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

struct EffectPlan {
  bool contact = false;    // contact_search + contact_force
  bool friction = false;   // frictional variant of contact_force
  bool damping = false;    // viscous variant of internal_force
  bool loads = false;
  bool sensors = false;
  bool probes = false;
  bool energy = false;
  bool internal_force = false;  // some body is deformable
  bool integration = false;     // likewise (its nodes)
  bool rigid = false;           // rigid_force + rigid_motion
  std::vector<SystemChoice> choices;  // registry order
};

// The systems of the scene. Throws InputError for an effect forced "on" whose prerequisites are
// missing, naming the [effects] key and what is missing.
EffectPlan plan_effects(const SceneSpec& spec, const BuiltScene& built);

}  // namespace gouge
