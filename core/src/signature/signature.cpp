// SPDX-License-Identifier: MIT
#include "gics/core/signature/signature.h"

#include "gics/core/signature/isocontour.h"
#include "gics/core/support/error.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>
#include <span>
#include <variant>

namespace gics {

Sampling Sampling::power(double p) {
  if (!(p > 0) || !std::isfinite(p)) throw InvalidArgument("sampling exponent must be positive");
  Sampling s;
  s.exponent = p;
  char name[32];
  std::snprintf(name, sizeof name, "x%g", p);
  s.name = p == 1.0 ? "x" : name;
  return s;
}

Sampling Sampling::custom(std::function<double(double)> f, std::string name) {
  Sampling s;
  s.function = std::move(f);
  s.name = std::move(name);
  return s;
}

Sampling parse_sampling(std::string_view name) {
  if (name == "x") return Sampling::power(1);
  if (name == "x2") return Sampling::power(2);
  if (name == "x4") return Sampling::power(4);
  const std::string s(name);
  if (name.starts_with("pow:")) {
    double p = 0;
    const auto [ptr, ec] = std::from_chars(s.data() + 4, s.data() + s.size(), p);
    if (ec != std::errc() || ptr != s.data() + s.size())
      throw InvalidArgument("sampling: '" + s + "' is not pow:P with a number P");
    return Sampling::power(p);
  }
  throw InvalidArgument("sampling: unknown function '" + s + "' (expected x, x2, x4 or pow:P)");
}

double Sampling::operator()(double x) const {
  return function ? function(x) : std::pow(x, exponent);
}

Eigen::VectorXd signature_radii(double dmax, const SignatureOptions& options) {
  const int n = options.samples;
  if (n < 1) throw InvalidArgument("signature needs at least 1 sample, got " + std::to_string(n));
  if (n > SignatureOptions::kMaxSamples)
    throw InvalidArgument("signature samples n = " + std::to_string(n) + " above the limit of " +
                          std::to_string(SignatureOptions::kMaxSamples));
  if (!(options.ls > 0)) throw InvalidArgument("l_s must be positive");
  if (!(options.cone_radius >= 0.0) || !std::isfinite(options.cone_radius))
    throw InvalidArgument("cone radius must be a finite number of mean edge lengths >= 0, got " +
                          std::to_string(options.cone_radius));
  const double f_end = options.sampling(options.ls);
  if (!(f_end > 0) || !std::isfinite(f_end))
    throw InvalidArgument("sampling function " + options.sampling.name +
                          " must be positive at l_s");
  const double delta = options.ls / n;
  Eigen::VectorXd radii(n);
  double previous = options.sampling(0.0);
  for (int i = 1; i <= n; ++i) {
    const double f = i == n ? f_end : options.sampling(i * delta);
    if (!(f > previous))
      throw InvalidArgument("sampling function " + options.sampling.name +
                            " is not increasing on [0, l_s]");
    radii[i - 1] = f * dmax / f_end;
    previous = f;
  }
  radii[n - 1] = dmax;  // exactly, whatever the rounding of f
  return radii;
}

namespace {

/// The largest finite value, or 0.
double largest_finite(const Eigen::VectorXd& field) {
  double largest = 0.0;
  for (const double x : field)
    if (std::isfinite(x)) largest = std::max(largest, x);
  return largest;
}

}  // namespace

bool same_signature_options(const SignatureOptions& a, const SignatureOptions& b) {
  return a.samples == b.samples && a.ls == b.ls && a.normalized == b.normalized &&
         a.sampling.name == b.sampling.name && a.cone_radius == b.cone_radius;
}

namespace {

/// The angle at corner a of triangle abc: atan2 of |u × v| and u·v, accurate near 0 and π,
/// where acos is not.
double corner_angle(const Eigen::MatrixXd& V, int a, int b, int c) {
  const Eigen::Vector3d p = V.row(a), u = V.row(b).transpose() - p, v = V.row(c).transpose() - p;
  return std::atan2(u.cross(v).norm(), u.dot(v));
}

}  // namespace

Eigen::VectorXd vertex_angle_sums(const Mesh& mesh) {
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(mesh.n_vertices());
  const Eigen::MatrixXi& F = mesh.F();
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      theta[F(f, k)] += corner_angle(mesh.V(), F(f, k), F(f, (k + 1) % 3), F(f, (k + 2) % 3));
  return theta;
}

namespace {

/// Whether the edge from a to b has a face on one side only.
bool boundary_edge(const Mesh& mesh, int a, int b) {
  const TriMesh& m = mesh.halfedges();
  const auto h = m.find_halfedge(m.vertex_handle(static_cast<unsigned>(a)),
                                 m.vertex_handle(static_cast<unsigned>(b)));
  return h.is_valid() && m.is_boundary(m.edge_handle(h));
}

/// vertex_angle_sums() of one vertex, from its own faces only.
double vertex_angle_sum(const Mesh& mesh, int v) {
  double theta = 0.0;
  const TriMesh& m = mesh.halfedges();
  for (const auto h : m.voh_range(m.vertex_handle(static_cast<unsigned>(v))))
    if (!m.is_boundary(h))
      theta += corner_angle(mesh.V(), v, m.to_vertex_handle(h).idx(),
                            m.to_vertex_handle(m.next_halfedge_handle(h)).idx());
  return theta;
}

}  // namespace

double source_cone_angle(const Mesh& mesh, const Source& source) {
  validate(source, mesh);  // ids and barycentrics are read below
  if (source.elements.size() != 1) return 0.0;
  const SourceElement& e = source.elements.front();
  if (const int* v = std::get_if<int>(&e)) return vertex_angle_sum(mesh, *v);
  const SurfacePoint* p = std::get_if<SurfacePoint>(&e);
  if (p == nullptr) return 0.0;  // a polyline
  int zeros = 0, corner = -1;
  for (int k = 0; k < 3; ++k) {
    if (p->bary[k] == 0.0) ++zeros;
    if (p->bary[k] == 1.0) corner = k;
  }
  if (corner >= 0) return vertex_angle_sum(mesh, mesh.F()(p->face, corner));
  if (zeros == 1) {
    for (int k = 0; k < 3; ++k)
      if (p->bary[k] == 0.0)
        return boundary_edge(mesh, mesh.F()(p->face, (k + 1) % 3), mesh.F()(p->face, (k + 2) % 3))
                   ? std::numbers::pi
                   : 2.0 * std::numbers::pi;
  }
  return 2.0 * std::numbers::pi;
}

Signature signature(const Mesh& mesh, const Eigen::VectorXd& field, const SignatureOptions& options,
                    double cone_angle) {
  Signature s;
  // Kept in s (in memory anyway), not in a local that lives across the calls below: GCC then
  // held the running maximum of the loop in memory too, a store-to-load chain per vertex
  // (6% of the all-vertex descriptors).
  s.dmax = largest_finite(field);
  if (!(s.dmax > 0)) throw InvalidArgument("distance field has no positive finite value");
  s.radii = signature_radii(s.dmax, options);
  auto measures = level_set_measures(
      mesh, field, std::span<const double>(s.radii.data(), s.radii.size()), options.components);
  s.lengths = std::move(measures.lengths);
  s.components = std::move(measures.components);
  if (options.cone_radius > 0.0) {
    if (!(cone_angle > 0.0) || !std::isfinite(cone_angle))
      throw InvalidArgument(
          "signature: the cone model (cone_radius) needs a single point or vertex source");
    const double limit = options.cone_radius * mesh.mean_edge_length();
    for (Eigen::Index i = 0; i < s.radii.size() && s.radii[i] < limit; ++i)
      s.lengths[i] = cone_angle * s.radii[i];
  }
  if (options.normalized) {
    s.lengths /= s.dmax;
    s.radii /= s.dmax;
  }
  return s;
}

Signature source_signature(const Mesh& mesh, const Eigen::VectorXd& field, const Source& source,
                           const SignatureOptions& options) {
  const double cone = options.cone_radius > 0.0 ? source_cone_angle(mesh, source) : 0.0;
  if (cone > 0.0) return signature(mesh, field, options, cone);
  SignatureOptions without = options;
  without.cone_radius = 0.0;
  return signature(mesh, field, without);
}

Signature signature(const GeodesicSolver& solver, const Source& source,
                    const SignatureOptions& options) {
  return source_signature(solver.mesh(), solver.solve(source).values, source, options);
}

namespace {

double term(double lx, double ly) {
  const double denominator = std::abs(lx + ly);
  return denominator > 0 ? std::abs(lx - ly) / denominator : 0.0;
}

}  // namespace

double signature_distance_directed(const Signature& x, const Signature& y,
                                   RadiusMatching matching) {
  if (matching == RadiusMatching::relative) {
    if (x.lengths.size() != y.lengths.size())
      throw InvalidArgument("relative radius matching needs signatures of equal size (" +
                            std::to_string(x.lengths.size()) + " vs " +
                            std::to_string(y.lengths.size()) + ")");
    double sum = 0.0;
    for (Eigen::Index i = 0; i < x.lengths.size(); ++i) sum += term(x.lengths[i], y.lengths[i]);
    return sum;
  }
  if (x.radii.size() == 0 || y.radii.size() == 0) return 0.0;
  // The last radius is d_max (1 for normalized signatures).
  const double limit = std::min(x.radii[x.radii.size() - 1], y.radii[y.radii.size() - 1]);
  const Eigen::Index m = y.radii.size();
  double sum = 0.0;
  Eigen::Index j = 0;  // first y radius >= r (x's radii ascend)
  for (Eigen::Index i = 0; i < x.radii.size(); ++i) {
    const double r = x.radii[i];
    if (r > limit) break;
    while (j < m && y.radii[j] < r) ++j;
    // A y radius within rounding of r (copies of one field whose radii differ in the last
    // bits, d_max included) is read directly, never interpolated: interpolating from a zero
    // length towards a non-zero one would compare x's 0 with a tiny length, a term of 1.
    const double tolerance = 1e-9 * r;
    double ly;
    if (j < m && y.radii[j] - r <= tolerance) {
      ly = y.lengths[j];
    } else if (j > 0 && r - y.radii[j - 1] <= tolerance) {
      ly = y.lengths[j - 1];
    } else if (j == m) {
      ly = y.lengths[m - 1];
    } else {
      const double r0 = j > 0 ? y.radii[j - 1] : 0.0;
      const double l0 = j > 0 ? y.lengths[j - 1] : 0.0;
      const double r1 = y.radii[j], l1 = y.lengths[j];
      // (1 − t) l0 + t l1 is exact at t = 1, so equal radii compare equal lengths.
      const double t = r1 > r0 ? (r - r0) / (r1 - r0) : 1.0;
      ly = (1.0 - t) * l0 + t * l1;
    }
    sum += term(x.lengths[i], ly);
  }
  return sum;
}

double signature_distance(const Signature& x, const Signature& y, RadiusMatching matching) {
  return 0.5 * (signature_distance_directed(x, y, matching) +
                signature_distance_directed(y, x, matching));
}

}  // namespace gics
