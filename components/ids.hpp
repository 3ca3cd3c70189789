// SPDX-License-Identifier: GPL-3.0-or-later
// Strong index types: a node index cannot be passed where an element index is expected.
#pragma once
#include <cstdint>
#include <compare>
#include <functional>

namespace gouge {

template <class Tag>
struct Id {
  std::int32_t value = -1;
  constexpr Id() = default;
  constexpr explicit Id(std::int32_t v) : value(v) {}
  constexpr explicit Id(std::size_t v) : value(static_cast<std::int32_t>(v)) {}
  constexpr std::size_t index() const { return static_cast<std::size_t>(value); }
  constexpr bool valid() const { return value >= 0; }
  constexpr auto operator<=>(const Id&) const = default;
};

struct NodeTag {};
struct ElementTag {};
struct BodyTag {};
struct MaterialTag {};

using NodeId = Id<NodeTag>;
using ElementId = Id<ElementTag>;
using BodyId = Id<BodyTag>;
using MaterialId = Id<MaterialTag>;

// The step counter: 3e8 steps overflow nothing in 64 bits.
using Step = std::int64_t;

}  // namespace gouge
