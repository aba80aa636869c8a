// SPDX-License-Identifier: MIT
// Loop subdivision (Loop 1987) with OpenMesh's uniform subdivider: every level splits each
// triangle into four and smooths, about 4x the vertices. It makes the big meshes the
// benchmarks and slow tests need (refined_elephant's 44k vertices to 178k and 711k) from the
// shipped ones instead of shipping them.
#pragma once

#include "gics/core/mesh/mesh.h"

namespace gics {

/// `levels` rounds of Loop subdivision (0: the mesh itself): V + E vertices and 4F faces a
/// level, same topology. Throws InvalidArgument when levels < 0 or the result would exceed
/// 2^31 halfedges.
Mesh loop_subdivide(const Mesh& mesh, int levels);

}  // namespace gics
