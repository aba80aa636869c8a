// SPDX-License-Identifier: MIT
#include "gics/core/applications/crest_lines.h"

#include "gics/core/support/error.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace gics {
namespace {

using Eigen::Vector3d;

/// The scalar fields of one crest type, in the ridge convention (valleys are ridges of −k_min).
struct CrestFields {
  Eigen::VectorXd k;          ///< the crest's curvature (k_max, or −k_min)
  Eigen::VectorXd dominance;  ///< k − |other curvature|: positive where the crest dominates
  Eigen::MatrixX3d d;         ///< its principal direction
  Eigen::VectorXd e;          ///< ∇k·d
};

CrestFields fields(const Curvature& c, const Extremality& x, CrestType type) {
  if (type == CrestType::ridge) return {c.k_max, c.k_max - c.k_min.cwiseAbs(), c.d_max, x.e_max};
  return {-c.k_min, -c.k_min - c.k_max.cwiseAbs(), c.d_min, -x.e_min};
}

struct Segment {
  int a = -1, b = -1, face = -1;
};

/// Node ids: edge e is node e; the centre of face f is node #E + f.
class Tracer {
 public:
  Tracer(const Mesh& mesh, const CrestFields& f) : mesh_(mesh), f_(f) {
    alpha_.assign(mesh.n_edges(), -1.0);
    for (int e = 0; e < mesh.n_edges(); ++e) alpha_[e] = crossing(e);
    for (int face = 0; face < mesh.n_faces(); ++face) {
      int hit[3], n = 0;
      for (int k = 0; k < 3; ++k)
        if (alpha_[mesh.FE()(face, k)] >= 0.0) hit[n++] = mesh.FE()(face, k);
      if (n == 2) segments_.push_back({hit[0], hit[1], face});
      if (n == 3)
        for (int k = 0; k < 3; ++k) segments_.push_back({hit[k], mesh.n_edges() + face, face});
    }
  }

  std::vector<CrestLine> lines(CrestType type) const {
    const int n_nodes = mesh_.n_edges() + mesh_.n_faces();
    std::vector<std::vector<int>> incident(n_nodes);
    for (int s = 0; s < static_cast<int>(segments_.size()); ++s) {
      incident[segments_[s].a].push_back(s);
      incident[segments_[s].b].push_back(s);
    }
    std::vector<char> used(segments_.size(), 0);
    std::vector<CrestLine> out;
    const auto walk = [&](int start, int s) {
      std::vector<int> nodes{start}, faces;
      int node = start;
      while (true) {
        used[s] = 1;
        faces.push_back(segments_[s].face);
        node = segments_[s].a == node ? segments_[s].b : segments_[s].a;
        nodes.push_back(node);
        if (node == start || incident[node].size() != 2) break;
        const int next = incident[node][0] == s ? incident[node][1] : incident[node][0];
        if (used[next]) break;
        s = next;
      }
      out.push_back(make_line(type, nodes, faces));
    };
    for (int node = 0; node < n_nodes; ++node)
      if (incident[node].size() != 2)
        for (const int s : incident[node])
          if (!used[s]) walk(node, s);
    for (int s = 0; s < static_cast<int>(segments_.size()); ++s)
      if (!used[s]) walk(segments_[s].a, s);  // what is left are closed loops
    return out;
  }

 private:
  /// α in (0, 1) of a ridge crossing on edge e (from E(e,0) to E(e,1)), or −1.
  double crossing(int edge) const {
    const int i = mesh_.E()(edge, 0), j = mesh_.E()(edge, 1);
    const Vector3d di = f_.d.row(i).transpose(), dj = f_.d.row(j).transpose();
    const double s = di.dot(dj) < 0.0 ? -1.0 : 1.0;
    const double ei = f_.e[i], ej = s * f_.e[j];
    if ((ei >= 0.0) == (ej >= 0.0)) return -1.0;
    const Vector3d step = (mesh_.V().row(j) - mesh_.V().row(i)).transpose();
    if ((ej - ei) * step.dot(di + s * dj) >= 0.0) return -1.0;  // a minimum of k, not a crest
    const double alpha = std::clamp(ei / (ei - ej), 1e-6, 1.0 - 1e-6);
    if ((1.0 - alpha) * f_.dominance[i] + alpha * f_.dominance[j] <= 0.0) return -1.0;
    return alpha;
  }

