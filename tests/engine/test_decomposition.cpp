// SPDX-License-Identifier: GPL-3.0-or-later
// Strips for the distributed engine (engine/parallel/decomposition.hpp): the owned nodes
// partition the world; a rank holds every element and candidate pair that touches one of its
// nodes, with all their nodes (owned or ghost), so that it forms each owned node's force from
// the same slots in the same order as one process (docs/mpi.md); the strips balance the work.
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <numeric>
#include <vector>

#include "engine/parallel/decomposition.hpp"
#include "tests/support.hpp"

using namespace gouge;

TEST_SUITE("engine") {
  TEST_CASE("strips along x hold every element and pair that touches their nodes") {
    // The demo's fault after 2,000 steps (its candidate pairs found, a few hundred touching).
    auto sim = test::load_sim("demo.toml");
    for (int n = 0; n < 2000; ++n) sim->step();
    const World& w = sim->world();
    REQUIRE(w.pairs.size() > 1000);
    const double pair_weight = 6.0;
    for (int ranks = 1; ranks <= 4; ++ranks) {
      CAPTURE(ranks);
      const parallel::Strips strips = parallel::balanced_strips(w, ranks, pair_weight);
      REQUIRE(strips.ranks() == ranks);
      CHECK(std::is_sorted(strips.cuts.begin(), strips.cuts.end()));
      std::vector<int> owners(w.nodes.size(), 0);
      const auto& fc = w.nodes.channel(ForceChannel::Contact);
      long missing_elements = 0, missing_pairs = 0, missing_nodes = 0, force_mismatch = 0;
      for (int r = 0; r < ranks; ++r) {
        const parallel::RankSets s = parallel::rank_sets(w, strips, r);
        std::vector<char> own(w.nodes.size(), 0), held(w.nodes.size(), 0), pair_in(w.pairs.size(), 0);
        for (auto i : s.owned) {
          ++owners[static_cast<std::size_t>(i)];
          own[static_cast<std::size_t>(i)] = held[static_cast<std::size_t>(i)] = 1;
        }
        for (auto i : s.ghosts) {
          CHECK(!own[static_cast<std::size_t>(i)]);
          held[static_cast<std::size_t>(i)] = 1;
        }
        CHECK(std::is_sorted(s.pairs.begin(), s.pairs.end()));  // a subsequence of the global order
        std::vector<char> el_in(w.elements.size(), 0);
        for (auto e : s.elements) el_in[static_cast<std::size_t>(e)] = 1;
        for (auto p : s.pairs) pair_in[static_cast<std::size_t>(p)] = 1;
        auto nodes_of = [&](std::size_t e) {
          return std::array<std::int32_t, 3>{w.elements.node[0][e], w.elements.node[1][e], w.elements.node[2][e]};
        };
        for (std::size_t e = 0; e < w.elements.size(); ++e) {
          bool touches = false;
          for (auto i : nodes_of(e)) touches = touches || own[static_cast<std::size_t>(i)];
          if (touches != static_cast<bool>(el_in[e])) ++missing_elements;
          if (el_in[e])
            for (auto i : nodes_of(e)) missing_nodes += held[static_cast<std::size_t>(i)] ? 0 : 1;
        }
        for (std::size_t p = 0; p < w.pairs.size(); ++p) {
          bool touches = false;
          for (auto e : {w.pairs.a[p], w.pairs.b[p]})
            for (auto i : nodes_of(static_cast<std::size_t>(e))) touches = touches || own[static_cast<std::size_t>(i)];
          if (touches != static_cast<bool>(pair_in[p])) ++missing_pairs;
          if (pair_in[p])
            for (auto e : {w.pairs.a[p], w.pairs.b[p]})
              for (auto i : nodes_of(static_cast<std::size_t>(e))) missing_nodes += held[static_cast<std::size_t>(i)] ? 0 : 1;
        }
        // Each owned node's contact force formed from this rank's own list of pairs (in its
        // order, slots k = 0..5 of each), as the rank would: the one-process force, bit for bit.
        std::vector<double> fx(w.nodes.size(), 0.0), fy(w.nodes.size(), 0.0);
        for (auto p : s.pairs)
          for (int k = 0; k < 6; ++k) {
            const auto e = static_cast<std::size_t>(k < 3 ? w.pairs.a[static_cast<std::size_t>(p)] : w.pairs.b[static_cast<std::size_t>(p)]);
            const auto n = static_cast<std::size_t>(w.elements.node[static_cast<std::size_t>(k % 3)][e]);
            if (!own[n]) continue;
            const auto slot = 6 * static_cast<std::size_t>(p) + static_cast<std::size_t>(k);
            fx[n] += w.pairs.slot_fx[slot];
            fy[n] += w.pairs.slot_fy[slot];
          }
        for (auto i : s.owned) {
          const auto n = static_cast<std::size_t>(i);
          if (std::bit_cast<std::uint64_t>(fx[n]) != std::bit_cast<std::uint64_t>(fc.x[n]) ||
              std::bit_cast<std::uint64_t>(fy[n]) != std::bit_cast<std::uint64_t>(fc.y[n]))
            ++force_mismatch;
        }
      }
      CHECK(std::all_of(owners.begin(), owners.end(), [](int k) { return k == 1; }));
      CHECK(missing_elements == 0);
      CHECK(missing_pairs == 0);
      CHECK(missing_nodes == 0);
      CHECK(force_mismatch == 0);
      const std::vector<double> work = parallel::strip_work(w, strips, pair_weight);
      const double mean = std::accumulate(work.begin(), work.end(), 0.0) / ranks;
      const double worst = *std::max_element(work.begin(), work.end());
      MESSAGE(ranks << " ranks: work per rank max / mean " << worst / mean);
      CHECK(worst / mean < 1.10);  // measured 1.00-1.06
    }
  }
}
