// SPDX-License-Identifier: MIT
// The viewer's one explicit state object (STYLE.md §11, §14): the loaded shapes with their named
// quantities (distance field, heatmap, isocontours, markers), the source, the pinned signatures
// and the parameters. Widgets read it and ask the Session to change it; nothing else holds state.
#pragma once

#include "gics/app/source_view.h"
#include "gics/core/applications/crest_lines.h"
#include "gics/core/applications/curvature.h"
#include "gics/core/applications/soft_map.h"
#include "gics/core/geodesic/exact_solver.h"
#include "gics/core/geodesic/geodesic.h"
#include "gics/core/geodesic/geodesic_path.h"
#include "gics/core/geodesic/source.h"
#include "gics/core/mesh/mesh.h"
#include "gics/core/signature/descriptors.h"
#include "gics/core/signature/sampled_map.h"
#include "gics/core/signature/signature.h"
#include "gics/render/scene.h"

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace gics::viewer {

/// What the parameters dock edits. Signature-side fields invalidate descriptors and the source's
/// field; style-side fields only restyle.
struct ViewerParams {
  // computation
  int samples = 100;               ///< n, radii per signature
  double sampling_exponent = 4.0;  ///< f(x) = x^p (the paper's x, x², x⁴ are 1, 2, 4)
  double ls = 2.0;                 ///< l_s, the sampling domain [0, l_s]
  Method method = Method::heat;    ///< geodesic method of fields and descriptors
  bool normalized = false;         ///< radii and lengths divided by d_max
  double cone_radius = 0.0;        ///< the cone model below this many mean edges; 0 = off
  bool snap_to_vertex = true;      ///< a click picks the nearest vertex, else the surface point
  bool snap_sketch = false;        ///< sketch points joined by exact geodesics, not edge paths
  int best_matches = 5;            ///< markers on each shape at the k smallest D_GICS
  // style
  render::Colormap colormap = render::Colormap::viridis;      ///< heatmap and distance field
  render::Colormap curve_colormap = render::Colormap::magma;  ///< isocontours by radius
  bool auto_range = true;  ///< range [0, largest finite value] over all shapes
  float range_min = 0.0f;  ///< used when !auto_range
  float range_max = 1.0f;  ///< used when !auto_range
  int isocontour_count = app::kDefaultIsocontours;  ///< curves drawn (app::spread_radii), 0 none
  float isoline_width_px = 1.5f;                    ///< shader isolines on the distance field
  float curve_width_px = 2.5f;                      ///< geometric isocontours
  // layers
  bool show_heatmap = true;        ///< D_GICS on every shape (else the source's distance field)
  bool show_isolines = true;       ///< shader isolines at the signature radii (distance field)
  bool show_curves = true;         ///< geometric isocontours on the source shape
  bool show_markers = true;        ///< source and best-match markers
  bool show_overlays = true;       ///< colorbar, labels and readout drawn in the viewport
  bool show_plot_overlay = false;  ///< the signature plot drawn in the viewport too
  bool wireframe = false;
  // crest lines (View → Crest lines)
  bool show_crest_lines = false;  ///< ridges and valleys of every shape, and curve matching
  double crest_threshold = 1.0;   ///< minimum strength ∫|k| ds (CrestLineOptions::threshold)
  double crest_min_length = 0.0;  ///< mesh units; 0: five mean edge lengths
  int crest_types = 0;            ///< 0: ridges and valleys, 1: ridges, 2: valleys

  SignatureOptions signature_options() const;
  CrestLineOptions crest_options() const;
  /// Whether a change from `other` to this needs new crest lines (or their signatures).
  bool crest_differs(const ViewerParams& other) const;
  /// Whether a change from `other` to this needs new fields, signatures and descriptors.
  bool computation_differs(const ViewerParams& other) const;
};

/// Where a shape's all-vertex descriptors are. `awaiting`: exact descriptors, whose cost is being
/// estimated or waits for the user's go (Session::confirm_exact_descriptors).
enum class DescriptorStatus { missing, awaiting, queued, computing, ready, cancelled, failed };
const char* to_string(DescriptorStatus status);

/// "12 s", "4 min", "2 h 10 min": a duration as an estimate reads.
std::string format_duration(double seconds);

/// Descriptor sets each shape keeps in memory for earlier parameters.
constexpr std::size_t kDescriptorMemo = 4;

/// A shape's descriptors for one set of parameters: all vertices', or its samples'.
struct DescriptorMemo {
  std::string key;  ///< Session::descriptor_key()
  std::shared_ptr<const Descriptors> all;
  std::shared_ptr<const SampledTarget> sampled;
};

/// One loaded shape and its quantities.
struct ViewerShape {
  std::string path;  ///< the file it came from
  std::shared_ptr<const Mesh> mesh;
  std::shared_ptr<const GeodesicSolver> solver;  ///< for ViewerParams::method
  /// For geodesic paths (measurements, snapped sketches), whatever the method: the shape's own
  /// solver when the method is exact, else built by the first path job (off the UI thread).
  std::shared_ptr<const ExactSolver> exact_solver;
  std::shared_ptr<render::ShapeView> view;  ///< what the renderer draws
  DescriptorStatus descriptor_status = DescriptorStatus::missing;
  std::shared_ptr<const Descriptors> descriptors;  ///< null unless ready: nothing partial
  /// Instead of `descriptors` on big shapes (Session::map_samples_of()): farthest-point samples
  /// and their descriptors. The heatmap is interpolated from them at once and refined in the
  /// background. While the samples compute it holds a coarser first sampling (nested in the
  /// final one), so a heatmap shows early; sampled_final says which.
  std::shared_ptr<const SampledTarget> sampled;
  bool sampled_final = false;
  std::string descriptor_error;
  double descriptor_fraction = 0.0;       ///< of the running job
  double descriptor_seconds_left = -1.0;  ///< its estimate (< 0: not known yet)
  /// Descriptors of earlier options, by cache key, so that going back to them is instant (the
  /// last kDescriptorMemo sets, the current one included).
  std::vector<DescriptorMemo> descriptor_memo;
  Eigen::VectorXd heatmap;  ///< D_GICS from the source to every vertex; empty when not known
  /// The best matches on the heatmap (ViewerParams::best_matches of them, spread apart), best
  /// first: what the markers show and the Matches table lists.
  std::vector<app::Match> matches;
  /// false while a sampled heatmap is interpolated only (its refinement runs or waits)
  bool heatmap_refined = true;
  std::uint64_t heatmap_token = 0;  ///< bumped with each new heatmap (refinements carry it)
  bool heatmap_refining = false;    ///< a refinement of this heatmap is running
  /// Per-vertex values imported from a file (File → Import vertex values), shown instead of
  /// the heatmaps while Session::show_imported(); empty: none.
  Eigen::VectorXd imported;
  std::string imported_name;  ///< the file's name, for the colorbar
  /// Crest lines and the signature of each (the line as the source); null until the whole
  /// background job is done: nothing partial.
  std::shared_ptr<const CrestLines> crest_lines;
  /// Principal curvatures and normals for the hover readout, computed on first use.
  mutable std::shared_ptr<const Curvature> curvature;
  std::vector<Signature> crest_signatures;
  Eigen::VectorXd crest_distances;  ///< D_GICS from the curve query to each line; empty: none
  int crest_best = -1;              ///< the nearest line (not the query itself), or -1

  std::uint64_t id() const { return view->id(); }
  const std::string& name() const { return view->name(); }
  /// Whether the descriptors (all-vertex or the final samples') are there.
  bool has_descriptors() const { return descriptors || (sampled && sampled_final); }
};

/// A signature kept in the plot (the current source's, or a pinned one).
struct PlottedSignature {
  std::string label;  ///< e.g. "spot v:1000"
  Signature signature;
  render::Rgba color;
};

/// The current source and what it gives.
struct SourceState {
  std::uint64_t shape_id = 0;  ///< ShapeView id of the shape it lies on
  Source source;
  std::string label;          ///< "spot v:1000", "bob f:12:0.2,0.3", "spot polyline (7 points)"
  std::optional<int> vertex;  ///< when the source is a single vertex
  Eigen::VectorXd field;      ///< #V geodesic distances on the source shape
  Signature signature;
  std::vector<double> contour_radii;         ///< the isocontours' radii, in mesh units
  std::vector<render::Curve> curves;         ///< isocontours at contour_radii, then the source's
  std::size_t contour_curves = 0;            ///< the leading curves that are isocontours
  std::vector<render::PlotMark> plot_marks;  ///< contour_radii on the plot, in their colours
  std::vector<render::Marker> markers;       ///< the source's own markers
};

/// The curve whose signature is compared with every crest line: a crest line clicked on, or
/// the sketched polyline that became the source.
struct CurveQuery {
  std::uint64_t shape_id = 0;
  int line = -1;  ///< crest line index on that shape; -1: a sketched polyline
  std::string label;
  Signature signature;
};

/// Soft map mode: the soft map of one shape onto another, and the source vertex whose
/// distribution the target shows.
struct SoftMapState {
  std::uint64_t source_id = 0;
  std::uint64_t target_id = 0;
  std::shared_ptr<const SoftMap> map;  ///< null while computing
  int vertex = -1;                     ///< the clicked source vertex; -1: none yet
};

/// A polyline being sketched with shift-clicks.
struct SketchState {
  std::uint64_t shape_id = 0;
  std::vector<SurfacePoint> clicks;  ///< the points clicked, in order
  /// ViewerParams::snap_sketch: paths[i] is the exact geodesic clicks[i] → clicks[i + 1], none
  /// while it is computed (the edge path stands in meanwhile); empty when not snapped.
  std::vector<std::optional<GeodesicPath>> paths;
  bool finish_requested = false;  ///< Enter was pressed while paths were computing
};

/// A geodesic measured in measure mode: the exact shortest path between two clicked points.
struct Measurement {
  std::uint64_t id = 0;  ///< unique; its place in the undo order (Session::undo)
  std::uint64_t shape_id = 0;
  SurfacePoint a, b;                       ///< the points clicked, A first
  double straight = 0.0;                   ///< |A − B|, in the mesh's units
  bool done = false;                       ///< false while its exact solve waits or runs
  GeodesicPath path;                       ///< when done: A → B (empty: B is on another piece)
  std::vector<Eigen::Vector3d> positions;  ///< the path's points in space (path_positions)
};

/// Measure mode's first click, waiting for the second.
struct MeasureStart {
  std::uint64_t shape_id = 0;
  SurfacePoint a;
};

struct AppState {
  std::vector<ViewerShape> shapes;
  std::optional<SourceState> source;
  std::vector<PlottedSignature> pinned;
  std::optional<SketchState> sketch;
  std::optional<CurveQuery> curve_query;
  std::optional<SoftMapState> soft_map;
  std::vector<Measurement> measurements;  ///< oldest first, those computing included
  std::optional<MeasureStart> measure_start;
  ViewerParams params;
  render::Scene scene;
  float heatmap_max = 0.0f;  ///< largest finite D_GICS over all shapes (auto range)

  /// Index of the shape with this id, or nothing.
  std::optional<std::size_t> index_of(std::uint64_t shape_id) const;
};

}  // namespace gics::viewer
