// SPDX-License-Identifier: GPL-3.0-or-later
// Gathering kernel inputs from the stores: a triangle's nodes from a position or velocity column,
// and one contact pair's triangles, velocities and law.
#pragma once
#include <cstddef>
#include <cstdint>

#include "components/world.hpp"
#include "physics/contact_potential.hpp"
#include "physics/cst.hpp"

namespace gouge {

inline cst::Tri triangle_at(const Vec2Column& p, std::int32_t i0, std::int32_t i1, std::int32_t i2) {
  return {p.x[i0], p.y[i0], p.x[i1], p.y[i1], p.x[i2], p.y[i2]};
}

// Loads pair p's two triangles, their node velocities, edge masks and law into `in` (the rest of
// `in`, dt, is the caller's). Out of line: inlining it into the pair pass changes how the compiler
// contracts the kernel's arithmetic into fused multiply-adds, and so the results' last bits.
void load_pair(const World& w, std::size_t p, contact::PairInput& in);

}  // namespace gouge
