// SPDX-License-Identifier: GPL-3.0-or-later
// Strips along x for the distributed engine (docs/mpi.md): where to cut so that each rank gets
// about the same work, which nodes a rank owns, which elements and pairs it computes (every one
// touching an owned node) and which nodes it needs from others (ghosts). Pure functions of a
// world: no MPI here, so every rank computes the same answer from the same state, and the tests
// check the completeness a bitwise-equal distributed step rests on.
#pragma once
#include <cstdint>
#include <vector>

#include "components/world.hpp"

namespace gouge::parallel {

// Cut positions: rank r owns x in [cuts[r-1], cuts[r]) (cuts[-1] = -inf, the last rank to +inf).
struct Strips {
  std::vector<double> cuts;  // ranks - 1 ascending positions, m
  int ranks() const { return static_cast<int>(cuts.size()) + 1; }
  int owner(double x) const;
};

// Work model: one unit per element (at its centroid) and pair_weight units per candidate pair
// (at the mean of its two centroids); the cuts split the total into `ranks` equal parts, to
// within one item's weight.
Strips balanced_strips(const World& w, int ranks, double pair_weight);

// Work of each rank under `strips` (the elements and pairs it computes, with the same weights:
// an item touching nodes of two ranks counts on both).
std::vector<double> strip_work(const World& w, const Strips& strips, double pair_weight);

// What one rank holds: ascending global ids.
struct RankSets {
  std::vector<std::int32_t> owned;     // nodes whose position is in the rank's strip
  std::vector<std::int32_t> elements;  // elements with an owned node
  std::vector<std::int32_t> pairs;     // candidate pairs with an owned node
  std::vector<std::int32_t> ghosts;    // other nodes of those elements and pairs
};

RankSets rank_sets(const World& w, const Strips& strips, int rank);

}  // namespace gouge::parallel
