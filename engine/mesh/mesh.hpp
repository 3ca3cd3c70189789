// SPDX-License-Identifier: GPL-3.0-or-later
// Triangle meshes from Gmsh's C++ API: built-in shapes and .msh files, read into plain arrays.
// Gmsh is not thread-safe: call the mesh_* functions and read_msh from one thread only.
// The fault model's toothed plates: engine/fault/toothed_plate.hpp.
#pragma once
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace gouge {

struct MeshData {
  std::vector<double> x, y;                        // node coordinates, m
  std::vector<std::array<std::int32_t, 3>> tri;    // node indices, counter-clockwise
  // Named boundary edge sets (a, b oriented so the body lies to the left, i.e. counter-clockwise
  // around the body) and node sets. Built-in shapes name theirs (see below); .msh files give
  // their physical groups of dimension 1 (edges and their nodes) and 0 and 2 (nodes) by name.
  // Every mesh also has the edge and node set "boundary" (all edges used by exactly one
  // triangle, sorted by (a, b), and their nodes).
  std::map<std::string, std::vector<std::array<std::int32_t, 2>>> edge_sets;
  std::map<std::string, std::vector<std::int32_t>> node_sets;  // sorted, unique
  // Special points of a generated shape, e.g. the tooth centres of a toothed plate, in x order
  // (empty for other shapes and for .msh files).
  std::vector<std::array<double, 2>> markers;
};

// Axis-aligned rectangle [x0, x0 + w] x [y0, y0 + h], unstructured triangles of target size
// element_size. Edge and node sets: "left", "right", "bottom", "top", "boundary".
// The result depends only on the arguments (same arguments, identical arrays).
MeshData mesh_rectangle(double x0, double y0, double w, double h, double element_size);

// Disk of radius r centred at (cx, cy). Sets: "boundary". The boundary is the inscribed
// regular polygon of disk_boundary_edges(r, element_size) equal edges, its first corner at
// (cx + r, cy); the interior is meshed at element_size.
MeshData mesh_disk(double cx, double cy, double r, double element_size);

// The same disk as a fan: the same boundary polygon, one node at the centre and one triangle
// per boundary edge (disk_boundary_edges(r, element_size) triangles, no other interior node).
// A boundary node carries 2/3 of a triangle of area about r^2 sin(2 pi / n) / 2 and its
// boundary triangles are as tall as the disk's radius allows, which raises its contact limit
// (docs/physics.md 4.7) for the price of a coarser particle. Sets: "boundary".
MeshData mesh_disk_fan(double cx, double cy, double r, double element_size);

// The right half (x >= cx) of that disk, its straight side on x = cx (for mirrored meshes):
// the arc cut into half_disk_arc_edges(r, element_size) equal edges from (cx, cy - r) to
// (cx, cy + r), each half of the straight side into max(1, round(r / element_size)).
MeshData mesh_half_disk(double cx, double cy, double r, double element_size);

// Boundary edges of a meshed disk: max(8, round(2 pi r / element_size)), equal edges of
// about element_size (8 at least: a coarser polygon loses over 10 % of the disk's area and
// rolls like a polygon, not a disk). For valid (positive, finite) arguments.
int disk_boundary_edges(double r, double element_size);

// Arc edges of a meshed half disk: max(4, round(pi r / element_size)).
int half_disk_arc_edges(double r, double element_size);

// A Gmsh .msh file, format 2.x or 4.x, ASCII or binary (4.0 binary excepted). Only 3-node
// triangles are taken (2D, z ignored); nodes not used by a triangle are dropped and the rest
// renumbered 0..n-1 in increasing Gmsh node tag, triangles keep the file's order. Physical
// groups without a name are named "physical_<dim>_<tag>"; a group named "boundary" is
// replaced by the computed one. Edges of a named curve that lies inside the body (two
// triangles) are oriented along the triangle that comes first.
// The file is screened before Gmsh sees it (msh_screen.hpp says what Gmsh 4.8 mishandles):
// it must start with $MeshFormat (Gmsh runs anything else as a .geo script); counts must fit
// the file size and agree with the blocks; numbers must be whole tokens; tags must be unique.
// Only $MeshFormat, $PhysicalNames, $Entities, $Nodes (MSH 2: also $ParametricNodes) and
// $Elements are passed on, through a private temporary copy, so that Gmsh neither merges a
// "<path>.opt" script lying next to the file nor acts on the file's name (".gz": gunzip).
// Throws InputError naming the file if it is missing, unreadable, malformed or truncated,
// holds no 3-node triangles, a triangle of (near) zero area (naming its element tag), a
// non-finite coordinate, or two triangles that overlap (duplicated, partly overlapping, one
// inside the other, or folded over: a clockwise triangle is turned, then overlaps its
// neighbour), naming both element tags. Node and element tags may be large and sparse (any
// size_t in MSH 4); nodes are still numbered in increasing tag, and messages use the file's tags.
MeshData read_msh(const std::string& path);

// Checks a mesh: coordinate arrays of equal length and finite, triangle indices in range and
// distinct, every triangle counter-clockwise with area above 1e-12 * (bounding box size)^2,
// no directed edge used by two triangles (overlapping or duplicated triangles), no two
// triangles overlapping by more than a millionth of the smaller one's area (they may share
// edges and nodes; physics/initial_overlap.hpp), set indices in range and node sets sorted and
// unique. Throws InputError starting with `origin`.
void validate_mesh(const MeshData& mesh, const std::string& origin);

// The mesh rotated by `angle` (radians, counter-clockwise) about the origin (0, 0), then
// translated by (dx, dy). Triangles stay counter-clockwise; sets are unchanged; markers move
// with the mesh.
MeshData translate_rotate(MeshData mesh, double dx, double dy, double angle);

}  // namespace gouge
