// SPDX-License-Identifier: MIT
// What the renderer draws: shapes laid out in a grid of cells, each with its own quantities
// (a per-vertex scalar, curves, point markers, text labels), one scalar style shared by all shapes
// (so one colorbar reads every cell), cameras and overlays. Plain data with version counters: the
// renderer re-uploads a buffer only when its version changed (STYLE.md §11–12).
#pragma once

#include "gics/render/camera.h"
#include "gics/render/colormap.h"

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace gics {
class Mesh;
}

namespace gics::render {

/// Which axis of a mesh's own coordinates points up on screen (OBJ files from graphics are
/// usually +y up; scans and TOSCA/FAUST-style datasets +z).
enum class UpAxis { pos_x, neg_x, pos_y, neg_y, pos_z, neg_z };

/// Parses "+x", "-x", "+y", "-y", "+z", "-z" (the sign may be left out for +); throws
/// InvalidArgument.
UpAxis parse_up_axis(std::string_view text);
std::string_view to_string(UpAxis up);

/// The rotation that turns `up` into +y (the camera's up) in a right-handed frame; for +z it
/// maps (x, y, z) to (x, z, -y), so the front view looks at the mesh's -y side.
Eigen::Matrix3f up_rotation(UpAxis up);

/// The automatic choice when none is given: +y or +z, whichever axis has the widest lowest slab
/// (the vertices within 2% of the extent from its minimum, measured by their bounding-box
/// diagonal). A shape stands on its feet, wide apart (four paws, two feet, a flat base), while
/// its length axis ends in a nose or a tail. +y for spot, bob, the Stanford bunny and armadillo;
/// +z for TOSCA and CGAL's man. Never x and never a negative axis: pass one explicitly.
UpAxis guess_up_axis(const Eigen::MatrixX3f& positions);

/// A polyline drawn as a screen-space ribbon; one colour per point (or one for all).
struct Curve {
  std::vector<Eigen::Vector3f> points;
  std::vector<Rgba> colors;  ///< one per point, or empty to use `color`
  Rgba color{0.9f, 0.1f, 0.1f, 1.0f};
  bool closed = false;
};

/// A point marker (source, best match) drawn as a disc sprite.
struct Marker {
  Eigen::Vector3f position = Eigen::Vector3f::Zero();
  Rgba color{1.0f, 0.2f, 0.1f, 1.0f};
  float size_px = 12.0f;
  /// Drawn beside it by the overlays (a match's rank); a tagged marker on the side facing away
  /// or hidden is listed at its cell's lower edge instead ("hidden: 2, 4 (N)").
  std::string label{};
  int vertex = -1;  ///< the vertex it marks, whose normal says which way it faces (-1: none)
};

/// Text anchored at a point of the shape (a measured path's length at its midpoint), drawn with
/// the overlays over the shape's cell, in a box edged in `color` so it reads on any colormap.
struct Label {
  Eigen::Vector3f position = Eigen::Vector3f::Zero();
  std::string text;
  Rgba color{0.1f, 0.1f, 0.1f, 1.0f};
};

/// One shape and its quantities. Setters bump the version the renderer checks.
class ShapeView {
 public:
  /// Copies the mesh's positions and faces (single precision) and computes vertex normals.
  ShapeView(std::string name, const Mesh& mesh);
  /// From raw arrays: #V×3 positions, #F×3 vertex indices (checked: throws InvalidArgument).
  ShapeView(std::string name, Eigen::MatrixX3f positions,
            Eigen::Matrix<std::uint32_t, -1, 3> faces);

  const std::string& name() const { return name_; }
  std::uint64_t id() const { return id_; }
  const Eigen::MatrixX3f& positions() const { return positions_; }
  const Eigen::MatrixX3f& normals() const { return normals_; }
  const Eigen::Matrix<std::uint32_t, -1, 3>& faces() const { return faces_; }
  Eigen::Vector3f center() const { return center_; }
  float radius() const { return radius_; }  ///< half the bounding-box diagonal

  /// A per-vertex scalar (#V values; +inf marks unreached vertices, drawn in the base colour).
  void set_scalar(std::vector<float> values);
  void clear_scalar();
  const std::vector<float>& scalar() const { return scalar_; }
  bool has_scalar() const { return !scalar_.empty(); }

  void set_curves(std::vector<Curve> curves);
  const std::vector<Curve>& curves() const { return curves_; }
  void set_markers(std::vector<Marker> markers);
  const std::vector<Marker>& markers() const { return markers_; }
  /// Drawn by the overlay pass each frame: nothing is uploaded, so no version.
  void set_labels(std::vector<Label> labels) { labels_ = std::move(labels); }
  const std::vector<Label>& labels() const { return labels_; }

  std::uint64_t scalar_version() const { return scalar_version_; }
  std::uint64_t curves_version() const { return curves_version_; }
  std::uint64_t markers_version() const { return markers_version_; }

  bool visible = true;
  UpAxis up = UpAxis::pos_y;  ///< its axis drawn upward (Renderer::model_view rotates it to +y)
  /// Drawn scaled by this about its centre (the viewer's "normalize scale" sets 1/√area so
  /// shapes of very different sizes share one camera); picking still returns mesh coordinates.
  float display_scale = 1.0f;
  Rgb base_color{0.78f, 0.78f, 0.80f};
  /// 1 opaque; below, the surface's nearest layer is blended over what lies behind it.
  float opacity = 1.0f;

 private:
  void finish_geometry();

