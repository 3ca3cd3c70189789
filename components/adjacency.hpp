// SPDX-License-Identifier: GPL-3.0-or-later
// Builds the CSR node-to-element adjacency used to gather element-local force slots per node.
#pragma once
#include "components/stores.hpp"

namespace gouge {

// Slots of each node in ascending element order, so gathered sums do not depend on threads.
// Slot 3 k + local belongs to the k-th element of `ranges` taken in order (all elements when
// `ranges` is empty); nodes of other elements get empty lists.
NodeElementAdjacency build_adjacency(const ElementStore& elements, std::size_t node_count,
                                     const std::vector<IndexRange>& ranges = {});

}  // namespace gouge
