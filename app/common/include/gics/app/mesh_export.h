// SPDX-License-Identifier: MIT
// What the front ends export for other tools: polylines (isocontours, paths) as OBJ 'l' lines
// or PLY edges, and a mesh coloured as drawn (MeshLab, Blender and CloudCompare read both).
// Written by hand: OpenMesh's PLY writer has no free-form per-vertex float property, which the
// coloured mesh carries beside its colours so the values survive.
#pragma once

#include "gics/core/mesh/mesh.h"
#include "gics/render/scene.h"

#include <Eigen/Core>

#include <span>
#include <string>
#include <vector>

namespace gics::app {

/// A polyline in mesh coordinates; a closed one joins its last point to its first.
struct Polyline {
  std::vector<Eigen::Vector3d> points;
  bool closed = false;
};

/// OBJ: a comment line, the "v" lines, then one "l" polyline per curve (a closed curve repeats
/// its first vertex).
std::string polylines_obj(std::span<const Polyline> curves, const std::string& comment);
/// PLY (ASCII): the vertices and an edge element.
std::string polylines_ply(std::span<const Polyline> curves, const std::string& comment);

/// Binary little-endian PLY of `mesh` with per-vertex colours, `values` through the style's
/// colormap and range exactly as the renderer draws them (a non-finite value keeps
/// `base` colour), and the values themselves as a float property "value". Throws
/// InvalidArgument when there are not as many values as vertices.
std::string colored_mesh_ply(const Mesh& mesh, std::span<const float> values,
                             const render::ScalarStyle& style, render::Rgb base,
                             const std::string& comment);

}  // namespace gics::app
