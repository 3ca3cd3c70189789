// SPDX-License-Identifier: GPL-3.0-or-later
// Internal to the Gmsh meshing sources: the Gmsh session, error translation and shared helpers.
// Not for other callers (they use engine/mesh/mesh.hpp). Not thread-safe, like Gmsh itself.
#pragma once
#include <gmsh.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <exception>
#include <initializer_list>
#include <new>
#include <optional>
#include <string>
#include <utility>

#include "engine/errors.hpp"
#include "engine/mesh/mesh.hpp"
#include "engine/mesh/msh_tags.hpp"

namespace gouge::detail {

// ---------------------------------------------------------------------------------------------
// Gmsh session and error translation (gmsh_session.cpp)

// Sets a Gmsh option; throws std::runtime_error naming it if Gmsh refuses.
void set_option(const char* name, double value);

// Initialises Gmsh for one meshing call (FinalizeOnExit ends it). Not thread-safe, like Gmsh
// itself. Gmsh is started afresh for every mesh because it keeps state across models that
// gmsh::clear() does not reset: the same disc meshed after another model came out with node
// coordinates one ulp apart, so results depended on what the process had meshed before.
// gmsh::initialize raises the stack limit to unlimited and sets the C locale from the
// environment; both are put back so that the rest of the process does not change with it.
// Options: quiet unless GOUGE_GMSH_VERBOSE is set (and not "0"); errors thrown as exceptions
// (General.AbortOnError = 2, never exit()); one thread and a fixed random seed so that the
// same input gives the same mesh; no user configuration files.
void ensure_gmsh();

// Holds LC_NUMERIC at "C" (Gmsh's readers use fscanf) and puts the caller's back afterwards.
class NumericLocaleC {
 public:
  NumericLocaleC();
  ~NumericLocaleC();
  NumericLocaleC(const NumericLocaleC&) = delete;
  NumericLocaleC& operator=(const NumericLocaleC&) = delete;

 private:
  std::string saved_;
};

// Finalises Gmsh when leaving a call, so that no mesh and no Gmsh state outlives it.
class FinalizeOnExit {
 public:
  FinalizeOnExit() = default;
  ~FinalizeOnExit();
  FinalizeOnExit(const FinalizeOnExit&) = delete;
  FinalizeOnExit& operator=(const FinalizeOnExit&) = delete;
};

// s with every occurrence of `from` replaced by `to` (s itself if `from` is empty).
std::string replace_all(std::string s, const std::string& from, const std::string& to);

// Runs f and turns whatever Gmsh throws (Gmsh 4.8 throws std::string from Msg::Error, and lets
// std::bad_alloc through) into InputError(context + ": " + message). Occurrences of `hide` in
// Gmsh's message are shown as `show`.
template <class F>
void gmsh_call(const std::string& context, F&& f, const std::string& hide = {},
               const std::string& show = {}) {
  auto fail = [&](std::string msg) {
    if (msg.empty()) gmsh::logger::getLastError(msg);
    if (msg.empty()) msg = "unknown error";
    throw InputError(context + ": Gmsh: " + replace_all(std::move(msg), hide, show));
  };
  try {
    f();
  } catch (const InputError&) {
    throw;
  } catch (const std::string& s) {
    fail(s);
  } catch (const char* s) {
    fail(s != nullptr ? s : "");
  } catch (const std::bad_alloc&) {
    fail("out of memory");
  } catch (const std::exception& e) {
    fail(e.what());
  } catch (...) {
    fail("");
  }
}

// ---------------------------------------------------------------------------------------------
// Mesh helpers: geometry (inline) and Gmsh's model to MeshData (mesh_extract.cpp)

// Triangles with area at or below this times (bounding box size)^2 count as degenerate.
inline constexpr double kDegenerateArea = 1e-12;

// Twice the signed area of triangle (a, b, c) of m: positive if counter-clockwise.
inline double signed_area2(const MeshData& m, std::int32_t a, std::int32_t b, std::int32_t c) {
  return (m.x[b] - m.x[a]) * (m.y[c] - m.y[a]) - (m.x[c] - m.x[a]) * (m.y[b] - m.y[a]);
}

// The larger side of m's bounding box (0 for a mesh without nodes).
inline double bbox_size(const MeshData& m) {
  if (m.x.empty()) return 0;
  const auto [x0, x1] = std::minmax_element(m.x.begin(), m.x.end());
  const auto [y0, y1] = std::minmax_element(m.y.begin(), m.y.end());
  return std::max(*x1 - *x0, *y1 - *y0);
}

// Reads the current Gmsh model's 3-node triangles, nodes and physical groups.
// Nodes not used by a triangle are dropped, the rest numbered in increasing Gmsh node tag.
// Throws InputError starting with `origin`: no triangles, a non-finite coordinate, a (near)
// degenerate triangle, two overlapping triangles, or anything else validate_mesh refuses.
// Messages name nodes and elements by the file's tags (`tags`, from the .msh screen).
MeshData extract_model(const std::string& origin, const FileTags& tags = {});

// The first two triangles of m (indices i < j, in (i, j) order) whose intersection has an area
// above kOverlapAreaFraction (physics/initial_overlap.hpp) of the smaller one's: duplicated,
// partly overlapping or nested triangles; triangles that only share an edge or a node, or touch,
// overlap by zero area. Broad phase: the contact search's grid over the triangles' boxes, so
// the cost grows linearly with the number of triangles. nullopt if none overlap.
std::optional<std::array<std::size_t, 2>> overlapping_triangles(const MeshData& m);

// read_msh on the file's bytes (path: the file's name, shown in Gmsh's messages). With
// keep_session the Gmsh session stays open for the next call (the fuzz target: starting Gmsh
// costs more than reading a small file; the model is cleared before each read).
MeshData read_msh_bytes(const std::string& bytes, const std::string& origin,
                        const std::string& path, bool keep_session = false);

// Meshes the current model's surfaces in 2D with target size `size` and reads the result.
MeshData generate_and_extract(const std::string& origin, double size);

// ---------------------------------------------------------------------------------------------
// Built-in shapes (shapes.cpp)

// The origin of a shape's error messages: "shape(name=value, ...)", values to 17 digits.
std::string shape_origin(const char* shape,
                         std::initializer_list<std::pair<const char*, double>> args);

// Throws InputError starting with `origin` unless element_size is positive and finite and an
// area `area` meshed at that size gives at most about 2e7 triangles.
void check_shape_size(const std::string& origin, double area, double element_size);

}  // namespace gouge::detail
