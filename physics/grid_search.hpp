// SPDX-License-Identifier: GPL-3.0-or-later
// Broad-phase contact search for triangles (docs/physics.md section 3). Munjiza's NBS (Munjiza &
// Andrews, "NBS contact detection algorithm for bodies of similar size", IJNME 43, 1998) and
// LANL's MRCK (Munjiza, Rougier & John, "MR linear contact detection algorithm", IJNME 66, 2006)
// map elements to a grid of square cells, bucket them in linear time and test only neighbouring
// cells, so the cost is proportional to the number of elements whatever the packing. Both assume
// elements of similar size; for the mixed sizes of a gouge model (fine particle triangles, coarse
// plate triangles) the elements are split into size groups in powers of two, each with its own
// grid (a hierarchy in the spirit of Munjiza's multi-grid variants), see grid_search.cpp.
//
// Only contact-capable elements (those with a node on their body's boundary, docs/physics.md section
// 2; see contact_capable_elements) enter the search, and only they size the cells.
#pragma once
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace gouge {

struct SearchInput {
  std::span<const double> x, y;              // node positions (all nodes of the world), m
  std::span<const std::int32_t> n0, n1, n2;  // element node ids (all elements)
  std::span<const std::int32_t> body;        // body id per element
  std::span<const std::int32_t> candidates;  // contact-capable element ids, strictly ascending
  // m: two elements are a candidate pair if their axis-aligned bounding boxes, each grown by
  // margin/2 on every side, overlap (touching counts). The detection buffer; negative or NaN is
  // taken as zero.
  double margin = 0;
};

struct CandidatePair {  // element ids, a < b, different bodies
  std::int32_t a, b;
  friend bool operator==(const CandidatePair&, const CandidatePair&) = default;
};

// Axis-aligned box of one element grown by margin/2 on every side. Shared by the grid search and
// the brute-force reference so both compare bitwise-identical boxes.
struct Aabb {
  double x0, y0, x1, y1;
};

inline Aabb grown_box(const SearchInput& in, std::int32_t e) {
  const double h = in.margin > 0 ? 0.5 * in.margin : 0.0;
  const double xa = in.x[in.n0[e]], xb = in.x[in.n1[e]], xc = in.x[in.n2[e]];
  const double ya = in.y[in.n0[e]], yb = in.y[in.n1[e]], yc = in.y[in.n2[e]];
  if (std::isnan(xa + xb + xc + ya + yb + yc)) {  // fmin/fmax would drop a NaN node
    const double q = std::numeric_limits<double>::quiet_NaN();
    return {q, q, q, q};
  }
  return {std::fmin(xa, std::fmin(xb, xc)) - h, std::fmin(ya, std::fmin(yb, yc)) - h,
          std::fmax(xa, std::fmax(xb, xc)) + h, std::fmax(ya, std::fmax(yb, yc)) + h};
}

// Elements whose box is not finite (a blown-up simulation) take no part in either search.
inline bool box_is_finite(const Aabb& b) {
  return std::isfinite(b.x0) && std::isfinite(b.y0) && std::isfinite(b.x1) && std::isfinite(b.y1);
}

inline bool boxes_overlap(const Aabb& a, const Aabb& b) {
  return a.x0 <= b.x1 && b.x0 <= a.x1 && a.y0 <= b.y1 && b.y0 <= a.y1;
}

// Reusable buffers of find_pairs: once warmed up to a problem size, repeated searches allocate
// nothing. The counters describe the last search.
struct SearchScratch {
  // Statistics of the last search.
  std::size_t box_tests = 0;  // grid entries visited (each costs at most one box test)
  std::size_t cells = 0;      // cells of all size-group grids together
  std::size_t groups = 0;     // non-empty size groups

  // Internal buffers, indexed by candidate position i (0..candidates.size()-1) unless noted.
  struct Group {
    double x0 = 0, y0 = 0;   // grid origin (smallest box corner of the group), m
    double inv_h = 0;        // 1 / cell size
    std::int64_t nx = 1, ny = 1;
    std::size_t cell_offset = 0;  // first cell in cell_start
  };
  struct IdxPair {
    std::uint32_t a, b;  // candidate positions, a < b
  };
  std::vector<Aabb> box;
  std::vector<int> exponent;           // binary exponent of the box's larger side
  std::vector<std::uint8_t> level;     // size level, 0 = coarsest
  std::vector<std::uint32_t> cell;     // global cell of the box's lower-left corner
  std::vector<std::uint32_t> cell_start;  // per global cell, into items (counting sort)
  std::vector<std::uint32_t> items;    // candidate positions sorted by cell
  std::vector<Aabb> item_box;          // boxes in the same order, for locality
  std::vector<std::int32_t> item_body;
  std::vector<std::int32_t> cand_body;
  std::vector<Group> grid;             // non-empty size groups, coarsest first
  std::vector<std::vector<IdxPair>> block_pairs;  // per kBlock block of candidates
  std::vector<std::size_t> block_tests;
  std::vector<std::size_t> pair_start;  // per candidate position (counting sort of pairs)
};

// All candidate pairs, written to `out` (cleared first), sorted by (a, b), no duplicates, never
// two elements of the same body. Cost O(N) for N candidates of bounded overlap (plus the pairs
// found); the result does not depend on the number of threads.
void find_pairs(const SearchInput& in, SearchScratch& scratch, std::vector<CandidatePair>& out);

// O(N^2) reference for the tests: every two candidates compared.
void find_pairs_brute_force(const SearchInput& in, std::vector<CandidatePair>& out);

// Largest nodal displacement norm between (x_ref, y_ref), the positions at the last detection,
// and (x, y), m. The engine re-detects when it exceeds half the buffer (docs/physics.md section 3).
// A non-finite displacement gives +infinity, so a blown-up state always triggers re-detection.
// Exact (a max), hence the same for any number of threads.
double max_displacement_since(std::span<const double> x, std::span<const double> y,
                              std::span<const double> x_ref, std::span<const double> y_ref);

}  // namespace gouge
