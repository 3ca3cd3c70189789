// SPDX-License-Identifier: GPL-3.0-or-later
// The toothed plates of the sheared granular fault model, meshed through Gmsh (mesh.hpp).
// Gmsh is not thread-safe: call mesh_toothed_plate from one thread only, like the mesh_* calls.
#pragma once
#include "engine/mesh/mesh.hpp"

namespace gouge {

// A plate of the sheared granular fault model (paper section 2.2, Figure 1a, Table 1): a
// rectangular body with a row of half-circular teeth on its gouge-side edge. Lengths in m.
struct ToothedPlateSpec {
  double x0, width;          // plate spans [x0, x0 + width] in x
  double y_base, height;     // plate body spans [y_base, y_base + height] (before the teeth)
  bool teeth_up;             // true: teeth on the top edge (lower plate), false: on the bottom
                             // edge (upper plate)
  double tooth_diameter;     // half-circular teeth (paper: 1.6 mm)
  double tooth_gap;          // gap between neighbouring teeth along x (paper: 0.8 mm), >= 0;
                             // tooth centres are tooth_diameter + tooth_gap apart
  double tooth_margin;       // least distance from a plate end to the nearest tooth edge, >= 0
  double size_teeth;         // element size at the teeth
  double size_far;           // element size far from the teeth (plate interior, outer edge)
  double grading;            // distance over which the size grows from size_teeth to size_far
};

// Meshes a ToothedPlateSpec. The tooth row is centred on the gouge-side edge line
// (y_base + height if teeth_up, else y_base) and holds
//   n = floor((width - 2 tooth_margin + tooth_gap) / (tooth_diameter + tooth_gap))
// teeth, each a half disk whose flat side lies on the edge line (protruding tooth_diameter / 2
// into the gouge). The element size is size_teeth within tooth_diameter / 2 of the tooth row
// (the teeth and a band as deep inside the plate), grows linearly to size_far over the next
// `grading` and is size_far beyond. The tooth centres are mesh nodes and are returned as
// `markers` (x order). Edge and node sets: "teeth" (the whole tooth-row edge: arcs and the
// straight pieces between and beside the teeth), "outer" (the opposite edge, where the stiff
// bar attaches), "left", "right" (plate ends), "boundary". Throws InputError naming the
// parameter for non-finite or non-positive lengths and sizes, a negative gap or margin, and a
// plate too narrow for one tooth. Same arguments, identical arrays.
MeshData mesh_toothed_plate(const ToothedPlateSpec& spec);

// About how many triangles mesh_toothed_plate makes of `spec` (the estimate it checks against
// its own cap), without meshing; for valid (positive, finite) lengths.
double estimate_toothed_plate_triangles(const ToothedPlateSpec& spec);

}  // namespace gouge
