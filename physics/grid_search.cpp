// SPDX-License-Identifier: GPL-3.0-or-later
// Broad-phase contact search: size-grouped uniform grids with counting-sort buckets
// (Munjiza & Andrews 1998, NBS; Munjiza, Rougier & John 2006, MRCK).
//
// Scheme, for N candidates with grown boxes b_i and extents e_i = max(width, height):
//  1. Size groups. e_i = f 2^k with f in [0.5, 1) (frexp); group = kmax - k, so group 0 holds the
//     coarsest elements and all extents of one group lie within a factor 2. Extents below
//     2^-kLevels of the largest (or zero) merge into the finest group.
//  2. One grid per non-empty group: cell size h_g = the group's largest extent (slightly enlarged
//     against rounding), origin and extent from the lower-left corners of the group's boxes.
//     If that gives more than 4 n_g cells, h_g grows until it does not (the cap of the brief).
//     Each element is bucketed into ONE cell: the cell of its lower-left corner. All groups share
//     one counting sort over the concatenated cells (count, prefix sum, scatter): O(N + cells),
//     and cells <= about 4N + groups.
//  3. Query. Element i (group g) scans, in every grid G <= g (its own and the coarser ones), the
//     cells [cell(x0_i) - 1, cell(x1_i)] x [cell(y0_i) - 1, cell(y1_i)]. Correct: if j in G
//     overlaps i then x0_j <= x1_i, and x0_j >= x1_j - e_j >= x0_i - e_j > x0_i - h_G, so the
//     cell of x0_j is in that range (floor((x - X0) / h) is monotone in x, and h_G exceeds e_j by
//     a relative 1e-6, far above the rounding of the cell index). In its own grid i keeps only
//     j > i; across grids the pair is found only from its finer element; so each pair is found
//     exactly once. Since e_i < h_G for G < g and e_i <= h_g, the range is at most 3 x 3 cells.
//  4. Why linear: a query visits <= 9 cells in each of the <= kLevels + 1 (in practice a few)
//     grids. Elements of group G have extents in (h_G / 2, h_G], so with bounded overlap (a
//     contact penetration is a fraction of an element) a cell holds O(1) of them, and a query
//     costs O(1) per grid. The pair list is ordered by a counting sort on its first element and a
//     sort of each (small) bucket. Mixed sizes do not degenerate: 20 mm plate triangles get their
//     own coarse grid and never set the cell size of the 0.1 mm particle grid.
//  Limitation (as NBS/MRCK): the cell cap makes a grid coarser when a group's elements are few
//  and spread over a much larger area than they cover (e.g. two far clusters); then a cell can
//  hold many of them.
//
// Parallel: boxes, cells and queries run over fixed blocks of kBlock candidates (tbb); pairs go
// to per-block vectors; the final order is a sort of the set, so it is independent of threads.
#include "physics/grid_search.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <array>
#include <cassert>
#include <limits>

#include "physics/blocks.hpp"

