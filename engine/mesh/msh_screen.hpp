// SPDX-License-Identifier: GPL-3.0-or-later
// Screening of .msh files before Gmsh reads them (internal to the meshing sources).
#pragma once
#include <string>

#include "engine/mesh/msh_tags.hpp"

namespace gouge::detail {

// Walks a .msh file's $PhysicalNames, $Entities, $Nodes and $Elements the way Gmsh 4.8's
// readers do and rejects what those readers mishandle. Found by experiment (valgrind, fuzzing):
// Gmsh 4.8 allocates and zero-fills arrays of the declared sizes before reading (a count of
// 1e9 costs 16 GB); writes past its arrays when the blocks hold more nodes or elements than the
// section header declares; reads out of bounds, or crashes, for element node tags that are
// negative or above 2^31 - 1 (it looks nodes up by int) and for a physical name of dimension
// above 3; and, reading with fscanf, splits a malformed token such as "1.5-3" in two, which
// shifts everything after it (and has crashed it). So: every count must fit the file (ASCII: at
// most its size in bytes; binary: the bytes left), blocks must add up to the declared totals,
// every number must be a whole, valid token, dimensions in 0..3, and every section must be
// closed. Tags may be any size_t (MSH 4; 1 and up) or any non-negative integer (MSH 2 ASCII;
// 0..2^31-1 in MSH 2 binary, whose tags are int32), sparse, but unique; every node an element
// uses must be defined. Gmsh gets them renumbered 1..n in increasing order (msh_tags.hpp).
// Returns the text of the sections Gmsh is given: $MeshFormat, $PhysicalNames, $Entities,
// $Nodes, $Elements (and MSH 2's $ParametricNodes), and the file's tags.
// `bytes` is the whole file. Throws InputError starting with `origin`. Needs a Gmsh session
// (ensure_gmsh): element types are looked up in Gmsh.
struct ScreenedMsh {
  std::string text;
  FileTags tags;
};
ScreenedMsh screen_msh(const std::string& bytes, const std::string& origin);

}  // namespace gouge::detail
