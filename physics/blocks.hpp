// SPDX-License-Identifier: GPL-3.0-or-later
// The fixed block size of parallel loops over nodes and elements.
#pragma once
#include <cstddef>

namespace gouge {

// Block size for parallel loops over nodes and elements: fixed, so per-block partial sums
// (reduced in block order) never depend on the number of threads.
inline constexpr std::size_t kBlock = 4096;

}  // namespace gouge
