// SPDX-License-Identifier: GPL-3.0-or-later
// Renumbering of a .msh file's node and element tags (msh_tags.hpp).
#include "engine/mesh/msh_tags.hpp"

#include <algorithm>
#include <climits>
#include <cstring>
#include <iterator>

#include "engine/errors.hpp"

namespace gouge::detail {

void TagPatches::add(std::size_t pos, std::size_t len, int width, Use use, std::uint64_t value) {
  if (use == Use::Element) element_ = value;
  patches_.push_back({pos, value, use == Use::NodeRef ? element_ : 0,
                      static_cast<std::uint32_t>(len), static_cast<std::uint8_t>(width), use});
}

FileTags TagPatches::resolve(const std::string& origin) {
  FileTags out;
  for (const Patch& p : patches_) {
    if (p.use == Use::Node) out.node.push_back(p.value);
    if (p.use == Use::Element) out.element.push_back(p.value);
  }
  const auto sort_unique = [&](std::vector<std::uint64_t>& v, const char* what) {
    std::sort(v.begin(), v.end());
    const auto dup = std::adjacent_find(v.begin(), v.end());
    if (dup != v.end())
      throw InputError(origin + ": " + what + " tag " + std::to_string(*dup) + " is defined twice");
    if (v.size() > static_cast<std::size_t>(INT_MAX))
      throw InputError(origin + ": more than 2^31 - 1 " + what + "s");
  };
  sort_unique(out.node, "node");
  sort_unique(out.element, "element");
  const auto rank = [](const std::vector<std::uint64_t>& v, std::uint64_t t) {
    const auto it = std::lower_bound(v.begin(), v.end(), t);
    return it != v.end() && *it == t ? static_cast<std::uint64_t>(it - v.begin()) + 1 : 0;
  };
  for (Patch& p : patches_) {
    switch (p.use) {
      case Use::Node:
        p.value = rank(out.node, p.value);
        break;
      case Use::Element:
        p.value = rank(out.element, p.value);
        break;
      case Use::NodeRef: {
        const std::uint64_t r = rank(out.node, p.value);
        if (r == 0)
          throw InputError(origin + ": element " + std::to_string(p.owner) + " uses node " +
                           std::to_string(p.value) + ", which no $Nodes section defines (at byte " +
                           std::to_string(p.pos) + ")");
        p.value = r;
        break;
      }
      case Use::NodeMin:
        p.value = out.node.empty() ? 0 : 1;
        break;
      case Use::NodeMax:
        p.value = out.node.size();
        break;
      case Use::ElementMin:
        p.value = out.element.empty() ? 0 : 1;
        break;
      case Use::ElementMax:
        p.value = out.element.size();
        break;
    }
  }
  next_ = 0;
  return out;
}

void TagPatches::apply(const std::string& s, std::size_t a, std::size_t b, bool swap,
                       std::string& out) {
  while (next_ < patches_.size() && patches_[next_].pos < a) ++next_;
  std::size_t cur = a;
  for (; next_ < patches_.size() && patches_[next_].pos < b; ++next_) {
    const Patch& p = patches_[next_];
    out.append(s, cur, p.pos - cur);
    if (p.width == 0) {
      out += std::to_string(p.value);
      cur = p.pos + p.len;
    } else {
      unsigned char bytes[8];
      const std::size_t width = p.width == 8 ? 8 : 4;
      if (width == 8) {
        std::memcpy(bytes, &p.value, 8);
      } else {
        const auto v = static_cast<std::int32_t>(p.value);
        std::memcpy(bytes, &v, 4);
      }
      if (swap) std::reverse(bytes, bytes + width);
      out.append(reinterpret_cast<const char*>(bytes), width);
      cur = p.pos + width;
    }
  }
  out.append(s, cur, b - cur);
}

}  // namespace gouge::detail
