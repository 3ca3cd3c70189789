// SPDX-License-Identifier: GPL-3.0-or-later
// The node and element tags of a .msh file, renumbered 1..n for Gmsh (internal to the meshing
// sources). MSH 4 tags are size_t and may be large and sparse (a mesh cut out of a bigger one,
// tags from another program); Gmsh 4.8 looks nodes up by int and sizes some of its caches by the
// largest tag, so the screen (msh_screen.hpp) hands it the file with every tag replaced by its
// rank (1 for the smallest, in increasing order, so node order and element order are kept) and
// keeps the file's tags to name nodes and elements in messages. Memory is proportional to the
// number of tags in the file, never to the largest tag.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace gouge::detail {

// The file's own tags of what Gmsh sees as tags 1..n: Gmsh tag k is the file's tag [k - 1].
// Empty for meshes Gmsh made itself (built-in shapes), whose tags are Gmsh's.
struct FileTags {
  std::vector<std::uint64_t> node, element;  // increasing
  std::uint64_t node_tag(std::uint64_t gmsh_tag) const { return lookup(node, gmsh_tag); }
  std::uint64_t element_tag(std::uint64_t gmsh_tag) const { return lookup(element, gmsh_tag); }

 private:
  static std::uint64_t lookup(const std::vector<std::uint64_t>& v, std::uint64_t t) {
    return t >= 1 && t <= v.size() ? v[t - 1] : t;
  }
};

// The places in a .msh file where a tag is written, collected by the screen in file order,
// then renumbered (resolve) and written out with the new tags (apply).
class TagPatches {
 public:
  enum class Use : std::uint8_t {
    Node,
    Element,
    NodeRef,
    NodeMin,
    NodeMax,
    ElementMin,
    ElementMax
  };

  // A tag at byte `pos`: an ASCII token of `len` characters (width 0) or a binary integer of
  // `width` bytes (4 or 8, in the file's byte order). A NodeRef belongs to the last Element.
  void add(std::size_t pos, std::size_t len, int width, Use use, std::uint64_t value);

  // Sorts the defined tags and gives every patch its new value. Throws InputError starting
  // with `origin`: a node or element tag defined twice, an element that uses a node tag that no
  // $Nodes section defines, more than 2^31 - 1 nodes or elements.
  FileTags resolve(const std::string& origin);

  // Appends bytes [a, b) of s to out with the tags inside replaced (after resolve).
  void apply(const std::string& s, std::size_t a, std::size_t b, bool swap, std::string& out);

 private:
  struct Patch {
    std::size_t pos;
    std::uint64_t value;  // the file's tag; after resolve, the new one
    std::uint64_t owner;  // NodeRef: the tag of its element
    std::uint32_t len;
    std::uint8_t width;
    Use use;
  };
  std::vector<Patch> patches_;
  std::uint64_t element_ = 0;
  std::size_t next_ = 0;  // apply's position in patches_
};

}  // namespace gouge::detail
