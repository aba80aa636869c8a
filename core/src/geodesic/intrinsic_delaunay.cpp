// SPDX-License-Identifier: MIT
#include "gics/core/geodesic/intrinsic_delaunay.h"

#include "gics/core/support/error.h"

#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace gics {
namespace {

/// Face-major halfedges: halfedge 3f+k runs from corner k of face f to corner k+1. Nothing
/// assumes that an edge's endpoints are distinct or that a vertex pair has a single edge.
struct Halfedges {
  std::vector<int> tail;       // corner vertex where the halfedge starts
  std::vector<int> edge;       // edge id
  std::vector<int> twin;       // opposite halfedge, -1 on the boundary
  std::vector<double> length;  // per edge
  std::vector<int> edge_half;  // one halfedge of each edge

  static int face_of(int h) { return h / 3; }
  static int next(int h) { return 3 * (h / 3) + (h % 3 + 1) % 3; }
  static int prev(int h) { return 3 * (h / 3) + (h % 3 + 2) % 3; }
  double len(int h) const { return length[edge[h]]; }
};

/// The halfedge a -> b of face f, found among the face's three (not by a search around a).
OpenMesh::HalfedgeHandle side_of(const TriMesh& m, int f, int a, int b) {
  auto heh = m.halfedge_handle(m.face_handle(static_cast<unsigned>(f)));
  for (int i = 0; i < 3; ++i, heh = m.next_halfedge_handle(heh))
    if (m.from_vertex_handle(heh).idx() == a && m.to_vertex_handle(heh).idx() == b) return heh;
  GICS_CHECK(false, "face " + std::to_string(f) + " has no halfedge for a side");
  return heh;
}

Halfedges build_halfedges(const Mesh& mesh) {
  const TriMesh& m = mesh.halfedges();
  const auto n_slots = static_cast<size_t>(3 * mesh.n_faces());
  Halfedges he;
  he.tail.resize(n_slots);
  he.edge.resize(n_slots);
  he.twin.assign(n_slots, -1);
  he.length.assign(mesh.edge_lengths().begin(), mesh.edge_lengths().end());
  he.edge_half.assign(static_cast<size_t>(mesh.n_edges()), -1);
  for (int f = 0; f < mesh.n_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int h = 3 * f + k;
      const int a = mesh.F()(f, k), b = mesh.F()(f, (k + 1) % 3);
      const auto heh = side_of(m, f, a, b);
      const int e = m.edge_handle(heh).idx();
      he.tail[static_cast<size_t>(h)] = a;
      he.edge[static_cast<size_t>(h)] = e;
      int& first = he.edge_half[static_cast<size_t>(e)];
      if (first < 0) {
        first = h;
      } else {
        he.twin[static_cast<size_t>(h)] = first;
        he.twin[static_cast<size_t>(first)] = h;
      }
    }
  return he;
}

/// ½ cot of the corner opposite halfedge h inside its face.
double half_cot_opposite(const Halfedges& he, int h) {
  const double a = he.len(h), b = he.len(Halfedges::next(h)), c = he.len(Halfedges::prev(h));
  return (b * b + c * c - a * a) / (8.0 * triangle_area(a, b, c));
}

double edge_weight(const Halfedges& he, int e) {
  const int h = he.edge_half[static_cast<size_t>(e)];
  const int t = he.twin[static_cast<size_t>(h)];
  return half_cot_opposite(he, h) + (t >= 0 ? half_cot_opposite(he, t) : 0.0);
}

/// Length of the other diagonal of the quad made of the faces of h and of its twin t, laid
/// out in the plane from their edge lengths.
double flipped_length(const Halfedges& he, int h, int t) {
  const double l_ij = he.len(h);
  const double l_jk = he.len(Halfedges::next(h)), l_ki = he.len(Halfedges::prev(h));
  const double l_il = he.len(Halfedges::next(t)), l_lj = he.len(Halfedges::prev(t));
  const double xk = (l_ij * l_ij + l_ki * l_ki - l_jk * l_jk) / (2.0 * l_ij);
  const double yk = 2.0 * triangle_area(l_ij, l_jk, l_ki) / l_ij;
  const double xl = (l_ij * l_ij + l_il * l_il - l_lj * l_lj) / (2.0 * l_ij);
  const double yl = -2.0 * triangle_area(l_ij, l_il, l_lj) / l_ij;
  return std::hypot(xk - xl, yk - yl);
}

/// Replaces edge (vi, vj) of faces f0 = (vi, vj, vk) and f1 = (vj, vi, vl) by (vk, vl):
/// f0 becomes (vk, vi, vl) and f1 becomes (vl, vj, vk), each keeping its three slots.
void flip(Halfedges& he, int h, double new_length) {
  const int t = he.twin[static_cast<size_t>(h)];
  const int f0 = Halfedges::face_of(h), f1 = Halfedges::face_of(t);
  const int vk = he.tail[static_cast<size_t>(Halfedges::prev(h))];
  const int vl = he.tail[static_cast<size_t>(Halfedges::prev(t))];
  // Old slots of the four quad sides, and the slots they move to.
  const std::array<int, 4> from = {Halfedges::prev(h), Halfedges::next(t), Halfedges::prev(t),
                                   Halfedges::next(h)};
  const std::array<int, 4> to = {3 * f0, 3 * f0 + 1, 3 * f1, 3 * f1 + 1};
  std::array<int, 4> tail{}, edge{}, twin{};
  for (int s = 0; s < 4; ++s) {
    const auto o = static_cast<size_t>(from[static_cast<size_t>(s)]);
    tail[static_cast<size_t>(s)] = he.tail[o];
    edge[static_cast<size_t>(s)] = he.edge[o];
    twin[static_cast<size_t>(s)] = he.twin[o];
  }
  const auto moved = [&](int old_slot) {
    for (size_t s = 0; s < 4; ++s)
      if (from[s] == old_slot) return to[s];
    return old_slot;
  };
  const int e = he.edge[static_cast<size_t>(h)];
  for (size_t s = 0; s < 4; ++s) {
    const auto n = static_cast<size_t>(to[s]);
    he.tail[n] = tail[s];
    he.edge[n] = edge[s];
    he.twin[n] = twin[s] >= 0 ? moved(twin[s]) : -1;
    if (he.twin[n] >= 0) he.twin[static_cast<size_t>(he.twin[n])] = to[s];
    he.edge_half[static_cast<size_t>(edge[s])] = to[s];
  }
  const auto d0 = static_cast<size_t>(3 * f0 + 2), d1 = static_cast<size_t>(3 * f1 + 2);
  he.tail[d0] = vl;
  he.tail[d1] = vk;
  he.edge[d0] = he.edge[d1] = e;
  he.twin[d0] = static_cast<int>(d1);
  he.twin[d1] = static_cast<int>(d0);
  he.edge_half[static_cast<size_t>(e)] = static_cast<int>(d0);
  he.length[static_cast<size_t>(e)] = new_length;
}

IntrinsicTriangulation collect(const Halfedges& he, const Mesh& mesh, long long flips) {
  IntrinsicTriangulation out;
  out.flips = flips;
  out.triangles.n_vertices = mesh.n_vertices();
  out.triangles.F.resize(mesh.n_faces(), 3);
  out.triangles.lengths.resize(mesh.n_faces(), 3);
  for (int f = 0; f < mesh.n_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      out.triangles.F(f, k) = he.tail[static_cast<size_t>(3 * f + k)];
      out.triangles.lengths(f, k) = he.len(3 * f + (k + 1) % 3);
    }
  const int ne = mesh.n_edges();
  out.edges.resize(ne, 2);
  out.edge_lengths.resize(ne);
  out.edge_weights.resize(ne);
  out.boundary.resize(ne);
  for (int e = 0; e < ne; ++e) {
    const int h = he.edge_half[static_cast<size_t>(e)];
    out.edges.row(e) << he.tail[static_cast<size_t>(h)],
        he.tail[static_cast<size_t>(Halfedges::next(h))];
    out.edge_lengths[e] = he.length[static_cast<size_t>(e)];
    out.edge_weights[e] = edge_weight(he, e);
    out.boundary[e] = he.twin[static_cast<size_t>(h)] < 0;
  }
  return out;
}

}  // namespace

