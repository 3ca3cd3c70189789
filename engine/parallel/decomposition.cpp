// SPDX-License-Identifier: GPL-3.0-or-later
#include "engine/parallel/decomposition.hpp"

#include <algorithm>
#include <numeric>
#include <utility>

namespace gouge::parallel {

namespace {

double centroid_x(const World& w, std::size_t e) {
  const auto& x = w.nodes.position.x;
  const auto& n = w.elements.node;
  return (x[static_cast<std::size_t>(n[0][e])] + x[static_cast<std::size_t>(n[1][e])] +
          x[static_cast<std::size_t>(n[2][e])]) / 3.0;
}

// Calls fn(node) for the three nodes of element e.
template <class Fn>
void for_nodes(const World& w, std::size_t e, Fn&& fn) {
  for (int k = 0; k < 3; ++k) fn(w.elements.node[static_cast<std::size_t>(k)][e]);
}

}  // namespace

int Strips::owner(double x) const {
  return static_cast<int>(std::upper_bound(cuts.begin(), cuts.end(), x) - cuts.begin());
}

Strips balanced_strips(const World& w, int ranks, double pair_weight) {
  Strips s;
  if (ranks <= 1) return s;
  std::vector<std::pair<double, double>> items;  // (x, weight)
  items.reserve(w.elements.size() + w.pairs.size());
  for (std::size_t e = 0; e < w.elements.size(); ++e) items.emplace_back(centroid_x(w, e), 1.0);
  for (std::size_t p = 0; p < w.pairs.size(); ++p)
    items.emplace_back(0.5 * (centroid_x(w, static_cast<std::size_t>(w.pairs.a[p])) +
                              centroid_x(w, static_cast<std::size_t>(w.pairs.b[p]))),
                       pair_weight);
  std::sort(items.begin(), items.end());
  const double total = std::accumulate(items.begin(), items.end(), 0.0,
                                       [](double a, const auto& it) { return a + it.second; });
  double run = 0.0;
  std::size_t i = 0;
  for (int r = 1; r < ranks; ++r) {
    const double target = total * r / ranks;
    while (i < items.size() && run + items[i].second <= target) run += items[i++].second;
    // cut between item i-1 and item i (or at the last item's x when the items run out)
    const double left = i > 0 ? items[i - 1].first : items.empty() ? 0.0 : items.front().first;
    const double right = i < items.size() ? items[i].first : left;
    s.cuts.push_back(0.5 * (left + right));
  }
  return s;
}

RankSets rank_sets(const World& w, const Strips& strips, int rank) {
  RankSets out;
  const auto& x = w.nodes.position.x;
  std::vector<char> mine(w.nodes.size(), 0), need(w.nodes.size(), 0);
  for (std::size_t i = 0; i < w.nodes.size(); ++i)
    if (strips.owner(x[i]) == rank) {
      mine[i] = 1;
      out.owned.push_back(static_cast<std::int32_t>(i));
    }
  auto touches = [&](std::size_t e) {
    bool any = false;
    for_nodes(w, e, [&](std::int32_t n) { any = any || mine[static_cast<std::size_t>(n)]; });
    return any;
  };
  auto mark = [&](std::size_t e) {
    for_nodes(w, e, [&](std::int32_t n) { need[static_cast<std::size_t>(n)] = 1; });
  };
  for (std::size_t e = 0; e < w.elements.size(); ++e)
    if (touches(e)) {
      out.elements.push_back(static_cast<std::int32_t>(e));
      mark(e);
    }
  for (std::size_t p = 0; p < w.pairs.size(); ++p) {
    const auto a = static_cast<std::size_t>(w.pairs.a[p]), b = static_cast<std::size_t>(w.pairs.b[p]);
    if (touches(a) || touches(b)) {
      out.pairs.push_back(static_cast<std::int32_t>(p));
      mark(a);
      mark(b);
    }
  }
  for (std::size_t i = 0; i < w.nodes.size(); ++i)
    if (need[i] && !mine[i]) out.ghosts.push_back(static_cast<std::int32_t>(i));
  return out;
}

std::vector<double> strip_work(const World& w, const Strips& strips, double pair_weight) {
  std::vector<double> work(static_cast<std::size_t>(strips.ranks()), 0.0);
  for (int r = 0; r < strips.ranks(); ++r) {
    const RankSets s = rank_sets(w, strips, r);
    work[static_cast<std::size_t>(r)] =
        static_cast<double>(s.elements.size()) + pair_weight * static_cast<double>(s.pairs.size());
  }
  return work;
}

}  // namespace gouge::parallel