namespace gouge {

namespace {

constexpr int kLevels = 40;                      // finest group index; groups 0..kLevels
constexpr std::uint8_t kSkip = 0xff;             // non-finite box: not searched
constexpr int kZeroExtent = std::numeric_limits<int>::min();
constexpr double kCellSlack = 1.0 + 1e-6;        // cell size over the largest extent
constexpr std::size_t kCellsPerElement = 4;      // cell cap, cells <= 4 n_g

// Cell index of coordinate v in a grid of n cells, clamped to [0, n - 1] (NaN -> 0).
inline std::int64_t clamp_cell(double c, std::int64_t n) {
  if (!(c > 0.0)) return 0;
  if (c >= static_cast<double>(n - 1)) return n - 1;
  return static_cast<std::int64_t>(c);
}

std::size_t block_count(std::size_t n) { return (n + kBlock - 1) / kBlock; }

}  // namespace

void find_pairs(const SearchInput& in, SearchScratch& s, std::vector<CandidatePair>& out) {
  out.clear();
  s.box_tests = 0;
  s.cells = 0;
  s.groups = 0;
  const std::size_t n = in.candidates.size();
  if (n < 2) return;
  assert(n < (std::size_t{1} << 29));  // cells (<= 4n + groups) index with 32 bits
  const std::size_t blocks = block_count(n);

  // 1. Boxes and the binary exponent of their extent.
  s.box.resize(n);
  s.exponent.resize(n);
  s.level.resize(n);
  s.cell.resize(n);
  s.cand_body.resize(n);
  s.block_tests.assign(blocks, 0);
  if (s.block_pairs.size() < blocks) s.block_pairs.resize(blocks);
  tbb::parallel_for(std::size_t{0}, blocks, [&](std::size_t blk) {
    const std::size_t end = std::min(n, (blk + 1) * kBlock);
    for (std::size_t i = blk * kBlock; i < end; ++i) {
      const std::int32_t e = in.candidates[i];
      assert(i == 0 || in.candidates[i - 1] < e);
      const Aabb b = grown_box(in, e);
      s.box[i] = b;
      s.cand_body[i] = in.body[e];
      if (!box_is_finite(b)) {
        s.level[i] = kSkip;
        continue;
      }
      s.level[i] = 0;
      const double ext = std::fmax(b.x1 - b.x0, b.y1 - b.y0);
      int k = kZeroExtent;
      if (ext > 0.0) std::frexp(ext, &k);
      s.exponent[i] = k;
    }
  });

  // 2. Size groups: level, count, largest extent and corner bounds per level (serial, O(N)).
  int kmax = kZeroExtent;
  for (std::size_t i = 0; i < n; ++i)
    if (s.level[i] != kSkip) kmax = std::max(kmax, s.exponent[i]);
  struct LevelStats {
    std::size_t count = 0;
    double ext = 0, x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  };
  std::array<LevelStats, kLevels + 1> stats{};
  for (std::size_t i = 0; i < n; ++i) {
    if (s.level[i] == kSkip) continue;
    const int k = s.exponent[i];
    const int lv = (k == kZeroExtent) ? kLevels : std::clamp(kmax - k, 0, kLevels);
    s.level[i] = static_cast<std::uint8_t>(lv);
    const Aabb& b = s.box[i];
    LevelStats& st = stats[lv];
    const double ext = std::fmax(b.x1 - b.x0, b.y1 - b.y0);
    if (st.count++ == 0) {
      st.ext = ext, st.x0 = st.x1 = b.x0, st.y0 = st.y1 = b.y0;
    } else {
      st.ext = std::fmax(st.ext, ext);
      st.x0 = std::fmin(st.x0, b.x0), st.x1 = std::fmax(st.x1, b.x0);
      st.y0 = std::fmin(st.y0, b.y0), st.y1 = std::fmax(st.y1, b.y0);
    }
  }

  // One grid per non-empty level, coarsest first; level_grid maps a level to its grid.
  std::array<std::uint8_t, kLevels + 1> level_grid{};
  s.grid.clear();
  std::size_t total_cells = 0;
  for (int lv = 0; lv <= kLevels; ++lv) {
    const LevelStats& st = stats[lv];
    if (st.count == 0) continue;
    const double w = st.x1 - st.x0, hgt = st.y1 - st.y0;
    double h = st.ext * kCellSlack;
    if (!(h > 0.0)) h = std::fmax(std::fmax(w, hgt), 1.0);  // all boxes are points
    const double cap = static_cast<double>(kCellsPerElement * st.count);
    for (;;) {  // enlarge cells until nx * ny <= cap (a few passes at most)
      const double fx = std::floor(w / h) + 1.0, fy = std::floor(hgt / h) + 1.0;
      if (fx * fy <= cap) break;
      h *= std::fmax(1.01, std::sqrt(fx) * std::sqrt(fy / cap));  // no overflow
    }
    SearchScratch::Group g;
    g.x0 = st.x0, g.y0 = st.y0, g.inv_h = 1.0 / h;
    // Bucket indices use the same expression as the queries: clamp_cell(floor((x - x0) / h)).
    g.nx = static_cast<std::int64_t>(std::floor(w * g.inv_h)) + 1;
    g.ny = static_cast<std::int64_t>(std::floor(hgt * g.inv_h)) + 1;
    g.cell_offset = total_cells;
    total_cells += static_cast<std::size_t>(g.nx * g.ny);
    level_grid[lv] = static_cast<std::uint8_t>(s.grid.size());
    s.grid.push_back(g);
  }
  s.groups = s.grid.size();
  s.cells = total_cells;

  // 3. Cell of each box's lower-left corner in its own grid, then one counting sort.
  tbb::parallel_for(std::size_t{0}, blocks, [&](std::size_t blk) {
    const std::size_t end = std::min(n, (blk + 1) * kBlock);
    for (std::size_t i = blk * kBlock; i < end; ++i) {
      if (s.level[i] == kSkip) continue;
      const SearchScratch::Group& g = s.grid[level_grid[s.level[i]]];
      const std::int64_t cx = clamp_cell(std::floor((s.box[i].x0 - g.x0) * g.inv_h), g.nx);
      const std::int64_t cy = clamp_cell(std::floor((s.box[i].y0 - g.y0) * g.inv_h), g.ny);
      s.cell[i] = static_cast<std::uint32_t>(g.cell_offset + static_cast<std::size_t>(cy * g.nx + cx));
    }
  });
  s.cell_start.assign(total_cells + 1, 0);
  std::size_t placed = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (s.level[i] != kSkip) ++s.cell_start[s.cell[i] + 1], ++placed;
  for (std::size_t c = 0; c < total_cells; ++c) s.cell_start[c + 1] += s.cell_start[c];
  s.items.resize(placed);
  s.item_box.resize(placed);
  s.item_body.resize(placed);
  for (std::size_t i = 0; i < n; ++i) {  // ascending i: a cell lists its items in order
    if (s.level[i] == kSkip) continue;
    const std::uint32_t k = s.cell_start[s.cell[i]]++;
    s.items[k] = static_cast<std::uint32_t>(i);
    s.item_box[k] = s.box[i];
    s.item_body[k] = s.cand_body[i];
  }
  for (std::size_t c = total_cells; c > 0; --c) s.cell_start[c] = s.cell_start[c - 1];
  s.cell_start[0] = 0;

  // 4. Queries, per block of candidates, into per-block pair lists.
  tbb::parallel_for(std::size_t{0}, blocks, [&](std::size_t blk) {
    std::vector<SearchScratch::IdxPair>& pairs = s.block_pairs[blk];
    pairs.clear();
    std::size_t tests = 0;
    const std::size_t end = std::min(n, (blk + 1) * kBlock);
    for (std::size_t i = blk * kBlock; i < end; ++i) {
      if (s.level[i] == kSkip) continue;
      const Aabb bi = s.box[i];
      const std::int32_t body_i = s.cand_body[i];
      const std::size_t own = level_grid[s.level[i]];
      const auto ii = static_cast<std::uint32_t>(i);
      for (std::size_t gi = 0; gi <= own; ++gi) {
        const SearchScratch::Group& g = s.grid[gi];
        const double lx = std::floor((bi.x0 - g.x0) * g.inv_h) - 1.0;
        const double hx = std::floor((bi.x1 - g.x0) * g.inv_h);
        const double ly = std::floor((bi.y0 - g.y0) * g.inv_h) - 1.0;
        const double hy = std::floor((bi.y1 - g.y0) * g.inv_h);
        if (hx < 0.0 || hy < 0.0 || lx > static_cast<double>(g.nx - 1) ||
            ly > static_cast<double>(g.ny - 1))
          continue;  // the box misses this grid
        const std::int64_t cx0 = clamp_cell(lx, g.nx), cx1 = clamp_cell(hx, g.nx);
        const std::int64_t cy0 = clamp_cell(ly, g.ny), cy1 = clamp_cell(hy, g.ny);
        const bool same_grid = gi == own;
        for (std::int64_t cy = cy0; cy <= cy1; ++cy) {
          // A row of cells is contiguous in the counting sort: one range of items.
          const std::size_t row = g.cell_offset + static_cast<std::size_t>(cy * g.nx);
          const std::uint32_t k0 = s.cell_start[row + static_cast<std::size_t>(cx0)];
          const std::uint32_t k1 = s.cell_start[row + static_cast<std::size_t>(cx1) + 1];
          tests += k1 - k0;
          for (std::uint32_t k = k0; k < k1; ++k) {
            const std::uint32_t j = s.items[k];
            if (same_grid && j <= ii) continue;
            if (s.item_body[k] == body_i || !boxes_overlap(bi, s.item_box[k])) continue;
            pairs.push_back(j < ii ? SearchScratch::IdxPair{j, ii} : SearchScratch::IdxPair{ii, j});
          }
        }
      }
    }
    s.block_tests[blk] = tests;
  });

  // 5. Order: counting sort on the first element, then each bucket by the second.
  s.pair_start.assign(n + 1, 0);
  std::size_t total = 0;
  for (std::size_t blk = 0; blk < blocks; ++blk) {
    s.box_tests += s.block_tests[blk];
    total += s.block_pairs[blk].size();
    for (const auto& p : s.block_pairs[blk]) ++s.pair_start[p.a + 1];
  }
  for (std::size_t i = 0; i < n; ++i) s.pair_start[i + 1] += s.pair_start[i];
  out.resize(total);
  for (std::size_t blk = 0; blk < blocks; ++blk)
    for (const auto& p : s.block_pairs[blk])
      out[s.pair_start[p.a]++] = {in.candidates[p.a], in.candidates[p.b]};
  for (std::size_t i = n; i > 0; --i) s.pair_start[i] = s.pair_start[i - 1];
  s.pair_start[0] = 0;
  tbb::parallel_for(std::size_t{0}, blocks, [&](std::size_t blk) {
    const std::size_t end = std::min(n, (blk + 1) * kBlock);
    for (std::size_t i = blk * kBlock; i < end; ++i) {
      const auto first = out.begin() + static_cast<std::ptrdiff_t>(s.pair_start[i]);
      const auto last = out.begin() + static_cast<std::ptrdiff_t>(s.pair_start[i + 1]);
      if (last - first > 1)
        std::sort(first, last, [](const CandidatePair& p, const CandidatePair& q) { return p.b < q.b; });
    }
  });
}

void find_pairs_brute_force(const SearchInput& in, std::vector<CandidatePair>& out) {
  out.clear();
  const std::size_t n = in.candidates.size();
  std::vector<Aabb> box(n);
  std::vector<char> ok(n);
  for (std::size_t i = 0; i < n; ++i) {
    box[i] = grown_box(in, in.candidates[i]);
    ok[i] = box_is_finite(box[i]);
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!ok[i]) continue;
    const std::int32_t a = in.candidates[i];
    for (std::size_t j = i + 1; j < n; ++j) {
      const std::int32_t b = in.candidates[j];
      if (ok[j] && in.body[a] != in.body[b] && boxes_overlap(box[i], box[j]))
        out.push_back({std::min(a, b), std::max(a, b)});
    }
  }
  std::sort(out.begin(), out.end(), [](const CandidatePair& p, const CandidatePair& q) {
    return p.a != q.a ? p.a < q.a : p.b < q.b;
  });
}

double max_displacement_since(std::span<const double> x, std::span<const double> y,
                              std::span<const double> x_ref, std::span<const double> y_ref) {
  assert(x.size() == y.size() && x.size() == x_ref.size() && x.size() == y_ref.size());
  const std::size_t n = std::min(std::min(x.size(), y.size()), std::min(x_ref.size(), y_ref.size()));
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // max is exact, associative and commutative: any partition gives the same result.
  const double d2 = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, n, kBlock), 0.0,
      [&](const tbb::blocked_range<std::size_t>& r, double m) {
        for (std::size_t i = r.begin(); i < r.end(); ++i) {
          const double dx = x[i] - x_ref[i], dy = y[i] - y_ref[i];
          const double d = dx * dx + dy * dy;
          if (!(d <= m)) m = std::isnan(d) ? kInf : d;  // NaN -> infinity
        }
        return m;
      },
      [](double a, double b) { return std::fmax(a, b); });
  return std::sqrt(d2);
}

}  // namespace gouge
