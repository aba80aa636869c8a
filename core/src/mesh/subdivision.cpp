// SPDX-License-Identifier: MIT
#include "gics/core/mesh/subdivision.h"

#include "gics/core/support/error.h"

#include <OpenMesh/Tools/Subdivider/Uniform/LoopT.hh>

#include <string>

namespace gics {

Mesh loop_subdivide(const Mesh& mesh, int levels) {
  if (levels < 0)
    throw InvalidArgument("Loop subdivision: levels must be >= 0, got " + std::to_string(levels));
  if (levels == 0) return mesh;
  // Each level multiplies faces by 4 (and halfedges with them).
  double halfedges = 3.0 * mesh.n_faces() + 2.0 * mesh.n_edges();
  for (int k = 0; k < levels; ++k) halfedges *= 4.0;
  if (halfedges > 2147483647.0)
    throw InvalidArgument("Loop subdivision: " + std::to_string(levels) +
                          " levels would exceed 2^31 halfedges");
  TriMesh m = mesh.halfedges();
  OpenMesh::Subdivider::Uniform::LoopT<TriMesh> loop;
  if (!loop.attach(m))
    throw InternalError("Loop subdivision: OpenMesh's subdivider refused the mesh");
  const bool ok = loop(static_cast<size_t>(levels));
  loop.detach();
  if (!ok) throw InternalError("Loop subdivision: OpenMesh's subdivider failed");
  return Mesh(std::move(m));
}

}  // namespace gics
