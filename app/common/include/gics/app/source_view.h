// SPDX-License-Identifier: MIT
// What a picked source shows, assembled from core results into render quantities: shared by
// `gics render` and `gics-viewer` so both draw the same scene (DESIGN.md §2: neither
// re-implements a formula; this is only the translation into curves, markers and plots).
#pragma once

#include "gics/core/geodesic/exact_solver.h"
#include "gics/core/geodesic/geodesic.h"
#include "gics/core/geodesic/source.h"
#include "gics/core/signature/signature.h"
#include "gics/render/scene.h"

#include <Eigen/Core>

#include <optional>
#include <span>
#include <string>
#include <vector>

namespace gics::app {

/// The geometric isocontours {field = r} for every r of `radii`, as render curves coloured by
/// radius through `colormap` (the first radius at its start, the last at its end).
std::vector<render::Curve> isocontour_curves(const Mesh& mesh, const Eigen::VectorXd& field,
                                             std::span<const double> radii,
                                             render::Colormap colormap = render::Colormap::turbo);

/// A source's field as the scene draws it: the vertex distances and, when the solver is an
/// ExactSolver, the solve's windows, so that its isocontours lie on the exact level set.
struct DrawnField {
  Eigen::VectorXd values;           ///< #V distances (+inf unreached)
  std::optional<ExactField> exact;  ///< set for an ExactSolver
};
DrawnField solve_drawn_field(const GeodesicSolver& solver, const Source& source);

/// isocontour_curves of a drawn field; for an exact one on the exact level set
/// (exact_isocontours with kExactCurveSubdivisions segments per face).
constexpr int kExactCurveSubdivisions = 4;
std::vector<render::Curve> isocontour_curves(const Mesh& mesh, const DrawnField& field,
                                             std::span<const double> radii,
                                             render::Colormap colormap = render::Colormap::turbo);

/// Markers at the source's points: its vertices and surface points, and the two ends of each
/// of its polylines.
/// Marker colours: bright fills (the rings of the marker shader make them stand out on any
/// colormap), the source red-orange, the best matches yellow.
constexpr render::Rgba kSourceMarkerColor{1.0f, 0.3f, 0.1f, 1.0f};
constexpr render::Rgba kMatchMarkerColor{1.0f, 0.88f, 0.1f, 1.0f};

std::vector<render::Marker> source_markers(const Mesh& mesh, const Source& source,
                                           render::Rgba color = kSourceMarkerColor);

/// How many isocontours a picture shows by default: enough to read the field's shape, few
/// enough that neighbours stay apart on screen.
constexpr int kDefaultIsocontours = 14;

/// `count` of the signature's `radii`, spread evenly in radius (the one nearest to each of
/// r_max·k/count, k = 1..count, without repeats), ascending: with x⁴ sampling most radii lie
/// near the source, and drawing all of them merges them into a solid patch. count ≤ 0 or at
/// least radii.size() keeps them all.
std::vector<double> spread_radii(std::span<const double> radii, int count);

/// Everything a pick shows on the shape it was made on.
struct SourceView {
  Eigen::VectorXd field;                     ///< #V geodesic distances (+inf unreached)
  Signature signature;                       ///< with component counts
  std::vector<double> contour_radii;         ///< the radii drawn, in mesh units
  std::vector<render::Curve> curves;         ///< isocontours at contour_radii, coloured by radius
  std::vector<render::PlotMark> plot_marks;  ///< contour_radii in the plot's units and colours
  std::vector<render::Marker> markers;       ///< the source itself
};

/// Solves the source's field, its signature and the isocontour curves at `isocontours` of the
/// signature's radii (spread_radii; 0 or less: all of them), on the exact level set when the
/// solver is an ExactSolver. Throws what the solver and signature() throw (InvalidArgument on a
/// bad source).
SourceView compute_source_view(const Mesh& mesh, const GeodesicSolver& solver, const Source& source,
                               const SignatureOptions& options = {},
                               int isocontours = kDefaultIsocontours);

/// The mean unit normal of the surface at the source's points (vertex normals, area-weighted),
/// for a camera that faces the source; zero when undefined.
Eigen::Vector3d source_normal(const Mesh& mesh, const Source& source);

/// Axis labels of the signature plot, with the mesh's unit or d_max.
std::string radius_axis_label(bool normalized);
std::string length_axis_label(bool normalized);

/// A signature as a plot series: x = radii, y = lengths; events at the samples where the
/// component count changes (the contour splits or merges).
render::PlotSeries signature_series(const Signature& signature, std::string name,
                                    render::Rgba color = {0.1f, 0.3f, 0.9f, 1.0f});

/// A best match: a vertex and its distance (D_GICS) to the source.
struct Match {
  int vertex = -1;
  double distance = 0.0;
};

/// The k best matches, best first: the smallest finite distances, each at least `separation`
/// (mesh units, straight line) from every better one, so that the best vertex's neighbours do
/// not crowd out the next region; separation 0 gives the k smallest distances.
std::vector<Match> best_matches(const Mesh& mesh, const Eigen::VectorXd& distances, int k,
                                double separation = 0.0);

/// The separation the viewer and `gics render` use: 5% of the mesh's bounding-box diagonal.
double match_separation(const Mesh& mesh);

/// Markers at `matches`, tagged with their ranks (1 = best) and vertices; the best larger.
std::vector<render::Marker> match_markers(const Mesh& mesh, const std::vector<Match>& matches,
                                          render::Rgba color = kMatchMarkerColor);

/// match_markers(best_matches(mesh, distances, k, match_separation(mesh))).
std::vector<render::Marker> best_match_markers(const Mesh& mesh, const Eigen::VectorXd& distances,
                                               int k = 1, render::Rgba color = kMatchMarkerColor);

/// Single-precision copy (infinities kept) for ShapeView::set_scalar.
std::vector<float> to_float(const Eigen::VectorXd& values);

/// The largest finite value of several fields (0 when none), for one shared colour range.
double finite_max(std::span<const Eigen::VectorXd> fields);

}  // namespace gics::app
