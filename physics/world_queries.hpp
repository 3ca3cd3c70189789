// SPDX-License-Identifier: GPL-3.0-or-later
// Questions about a built world that the builder, the registry and several systems ask: which
// elements can touch, whether contact, damping or loads can matter, the largest penalty each
// material meets.
#pragma once
#include <cstdint>
#include <vector>

#include "components/world.hpp"

namespace gouge {

// Elements that can touch another body, ascending: every triangle with a node on its body's
// boundary. Those with a boundary edge carry the contact forces on that edge; those that only
// touch the boundary at a node are targets: near a boundary node the overlap of a pressing body
// reaches into them, and without them the forces there are missing and are not the gradient of
// the pair energies (the balance error of a soft contact grew with the penetration).
std::vector<std::int32_t> contact_capable_elements(const World& world);

// True when the scene can have contact: two or more bodies with a contact law table, not all
// of them fixed (engine/contact_reach.cpp also rules out bodies that can never meet).
bool needs_contact(const World& world);

// True when a deformable triangle has a viscous coefficient eta > 0 (a material with damping).
bool any_damping(const World& world);

// True when something loads the nodes: gravity, tractions or a stage drag.
inline bool needs_loads(const World& w) {
  return w.gravity.active() || w.tractions.size() > 0 || w.drag.present;
}

// The largest penalty each material meets (indexed by material), from a body that can move (not
// fixed) of that material against any other body, and the partner material's name. The dt
// budget's contact limit and the guards' current contact step both use it.
struct MaterialPenalty {
  std::vector<double> penalty;         // Pa, 0: the material meets no contact law
  std::vector<std::string> partner;    // the material it meets at that penalty
};
MaterialPenalty largest_penalty_per_material(const World& world);

// The largest tangential stiffness per unit length (Pa/m) each material meets where friction
// acts (mu > 0), counted like largest_penalty_per_material; 0: no frictional law. The dt
// budget's contact limit and the guards take its spring into account (physics/stable_step.hpp).
std::vector<double> largest_tangential_stiffness_per_material(const World& world);

// The total length and the number of the boundary edges of each material's triangles in the
// reference configuration (indexed by material): the default tangential stiffness of a law is
// its penalty over the mean boundary edge of its two materials (docs/physics.md section 2.8).
struct BoundaryEdgeSums {
  std::vector<double> length;         // m
  std::vector<std::size_t> count;
};
BoundaryEdgeSums boundary_edges_per_material(const World& world);

}  // namespace gouge
