// SPDX-License-Identifier: MIT
#include "gics/core/mesh/mesh_build.h"

#include "gics/core/support/error.h"
#include "soup_checks.h"

#include <numeric>
#include <string>
#include <utility>

namespace gics {
namespace {

/// Welds duplicate vertices and/or drops unreferenced ones; returns old -> new vertex ids.
std::vector<int> compact_vertices(PolygonSoup& soup, const std::vector<int>& representative,
                                  bool weld) {
  const size_t n = soup.points.size();
  std::vector<char> used(n, 0);
  for (auto& poly : soup.polygons)
    for (auto& v : poly) {
      if (weld) v = representative[static_cast<size_t>(v)];
      used[static_cast<size_t>(v)] = 1;
    }
  std::vector<int> map(n, -1);
  std::vector<std::array<double, 3>> points;
  for (size_t i = 0; i < n; ++i) {
    if (!used[i]) continue;
    map[i] = static_cast<int>(points.size());
    points.push_back(soup.points[i]);
  }
  for (auto& poly : soup.polygons)
    for (auto& v : poly) v = map[static_cast<size_t>(v)];
  // Welded-away vertices map to their representative's new id.
  if (weld)
    for (size_t i = 0; i < n; ++i) map[i] = map[static_cast<size_t>(representative[i])];
  soup.points = std::move(points);
  return map;
}

long long count_unreferenced(const PolygonSoup& soup) {
  // std::vector<bool>: GCC 12 -O2 reports a false -Wfree-nonheap-object on vector<char> here.
  std::vector<bool> used(soup.points.size(), false);
  for (const auto& poly : soup.polygons)
    for (const auto v : poly) used[static_cast<size_t>(v)] = true;
  return static_cast<long long>(std::count(used.begin(), used.end(), false));
}

TriMesh to_openmesh(const detail::TriangleSoup& soup, const std::string& prefix) {
  TriMesh mesh;
  mesh.reserve(soup.points.size(), soup.triangles.size() * 3 / 2 + 3, soup.triangles.size());
  std::vector<TriMesh::VertexHandle> handles;
  handles.reserve(soup.points.size());
  for (const auto& p : soup.points)
    handles.push_back(mesh.add_vertex(TriMesh::Point(p[0], p[1], p[2])));
  for (size_t t = 0; t < soup.triangles.size(); ++t) {
    const auto& tri = soup.triangles[t];
    const auto fh = mesh.add_face(handles[tri[0]], handles[tri[1]], handles[tri[2]]);
    GICS_CHECK(fh.is_valid(), prefix + "OpenMesh rejected validated face " + std::to_string(t));
  }
  return mesh;
}

}  // namespace

std::string_view to_string(ProblemKind kind) {
  switch (kind) {
    case ProblemKind::unreferenced_vertices:
      return "unreferenced vertices";
    case ProblemKind::duplicate_vertices:
      return "duplicate vertices";
    case ProblemKind::inconsistent_orientation:
      return "inconsistently oriented edges";
  }
  return "unknown problem";
}

BuiltMesh build_mesh(PolygonSoup soup, const BuildOptions& options, std::string_view name) {
  const std::string prefix = std::string(name) + ": ";
  if (soup.polygons.empty())
    throw MeshError(prefix + "mesh has no faces (" + std::to_string(soup.points.size()) +
                    " vertices)");
  detail::check_points_and_indices(soup, prefix);

  MeshReport report;
  std::vector<int> representative;
  const long long duplicates = detail::find_duplicate_vertices(soup.points, representative);
  const long long unreferenced = count_unreferenced(soup);
  if (duplicates > 0)
    report.problems.push_back({ProblemKind::duplicate_vertices, duplicates, options.repair,
                               std::to_string(duplicates) +
                                   " vertices share their coordinates with another vertex" +
                                   (options.repair ? " (welded)" : "")});
  if (unreferenced > 0)
    report.problems.push_back({ProblemKind::unreferenced_vertices, unreferenced, options.repair,
                               std::to_string(unreferenced) + " vertices are used by no face" +
                                   (options.repair ? " (removed)" : "")});
  if (options.repair && (duplicates > 0 || unreferenced > 0)) {
    report.vertex_map = compact_vertices(soup, representative, duplicates > 0);
  } else {
    report.vertex_map.resize(soup.points.size());
    std::iota(report.vertex_map.begin(), report.vertex_map.end(), 0);
  }

  detail::TriangleSoup triangles;
  report.polygons_triangulated = detail::triangulate(soup, triangles);
  triangles.points = std::move(soup.points);
  detail::check_triangles(triangles, options.degenerate_tolerance, prefix);

  const auto orientation = detail::orient_consistently(triangles, prefix);
  report.faces_flipped = orientation.faces_flipped;
  if (orientation.inconsistent_edges > 0)
    report.problems.push_back(
        {ProblemKind::inconsistent_orientation, orientation.inconsistent_edges, true,
         std::to_string(orientation.inconsistent_edges) +
             " edges join faces of opposite orientation (made consistent by flipping " +
             std::to_string(orientation.faces_flipped) + " faces)"});

  return {Mesh(to_openmesh(triangles, prefix)), std::move(report)};
}

Mesh make_mesh(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, std::string_view name) {
  PolygonSoup soup;
  soup.points.resize(static_cast<size_t>(V.rows()));
  for (Eigen::Index i = 0; i < V.rows(); ++i) soup.points[i] = {V(i, 0), V(i, 1), V(i, 2)};
  soup.polygons.resize(static_cast<size_t>(F.rows()));
  for (Eigen::Index f = 0; f < F.rows(); ++f) soup.polygons[f] = {F(f, 0), F(f, 1), F(f, 2)};
  return build_mesh(std::move(soup), {}, name).mesh;
}

}  // namespace gics
