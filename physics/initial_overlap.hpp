// SPDX-License-Identifier: GPL-3.0-or-later
// Overlapping triangles: the test of one pair (a mesh check and the build-time check of bodies
// that start inside each other) and the world query behind the latter. The narrow phase is the
// contact potential's exact intersection area (contact::overlap_area), the broad phase the
// contact search's grid (grid_search.hpp), so the cost grows linearly with the element count.
#pragma once
#include <algorithm>
#include <cstdint>

#include "components/world.hpp"
#include "physics/contact_potential.hpp"

namespace gouge {

// Two triangles overlap when their intersection has an area above this fraction of the
// smaller one's area. Triangles that share an edge or a node, or touch along an edge, intersect
// in a segment or a point: zero area, up to rounding of the clipped vertices (a sliver of
// relative area about 1e-16 times the coordinates over the element size, far below 1e-6);
// a real overlap of a millionth of an element is already below any contact's resolution.
inline constexpr double kOverlapAreaFraction = 1e-6;

// Area of a ∩ b, m^2, if it is above kOverlapAreaFraction of the smaller of the two (positive)
// areas; 0 otherwise. Both counter-clockwise.
inline double significant_overlap(const contact::Tri& a, const contact::Tri& b) {
  const double area = contact::overlap_area(a, b);
  const double smaller = 0.5 * std::min(contact::twice_area(a), contact::twice_area(b));
  return area > kOverlapAreaFraction * smaller ? area : 0.0;
}

// The first pair of elements (a < b, in (a, b) order) of two different bodies that the contact
// pairs (not both fixed) whose triangles overlap (significant_overlap) in the current positions;
// a = b = -1 if there is none. All elements take part, not only the contact-capable ones: a
// body can lie wholly inside another's interior.
struct ElementOverlap {
  std::int32_t a = -1, b = -1;
  double area = 0;  // m^2
  bool found() const { return a >= 0; }
};
ElementOverlap first_body_overlap(const World& world);

}  // namespace gouge
