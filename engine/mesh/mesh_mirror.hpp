// SPDX-License-Identifier: GPL-3.0-or-later
// Mirror-symmetric meshes: a half mesh (x >= cx) and its reflection about x = cx joined along
// the axis, so a symmetric scene stays symmetric to round-off.
#pragma once
#include "engine/mesh/mesh.hpp"

namespace gouge {

// Joins `half` (every node at x >= cx) with its mirror image. Nodes within 1e-9 of the mesh
// size from the axis are shared. Edge and node sets: each set of the half together with its
// mirror image, "left" and "right" swapped for the image; edges on the axis are dropped; the
// "boundary" set is recomputed from the joined topology. Triangles stay counter-clockwise.
MeshData mirror_about_vertical(const MeshData& half, double cx);

}  // namespace gouge
