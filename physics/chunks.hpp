// SPDX-License-Identifier: GPL-3.0-or-later
// Fixed chunks over index ranges: the work units of parallel loops over the nodes or elements
// of some bodies only (deformable ones, say). Fixed, so results never depend on thread count.
#pragma once
#include <algorithm>
#include <cstdint>
#include <vector>

#include "components/stores.hpp"

namespace gouge {

// Chunks of at most `size` items covering `ranges`, in order.
inline std::vector<IndexRange> chunk_ranges(const std::vector<IndexRange>& ranges, std::size_t size) {
  const auto n = static_cast<std::int32_t>(size);
  std::vector<IndexRange> out;
  for (const auto& r : ranges)
    for (auto b = r.begin; b < r.end; b += n) out.push_back({b, std::min(r.end, b + n)});
  return out;
}

}  // namespace gouge
