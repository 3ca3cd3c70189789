// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target for the .msh reader: any bytes (ASCII or binary, MSH 2.2 or 4.1) either give
// a mesh that validate_mesh accepts or throw InputError; anything else (a crash, a sanitizer
// report, another exception, a hang, unbounded memory) is a bug. The bytes go through the whole
// reader: the screen (msh_screen.cpp), the tag renumbering, Gmsh's own reader on the private
// copy, extraction and the mesh checks. One Gmsh session serves all inputs (read_msh starts
// and ends one per file, but starting Gmsh costs about twenty times more than reading a small
// file); its model is cleared before each read. Build and run: tools/fuzz/README.md.
#include <cstddef>
#include <cstdint>
#include <string>

#include "engine/errors.hpp"
#include "engine/mesh/gmsh_detail.hpp"
#include "engine/mesh/mesh.hpp"

// Gmsh 4.8's readers leak a few objects when they reject a file; leaks inside libgmsh are not
// ours (the same suppression as tests/mesh/test_mesh.cpp's).
extern "C" const char* __lsan_default_suppressions() { return "leak:libgmsh.so\n"; }
// Gmsh 4.8 frees with delete what it allocated with new[] (ClosureGen::getFaceClosurePrism, met
// when the screen looks up a prism element type): harmless for its int arrays, and not ours.
extern "C" const char* __asan_default_options() { return "alloc_dealloc_mismatch=0"; }

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    const gouge::MeshData m = gouge::detail::read_msh_bytes(bytes, "mesh file '<fuzz>'", "<fuzz>",
                                                            /*keep_session=*/true);
    gouge::validate_mesh(m, "<fuzz>");  // what read_msh returns must pass the checks
  } catch (const gouge::InputError&) {
  }
  return 0;
}