  double node_k(int node) const {
    if (node >= mesh_.n_edges()) {
      const auto& F = mesh_.F();
      const int f = node - mesh_.n_edges();
      return (f_.k[F(f, 0)] + f_.k[F(f, 1)] + f_.k[F(f, 2)]) / 3.0;
    }
    const double a = alpha_[node];
    return (1.0 - a) * f_.k[mesh_.E()(node, 0)] + a * f_.k[mesh_.E()(node, 1)];
  }

  SurfacePoint node_point(int node, int face) const {
    SurfacePoint p{face, Vector3d::Constant(1.0 / 3.0)};
    if (node >= mesh_.n_edges()) return p;
    p.bary.setZero();
    for (int k = 0; k < 3; ++k) {
      if (mesh_.F()(face, k) == mesh_.E()(node, 0)) p.bary[k] = 1.0 - alpha_[node];
      if (mesh_.F()(face, k) == mesh_.E()(node, 1)) p.bary[k] = alpha_[node];
    }
    return p;
  }

  CrestLine make_line(CrestType type, const std::vector<int>& nodes,
                      const std::vector<int>& faces) const {
    CrestLine line;
    line.type = type;
    line.closed = nodes.front() == nodes.back();
    for (std::size_t k = 0; k < nodes.size(); ++k) {
      line.points.push_back(node_point(nodes[k], faces[std::min(k, faces.size() - 1)]));
      line.positions.push_back(position(mesh_, line.points.back()));
      if (k == 0) continue;
      const double ds = (line.positions[k] - line.positions[k - 1]).norm();
      line.length += ds;
      line.strength += 0.5 * std::abs(node_k(nodes[k]) + node_k(nodes[k - 1])) * ds;
    }
    return line;
  }

  const Mesh& mesh_;
  const CrestFields& f_;
  std::vector<double> alpha_;
  std::vector<Segment> segments_;
};

}  // namespace

std::string_view to_string(CrestType type) {
  return type == CrestType::ridge ? "ridge" : "valley";
}

CrestType parse_crest_type(std::string_view name) {
  if (name == "ridge") return CrestType::ridge;
  if (name == "valley") return CrestType::valley;
  throw InvalidArgument("unknown crest type '" + std::string(name) + "' (ridge or valley)");
}

int CrestLines::count(CrestType type) const {
  return static_cast<int>(std::count_if(lines.begin(), lines.end(),
                                        [&](const CrestLine& l) { return l.type == type; }));
}

CrestLines crest_lines(const Mesh& mesh, const Curvature& curvature,
                       const CrestLineOptions& options) {
  if (!(options.threshold >= 0.0) || !(options.min_length >= 0.0) ||
      !(options.min_length_edges >= 0.0))
    throw InvalidArgument("crest lines: threshold and minimum length must be >= 0");
  if (curvature.k_max.size() != mesh.n_vertices())
    throw InvalidArgument("crest lines: curvature of another mesh (" +
                          std::to_string(curvature.k_max.size()) + " vertices, mesh has " +
                          std::to_string(mesh.n_vertices()) + ")");
  const double min_length = options.min_length > 0.0
                                ? options.min_length
                                : options.min_length_edges * mesh.mean_edge_length();
  const Extremality x = extremality(mesh, curvature);
  CrestLines out;
  for (const CrestType type : {CrestType::ridge, CrestType::valley}) {
    if ((type == CrestType::ridge && !options.ridges) ||
        (type == CrestType::valley && !options.valleys))
      continue;
    const CrestFields f = fields(curvature, x, type);
    std::vector<CrestLine> lines = Tracer(mesh, f).lines(type);
    std::erase_if(lines, [&](const CrestLine& l) {
      return l.strength < options.threshold || l.length < min_length;
    });
    std::stable_sort(lines.begin(), lines.end(), [](const CrestLine& a, const CrestLine& b) {
      return a.strength > b.strength;
    });
    for (auto& l : lines) out.lines.push_back(std::move(l));
  }
  return out;
}

CrestLines crest_lines(const Mesh& mesh, const CrestLineOptions& options) {
  return crest_lines(mesh, principal_curvatures(mesh, options.curvature), options);
}

}  // namespace gics
