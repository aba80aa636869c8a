// SPDX-License-Identifier: MIT
// The Geodesic Iso-Curve Signature (Gehre, Bommes, Kobbelt 2016, §4; METHOD.md "GICS"):
// isocontour lengths of a source's distance field at n radii r_i = f(i·δ)·d_max/f(l_s).
#pragma once

#include "gics/core/geodesic/geodesic.h"
#include "gics/core/mesh/mesh.h"

#include <Eigen/Core>

#include <functional>
#include <string>
#include <string_view>

namespace gics {

/// The radius sampling function f on [0, l_s]: x^p (the paper's x, x², x⁴), or any
/// strictly increasing function with f(0) = 0.
struct Sampling {
  double exponent = 4.0;                   ///< f(x) = x^exponent when `function` is empty
  std::function<double(double)> function;  ///< a user-given monotone f, overrides exponent
  std::string name = "x4";                 ///< for reports and cache keys

  static Sampling power(double p);
  static Sampling custom(std::function<double(double)> f, std::string name);
  double operator()(double x) const;
};

/// A sampling by name: "x", "x2", "x4" or "pow:P" (f(x) = x^P, P > 0). Throws InvalidArgument
/// ("sampling: unknown function 'x3' ...").
Sampling parse_sampling(std::string_view name);

/// The cone radius of the "r" variants (gics:x4r, --cone-radius without a value), in mean edge
/// lengths: the one chosen on the remeshed-TOSCA study (docs/RESULTS.md §8).
inline constexpr double kDefaultConeRadius = 1.0;

struct SignatureOptions {
  /// The largest n accepted: a thousand times the paper's 100, far above any use, and small
  /// enough that n radii of every vertex of a large mesh are not asked for by a typo.
  static constexpr int kMaxSamples = 100'000;
  int samples = 100;        ///< n, the number of radii, 1 to kMaxSamples
  double ls = 2.0;          ///< l_s, the sampling domain [0, l_s]
  Sampling sampling = {};   ///< f, x⁴ by default
  bool normalized = false;  ///< radii and lengths divided by d_max: scale invariant (off in
                            ///< the paper, whose lengths are absolute)
  bool components = true;   ///< also count the components at each radius
  /// The cone model of the source's star (issue 19; 0 = off, the paper's GICS): at radii below
  /// cone_radius mean edge lengths of the mesh, the length is θ·r, θ the source's cone angle
  /// (source_cone_angle), instead of the level-set polygon of the field. θ·r is the exact
  /// isocurve length of the polyhedral surface inside the source's star; the polygon of a
  /// field's vertex values there is a chord polygon of the triangulation (and, for heat
  /// geodesics, of the smoothed field), which changes when the shape is remeshed. Polylines
  /// and sets have no cone and keep the field's lengths (source_signature()).
  double cone_radius = 0.0;
};

/// Whether two option sets give the same signatures (n, l_s, f by name, normalization, cone).
bool same_signature_options(const SignatureOptions& a, const SignatureOptions& b);

/// The cone angle of a point source: a vertex's angle sum (2π on a flat interior vertex, the
/// sector's angle on the boundary), 2π at a point inside a face or on an interior edge, π on a
/// boundary edge. 0 for polylines and sets of several elements, which have no cone.
double source_cone_angle(const Mesh& mesh, const Source& source);

/// The #V angle sums of the vertices (sums of their corner angles).
Eigen::VectorXd vertex_angle_sums(const Mesh& mesh);

/// A signature: radii, lengths l(r_i), component counts c(r_i) and d_max of one source.
struct Signature {
  Eigen::VectorXd radii;       ///< n, ascending, r_n = d_max (= 1 when normalized)
  Eigen::VectorXd lengths;     ///< n
  Eigen::VectorXi components;  ///< n, or empty when not counted
  double dmax = 0.0;           ///< largest finite distance of the field
};

/// The n radii for a given d_max. Throws InvalidArgument on n < 1 or above kMaxSamples (checked
/// before anything is allocated), l_s <= 0, or an f that is not increasing or has f(l_s) <= 0.
Eigen::VectorXd signature_radii(double dmax, const SignatureOptions& options = {});

/// The signature of a distance field (#V values). `cone_angle` is the source's
/// (source_cone_angle), read only when options.cone_radius > 0 (source_signature() finds it).
/// Throws InvalidArgument when the field has no positive finite value, and for a cone model
/// without a positive cone angle.
Signature signature(const Mesh& mesh, const Eigen::VectorXd& field,
                    const SignatureOptions& options = {}, double cone_angle = 0.0);

/// The signature of `source`'s field: signature() with the source's cone angle, and without the
/// cone model for sources that have none (polylines and sets: their level sets near the source
/// are not circles). The one rule the library, the CLI, the viewer and Python share.
Signature source_signature(const Mesh& mesh, const Eigen::VectorXd& field, const Source& source,
                           const SignatureOptions& options = {});

/// Solves the source's field with `solver`, then source_signature().
Signature signature(const GeodesicSolver& solver, const Source& source,
                    const SignatureOptions& options = {});

/// Where y's lengths are read when compared with x's sample i.
enum class RadiusMatching {
  /// At x's radius r_i, linearly interpolated between y's radii (l̃_y(0) = 0), for i up to
  /// i_max = max{i : r_i <= min(d_max(x), d_max(y))}: the paper's §4.3 and METHOD.md.
  absolute,
  /// At y's own sample i (the same fraction of each signature's d_max); needs equal n. Two
  /// spheres of radii R and 2R then give exactly (n − 1)/3, the "33" quoted in METHOD.md.
  relative,
};

/// D_g(x, y) of METHOD.md: the sum of |l_x − l̃_y| / |l_x + l̃_y| over the compared samples,
/// 0/0 terms skipped. Throws InvalidArgument for `relative` with different sample counts.
double signature_distance_directed(const Signature& x, const Signature& y,
                                   RadiusMatching matching = RadiusMatching::absolute);

/// D_GICS(x, y) = (D_g(x, y) + D_g(y, x)) / 2: symmetric, zero for identical signatures.
double signature_distance(const Signature& x, const Signature& y,
                          RadiusMatching matching = RadiusMatching::absolute);

}  // namespace gics
