// SPDX-License-Identifier: MIT
#include "gics/core/mesh/decimation.h"

#include "gics/core/mesh/mesh_build.h"
#include "gics/core/support/atomic_file.h"
#include "gics/core/support/error.h"

#include <tbb/parallel_for.h>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>

#include <algorithm>
#include <charconv>
#include <limits>
#include <numeric>
#include <string>

namespace gics {

Decimation decimate(const Mesh& mesh, int target_vertices, const DecimationOptions& options) {
  if (target_vertices < 4)
    throw InvalidArgument("decimate: the target vertex count must be at least 4 (got " +
                          std::to_string(target_vertices) + ")");
  if (target_vertices >= mesh.n_vertices()) {
    std::vector<int> identity(static_cast<size_t>(mesh.n_vertices()));
    std::iota(identity.begin(), identity.end(), 0);
    return {mesh, std::move(identity)};
  }
  TriMesh m = mesh.halfedges();
  m.request_vertex_status();
  m.request_edge_status();
  m.request_halfedge_status();
  m.request_face_status();
  m.request_face_normals();
  m.update_face_normals();
  OpenMesh::VPropHandleT<int> original;  // survives garbage collection with its vertex
  m.add_property(original);
  for (const auto v : m.vertices()) m.property(original, v) = v.idx();

  {
    using Decimater = OpenMesh::Decimater::DecimaterT<TriMesh>;
    Decimater decimater(m);
    OpenMesh::Decimater::ModQuadricT<TriMesh>::Handle quadric;
    decimater.add(quadric);
    decimater.module(quadric).unset_max_err();
    OpenMesh::Decimater::ModNormalFlippingT<TriMesh>::Handle flips;
    if (options.prevent_normal_flips) decimater.add(flips);
    if (!decimater.initialize()) throw InternalError("decimate: OpenMesh decimater set-up failed");
    decimater.decimate_to(static_cast<size_t>(target_vertices));
  }
  m.garbage_collection();

  // OpenMesh's garbage collection fills holes from the end; renumber the survivors in their
  // original order instead, so that low-res ids ascend with high-res ids.
  std::vector<int> map;
  for (const auto v : m.vertices()) map.push_back(m.property(original, v));
  std::vector<int> order(map.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return map[a] < map[b]; });
  std::vector<int> new_id(map.size());
  for (size_t k = 0; k < order.size(); ++k)
    new_id[static_cast<size_t>(order[k])] = static_cast<int>(k);
  Eigen::MatrixX3d V(static_cast<Eigen::Index>(m.n_vertices()), 3);
  std::vector<int> sorted_map(map.size());
  for (const auto v : m.vertices()) {
    const auto& p = m.point(v);
    const int k = new_id[static_cast<size_t>(v.idx())];
    V.row(k) << p[0], p[1], p[2];
    sorted_map[static_cast<size_t>(k)] = map[static_cast<size_t>(v.idx())];
  }
  Eigen::MatrixX3i F(static_cast<Eigen::Index>(m.n_faces()), 3);
  for (const auto f : m.faces()) {
    int c = 0;
    for (const auto v : f.vertices()) F(f.idx(), c++) = new_id[static_cast<size_t>(v.idx())];
  }
  return {make_mesh(V, F, "decimated mesh"), std::move(sorted_map)};
}

std::vector<int> nearest_vertex_map(const Mesh& low, const Mesh& high) {
  std::vector<int> map(static_cast<size_t>(low.n_vertices()));
  const Eigen::MatrixX3d& H = high.V();
  tbb::parallel_for(0, low.n_vertices(), [&](int k) {
    const Eigen::RowVector3d p = low.V().row(k);
    double best = std::numeric_limits<double>::infinity();
    int best_id = 0;
    for (Eigen::Index j = 0; j < H.rows(); ++j) {
      const double d = (H.row(j) - p).squaredNorm();
      if (d < best) {
        best = d;
        best_id = static_cast<int>(j);
      }
    }
    map[static_cast<size_t>(k)] = best_id;
  });
  return map;
}

void write_vertex_map(std::ostream& out, std::span<const int> map) {
  for (const int id : map) out << id + 1 << '\n';
}

void write_vertex_map(const std::filesystem::path& path, std::span<const int> map) {
  write_file_atomically(path, [&](std::ostream& out) { write_vertex_map(out, map); });
}

std::filesystem::path vertex_map_path(const std::filesystem::path& mesh_path) {
  std::filesystem::path p = mesh_path;
  p.replace_extension(".vmap");
  return p;
}

}  // namespace gics
