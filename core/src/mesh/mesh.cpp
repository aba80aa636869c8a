// SPDX-License-Identifier: MIT
#include "gics/core/mesh/mesh.h"

#include "gics/core/support/error.h"

#include <Eigen/Geometry>

#include <cstdint>
#include <cstdio>
#include <limits>
#include <utility>

namespace gics {

Mesh::Mesh(TriMesh mesh) : mesh_(std::move(mesh)) {
  if (mesh_.n_faces() == 0) throw MeshError("mesh has no faces");

  const auto nv = static_cast<Eigen::Index>(mesh_.n_vertices());
  const auto nf = static_cast<Eigen::Index>(mesh_.n_faces());
  const auto ne = static_cast<Eigen::Index>(mesh_.n_edges());

  V_.resize(nv, 3);
  for (const auto vh : mesh_.vertices()) {
    const auto& p = mesh_.point(vh);
    V_.row(vh.idx()) << p[0], p[1], p[2];
  }

  V_packed_.resize(3 * nv);
  for (Eigen::Index i = 0; i < nv; ++i) V_packed_.segment<3>(3 * i) = V_.row(i).transpose();

  F_.resize(nf, 3);
  face_areas_.resize(nf);
  vertex_areas_ = Eigen::VectorXd::Zero(nv);
  bbox_.min.setConstant(std::numeric_limits<double>::infinity());
  bbox_.max.setConstant(-std::numeric_limits<double>::infinity());
  for (const auto fh : mesh_.faces()) {
    int k = 0;
    for (const auto vh : fh.vertices()) F_(fh.idx(), k++) = vh.idx();
    GICS_CHECK(k == 3, "face " + std::to_string(fh.idx()) + " is not a triangle");
    const Eigen::Vector3d a = V_.row(F_(fh.idx(), 0));
    const Eigen::Vector3d b = V_.row(F_(fh.idx(), 1));
    const Eigen::Vector3d c = V_.row(F_(fh.idx(), 2));
    const double area = 0.5 * (b - a).cross(c - a).norm();
    face_areas_[fh.idx()] = area;
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector3d p = V_.row(F_(fh.idx(), j));
      vertex_areas_[F_(fh.idx(), j)] += area / 3.0;
      bbox_.min = bbox_.min.cwiseMin(p);
      bbox_.max = bbox_.max.cwiseMax(p);
    }
  }
  total_area_ = face_areas_.sum();

  E_.resize(ne, 2);
  edge_lengths_.resize(ne);
  for (const auto eh : mesh_.edges()) {
    const int i = eh.v0().idx();
    const int j = eh.v1().idx();
    E_.row(eh.idx()) << i, j;
    edge_lengths_[eh.idx()] = (V_.row(i) - V_.row(j)).norm();
  }
  mean_edge_length_ = edge_lengths_.mean();

  FE_.resize(nf, 3);
  for (const auto fh : mesh_.faces()) {
    for (const auto heh : fh.halfedges()) {
      // The halfedge from corner k to corner k+1 of F().
      const int from = heh.from().idx();
      for (int k = 0; k < 3; ++k)
        if (F_(fh.idx(), k) == from) FE_(fh.idx(), k) = heh.edge().idx();
    }
  }
}

std::string Mesh::checksum() const {
  std::uint64_t hash = 1469598103934665603ULL;  // FNV-1a, 64 bit
  const auto mix = [&](const void* data, std::size_t bytes) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < bytes; ++i) hash = (hash ^ p[i]) * 1099511628211ULL;
  };
  const std::int64_t counts[2] = {V_.rows(), F_.rows()};
  mix(counts, sizeof counts);
  mix(V_.data(), sizeof(double) * static_cast<std::size_t>(V_.size()));
  mix(F_.data(), sizeof(int) * static_cast<std::size_t>(F_.size()));
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash));
  return hex;
}

}  // namespace gics