IntrinsicTriangulation intrinsic_delaunay(const Mesh& mesh,
                                          const IntrinsicDelaunayOptions& options) {
  if (!(options.tolerance >= 0.0))
    throw InvalidArgument("intrinsic Delaunay: tolerance must be >= 0");
  for (int f = 0; f < mesh.n_faces(); ++f)
    if (!(mesh.face_areas()[f] > 0.0))
      throw MeshError("face " + std::to_string(f) + " is degenerate (zero area)");
  Halfedges he = build_halfedges(mesh);

  const int ne = mesh.n_edges();
  std::vector<int> stack;
  std::vector<char> queued(static_cast<size_t>(ne), 1);
  stack.reserve(static_cast<size_t>(ne));
  for (int e = ne - 1; e >= 0; --e) stack.push_back(e);

  const long long max_flips = 1000LL * ne + 1000;
  long long flips = 0;
  while (!stack.empty()) {
    const int e = stack.back();
    stack.pop_back();
    queued[static_cast<size_t>(e)] = 0;
    const int h = he.edge_half[static_cast<size_t>(e)];
    const int t = he.twin[static_cast<size_t>(h)];
    if (t < 0 || Halfedges::face_of(t) == Halfedges::face_of(h)) continue;
    if (edge_weight(he, e) >= -options.tolerance) continue;
    const double length = flipped_length(he, h, t);
    if (!std::isfinite(length) || !(length > 0.0)) continue;
    for (const int side :
         {Halfedges::next(h), Halfedges::prev(h), Halfedges::next(t), Halfedges::prev(t)}) {
      const int s = he.edge[static_cast<size_t>(side)];
      if (!queued[static_cast<size_t>(s)]) {
        queued[static_cast<size_t>(s)] = 1;
        stack.push_back(s);
      }
    }
    flip(he, h, length);
    GICS_CHECK(++flips <= max_flips, "intrinsic Delaunay flipping does not terminate");
  }
  return collect(he, mesh, flips);
}

}  // namespace gics
