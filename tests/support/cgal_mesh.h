// SPDX-License-Identifier: MIT
// A gics::Mesh as a CGAL Surface_mesh, for the tests and benchmarks that use CGAL as the
// reference or the peer (header-only; CGAL is never linked into gics::core).
#pragma once

#include "gics/core/mesh/mesh.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_shortest_path.h>

#include <stdexcept>
#include <string>

namespace gics::cgal {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;
using VertexIndex = SurfaceMesh::Vertex_index;
using ShortestPath =
    CGAL::Surface_mesh_shortest_path<CGAL::Surface_mesh_shortest_path_traits<Kernel, SurfaceMesh>>;

/// The same vertices (same ids) and faces (same order and orientation). Throws
/// std::runtime_error when CGAL rejects a face.
inline SurfaceMesh to_surface_mesh(const Mesh& mesh) {
  SurfaceMesh sm;
  for (int v = 0; v < mesh.n_vertices(); ++v)
    sm.add_vertex(Kernel::Point_3(mesh.V()(v, 0), mesh.V()(v, 1), mesh.V()(v, 2)));
  for (int f = 0; f < mesh.n_faces(); ++f) {
    const auto vi = [&](int k) { return VertexIndex(static_cast<unsigned>(mesh.F()(f, k))); };
    if (sm.add_face(vi(0), vi(1), vi(2)) == SurfaceMesh::null_face())
      throw std::runtime_error("CGAL rejected face " + std::to_string(f));
  }
  return sm;
}

}  // namespace gics::cgal
