// SPDX-License-Identifier: MIT
// Meshes of known geometry for tests, benchmarks and demos. Every generator returns a
// validated Mesh whose resolution is set by its arguments.
#pragma once

#include "gics/core/mesh/mesh.h"

namespace gics::procedural {

/// Rectangle [0, width] × [0, height] in the z = 0 plane, an nx × ny grid of quads each cut
/// into two triangles; vertex (i, j) has index j·(nx+1) + i. `jitter` in [0, 0.5) moves interior
/// vertices in-plane by up to that fraction of a cell (seeded, deterministic) for irregular
/// triangulations; displacements that would fold a triangle over are redrawn, so every face
/// keeps the orientation (and at least a tenth of the area) it has on the grid.
Mesh plane_patch(double width, double height, int nx, int ny, double jitter = 0.0,
                 unsigned seed = 1);

/// Icosahedron subdivided `subdivisions` times, projected onto the sphere of `radius` at the
/// origin: 10·4^k + 2 vertices.
Mesh icosphere(double radius, int subdivisions);

/// Latitude-longitude sphere: two poles and `rings`-1 rings of `segments` vertices.
Mesh uv_sphere(double radius, int rings, int segments);

/// Torus around the z axis: tube centre at distance `major` from the axis, tube radius `minor`,
/// n_major × n_minor vertices. Genus 1.
Mesh torus(double major, double minor, int n_major, int n_minor);

/// Open cylinder of `radius` around the z axis for z in [0, height]: (n_along+1) rings of
/// n_around vertices, two boundary loops.
Mesh cylinder(double radius, double height, int n_around, int n_along);

/// The plane_patch(length, width, nx, ny) rolled up about an axis parallel to y so that its
/// x direction turns through `angle` radians. Columns of quads stay planar and congruent, so
/// the polyhedral surface is exactly isometric to the flat patch, vertex for vertex.
Mesh bent_strip(double length, double width, int nx, int ny, double angle);

}  // namespace gics::procedural
