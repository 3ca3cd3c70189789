// SPDX-License-Identifier: GPL-3.0-or-later
// Renumbers a mesh for memory locality: triangles along a Morton (Z-order) curve of their
// centroids, nodes in order of first use by those triangles, so the force and gather passes
// stream through nearby memory.
#pragma once
#include "engine/mesh/mesh.hpp"

namespace gouge {

// Reorders in place; sets are renumbered (node sets stay sorted). Deterministic.
void reorder_for_locality(MeshData& mesh);

}  // namespace gouge
