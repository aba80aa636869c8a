// SPDX-License-Identifier: MIT
// Topological facts of a mesh: counts, components, boundary loops, Euler characteristic, genus.
#pragma once

#include "gics/core/mesh/mesh.h"

namespace gics {

struct Topology {
  int vertices = 0;               ///< all vertices, including unreferenced ones
  int unreferenced_vertices = 0;  ///< vertices no face uses (not counted in chi)
  int faces = 0;
  int edges = 0;
  int components = 0;  ///< connected components of faces
  int boundary_loops = 0;
  int boundary_edges = 0;
  int euler_characteristic = 0;  ///< chi = V - E + F over referenced vertices
  /// Total genus: sum over components of g_c, where chi_c = 2 - 2 g_c - b_c.
  int genus = 0;
};

/// Computes the topology of a mesh in O(V + F).
Topology topology(const Mesh& mesh);

}  // namespace gics
