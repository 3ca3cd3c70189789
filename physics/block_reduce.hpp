// SPDX-License-Identifier: GPL-3.0-or-later
// Deterministic parallel sums: every term goes into an exact accumulator (physics/exact_sum.hpp),
// one set per block or chunk, merged by integer addition and rounded once. The result is the
// correctly rounded sum of the terms, so it is bitwise the same for any number of threads, any
// block size and any split of the items between processes (the distributed engine's ranks).
#pragma once
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <vector>

#include "physics/blocks.hpp"
#include "physics/exact_sum.hpp"

namespace gouge {

template <std::size_t K>
using ExactSums = std::array<ExactSum, K>;

template <std::size_t K>
std::array<double, K> values_of(const ExactSums<K>& s) {
  std::array<double, K> v{};
  for (std::size_t k = 0; k < K; ++k) v[k] = s[k].value();
  return v;
}

// fn(begin, end, acc) adds the terms of items [begin, end) to acc (an ExactSums<K>&); the
// accumulated sums of all items are returned (merge more terms, or take values_of()).
template <std::size_t K, class Fn>
ExactSums<K> block_sum(std::size_t n, Fn&& fn) {
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  std::vector<ExactSums<K>> partial(blocks);
  tbb::parallel_for(std::size_t{0}, blocks, [&](std::size_t b) {
    fn(b * kBlock, std::min(n, (b + 1) * kBlock), partial[b]);
  });
  ExactSums<K> total{};
  for (const auto& p : partial)
    for (std::size_t k = 0; k < K; ++k) total[k].add(p[k]);
  return total;
}

// The same over fixed chunks (see chunks.hpp): fn(begin, end, acc) per chunk.
template <std::size_t K, class Chunks, class Fn>
ExactSums<K> chunk_sum(const Chunks& chunks, Fn&& fn) {
  std::vector<ExactSums<K>> partial(chunks.size());
  tbb::parallel_for(std::size_t{0}, chunks.size(), [&](std::size_t c) {
    fn(static_cast<std::size_t>(chunks[c].begin), static_cast<std::size_t>(chunks[c].end), partial[c]);
  });
  ExactSums<K> total{};
  for (const auto& p : partial)
    for (std::size_t k = 0; k < K; ++k) total[k].add(p[k]);
  return total;
}

}  // namespace gouge
