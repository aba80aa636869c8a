// SPDX-License-Identifier: MIT
#include "gics/core/mesh/topology.h"

#include "gics/core/support/error.h"

#include <vector>

namespace gics {

Topology topology(const Mesh& mesh) {
  const TriMesh& m = mesh.halfedges();
  Topology t;
  t.vertices = mesh.n_vertices();
  t.faces = mesh.n_faces();
  t.edges = mesh.n_edges();
  for (const auto vh : m.vertices())
    if (m.is_isolated(vh)) ++t.unreferenced_vertices;
  t.euler_characteristic = (t.vertices - t.unreferenced_vertices) - t.edges + t.faces;

  // Components by flood fill over faces.
  std::vector<int> component(m.n_faces(), -1);
  std::vector<OpenMesh::SmartFaceHandle> stack;
  for (const auto seed : m.faces()) {
    if (component[seed.idx()] >= 0) continue;
    component[seed.idx()] = t.components;
    stack.push_back(seed);
    while (!stack.empty()) {
      const auto fh = stack.back();
      stack.pop_back();
      for (const auto gh : fh.faces())
        if (component[gh.idx()] < 0) {
          component[gh.idx()] = t.components;
          stack.push_back(gh);
        }
    }
    ++t.components;
  }

  // Boundary loops: cycles of boundary halfedges linked by next_halfedge.
  std::vector<char> seen(m.n_halfedges(), 0);
  for (const auto heh : m.halfedges()) {
    if (!heh.is_boundary() || seen[heh.idx()]) continue;
    ++t.boundary_loops;
    auto h = heh;
    do {
      seen[h.idx()] = 1;
      ++t.boundary_edges;
      h = h.next();
    } while (h != heh);
  }

  // Summed over components: chi = 2c - 2g - b.
  const int twice_genus = 2 * t.components - t.boundary_loops - t.euler_characteristic;
  GICS_CHECK(twice_genus >= 0 && twice_genus % 2 == 0,
             "Euler characteristic " + std::to_string(t.euler_characteristic) +
                 " inconsistent with an orientable manifold");
  t.genus = twice_genus / 2;
  return t;
}

}  // namespace gics