  std::string name_;
  std::uint64_t id_;
  Eigen::MatrixX3f positions_;
  Eigen::MatrixX3f normals_;
  Eigen::Matrix<std::uint32_t, -1, 3> faces_;
  Eigen::Vector3f center_ = Eigen::Vector3f::Zero();
  float radius_ = 1.0f;
  std::vector<float> scalar_;
  std::vector<Curve> curves_;
  std::vector<Marker> markers_;
  std::vector<Label> labels_;
  std::uint64_t scalar_version_ = 0, curves_version_ = 0, markers_version_ = 0;
};

/// How scalars are coloured and where isolines are drawn; shared by all shapes.
struct ScalarStyle {
  Colormap colormap = Colormap::viridis;
  float min = 0.0f;    ///< value at the colormap's start
  float max = 1.0f;    ///< value at its end
  bool colors = true;  ///< colour the surface by the scalar (false: base colour, isolines only)
  bool isolines = false;
  float isoline_period = 0.0f;        ///< > 0: lines at every multiple of the period
  std::vector<float> isoline_levels;  ///< used instead of the period when not empty (≤ 128)
  float isoline_width_px = 1.5f;
  Rgb isoline_color{0.05f, 0.05f, 0.05f};
};

/// A signature curve (or any x/y series) for the plot overlay.
struct PlotSeries {
  std::string name;
  std::vector<float> x, y;
  Rgba color{0.1f, 0.3f, 0.9f, 1.0f};
  std::vector<std::size_t> events;  ///< indices marked (split/merge events of a signature)
};

/// A value marked on the plot's x axis in a colour: the radius of an isocontour drawn on the
/// shape, so the plot is the legend of the curves' colours.
struct PlotMark {
  float x = 0.0f;
  Rgba color{0.0f, 0.0f, 0.0f, 1.0f};
};

/// What is drawn in the panels beside the 3D cells (layout.h): colorbar, shape names, text
/// lines, a plot.
struct Overlays {
  bool enabled = true;
  bool colorbar = true;  ///< when any shape has a scalar
  std::string colorbar_label;
  bool shape_labels = true;
  std::vector<std::string> text;  ///< lines at the top left (pick readout, status)
  bool plot = false;
  std::string plot_title, plot_x_label, plot_y_label;
  std::vector<PlotSeries> plot_series;
  std::vector<PlotMark> plot_marks;  ///< e.g. the isocontour radii drawn, in their colours
  std::string plot_marks_label = "isocontours drawn";
  /// The plot's panel and the bottom band (two text lines and the colorbar) keep their place
  /// while empty, so the cells do not move when a pick fills them (the viewer).
  bool reserve_panels = false;
  /// Hints for the person at the window (the "hidden: 2, 4 (N)" line of a cell); exports,
  /// which are read on paper, leave them out.
  bool hints = true;
};

struct Scene {
  std::vector<std::shared_ptr<ShapeView>> shapes;
  int columns = 0;  ///< grid columns; 0: chosen by layout_frame() for the frame
  /// Cells no larger than the shapes' framings need, the grid centred (the viewer and its
  /// exports); false: the cells share out the whole room (gics figure sizes its image by it).
  bool tight_cells = false;
  bool shared_camera = true;  ///< one camera for all cells, else `cell_cameras`
  /// With the shared camera: each cell framed for its own shape (`cell_cameras` hold the
  /// framings), the shared camera's orientation, zoom and pan applied to all (linked views);
  /// false: the shared camera alone, so shapes keep their relative sizes.
  bool frame_each = false;
  Camera camera;
  std::vector<Camera> cell_cameras;  ///< one per shape: its own, or its framing (frame_each)
  /// Each shape's projected aspect at its last fit (fit_all, fit_cell; not reframe): what the
  /// layout sizes the cells by, so turning a camera never moves the cells.
  std::vector<float> layout_aspects;
  ScalarStyle scalar;
  bool flat_shading = false;
  bool wireframe = false;
  float wireframe_width_px = 1.0f;
  Rgb wireframe_color{0.15f, 0.15f, 0.18f};
  float curve_width_px = 3.0f;
  float curve_outline_px = 0.0f;  ///< a dark edge on each side of every curve (0: none)
  Rgba background{1.0f, 1.0f, 1.0f, 1.0f};
  Overlays overlays;

  /// The camera of cell i.
  Camera camera_for(std::size_t cell) const;
  /// Fits the shared camera to every shape (each centred in its cell, turned upright) and each
  /// cell camera to its shape (with the shared orientation when frame_each), for cells of the
  /// given aspect (width / height), or for cells of any aspect when it is 0 (Camera::
  /// fit_points): the framed shapes' projections fill the cell, keeping the orientations.
  void fit_all(float cell_aspect = 0.0f);
  /// Fits cell camera i alone, as fit_all() does (e.g. for a shape just added).
  void fit_cell(std::size_t cell, float cell_aspect = 0.0f);
  /// The aspect the layout gives cell i's shape: layout_aspects[i], else its camera's.
  float layout_aspect(std::size_t cell) const;
  /// After a turn: frames cell i anew for the orientation it now has, keeping the zoom relative
  /// to the fit and the pan (with frame_each, the shared camera's are kept and every cell is
  /// framed anew), so a turned shape that was whole in its cell stays whole.
  void reframe(std::size_t cell);

 private:
  void frame_cell(std::size_t cell, float cell_aspect);  // fit_cell() but for layout_aspects
};

}  // namespace gics::render
