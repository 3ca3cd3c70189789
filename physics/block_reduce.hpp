// SPDX-License-Identifier: GPL-3.0-or-later
// Deterministic parallel sums: fixed blocks of kBlock items, partial sums added in block order,
// so the result is bitwise the same for any number of threads.
#pragma once
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <vector>

#include "physics/blocks.hpp"

namespace gouge {

// fn(begin, end) returns the partial sums (std::array<double, K>) of items [begin, end).
template <std::size_t K, class Fn>
std::array<double, K> block_sum(std::size_t n, Fn&& fn) {
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  std::vector<std::array<double, K>> partial(blocks);
  tbb::parallel_for(std::size_t{0}, blocks, [&](std::size_t b) {
    partial[b] = fn(b * kBlock, std::min(n, (b + 1) * kBlock));
  });
  std::array<double, K> total{};
  for (const auto& p : partial)
    for (std::size_t k = 0; k < K; ++k) total[k] += p[k];
  return total;
}

// The same over fixed chunks (see chunks.hpp): fn(begin, end) per chunk, partial sums added in
// chunk order. Over one range chunked by kBlock it equals block_sum bitwise.
template <std::size_t K, class Chunks, class Fn>
std::array<double, K> chunk_sum(const Chunks& chunks, Fn&& fn) {
  std::vector<std::array<double, K>> partial(chunks.size());
  tbb::parallel_for(std::size_t{0}, chunks.size(), [&](std::size_t c) {
    partial[c] = fn(static_cast<std::size_t>(chunks[c].begin), static_cast<std::size_t>(chunks[c].end));
  });
  std::array<double, K> total{};
  for (const auto& p : partial)
    for (std::size_t k = 0; k < K; ++k) total[k] += p[k];
  return total;
}

}  // namespace gouge
