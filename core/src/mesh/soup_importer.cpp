// SPDX-License-Identifier: MIT
#include "soup_importer.h"

namespace gics::detail {

OpenMesh::VertexHandle SoupImporter::add_vertex(const OpenMesh::Vec3f& p) {
  return add_vertex(OpenMesh::Vec3d(p[0], p[1], p[2]));
}

OpenMesh::VertexHandle SoupImporter::add_vertex(const OpenMesh::Vec3d& p) {
  soup_.points.push_back({p[0], p[1], p[2]});
  return OpenMesh::VertexHandle(static_cast<int>(soup_.points.size() - 1));
}

OpenMesh::VertexHandle SoupImporter::add_vertex() {
  soup_.points.push_back({0.0, 0.0, 0.0});
  return OpenMesh::VertexHandle(static_cast<int>(soup_.points.size() - 1));
}

void SoupImporter::set_point(OpenMesh::VertexHandle vh, const OpenMesh::Vec3f& p) {
  if (vh.is_valid() && static_cast<size_t>(vh.idx()) < soup_.points.size())
    soup_.points[static_cast<size_t>(vh.idx())] = {p[0], p[1], p[2]};
}

OpenMesh::FaceHandle SoupImporter::add_face(const VHandles& indices) {
  std::vector<long long> polygon;
  polygon.reserve(indices.size());
  for (const auto& vh : indices) polygon.push_back(vh.idx());
  soup_.polygons.push_back(std::move(polygon));
  return OpenMesh::FaceHandle(static_cast<int>(soup_.polygons.size() - 1));
}

void SoupImporter::reserve(unsigned int n_vertices, unsigned int, unsigned int n_faces) {
  // Headers can lie (truncated files); cap the reservation so a bogus count cannot exhaust memory.
  constexpr unsigned int cap = 1u << 24;
  soup_.points.reserve(std::min(n_vertices, cap));
  soup_.polygons.reserve(std::min(n_faces, cap));
}

}  // namespace gics::detail
