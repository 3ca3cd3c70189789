// SPDX-License-Identifier: GPL-3.0-or-later
// Whole-world quantities for output and the energy balance: element stress, strain energy,
// contact energy, rigid kinetic energy. Deterministic block-ordered sums.
#pragma once
#include <vector>

#include "components/world.hpp"
#include "physics/cst.hpp"

namespace gouge {

// Cauchy stress of element e at the current state (for output), Pa.
cst::Stress element_stress(const World& world, ElementId e);

// Strain energy of the elements in `ranges` (all elements when empty) at the current positions,
// J per unit thickness (deterministic block-ordered sum).
double total_strain_energy(const World& world, const std::vector<IndexRange>& ranges = {});

// Penalty energy of all overlapping pairs at the current positions, J/m (block-ordered sum):
// the normal penalty energy p int_S (phi_a + phi_b) dA plus the elastic energy of the
// tangential (friction) springs in their current slip state.
double total_contact_energy(const World& world);

}  // namespace gouge
