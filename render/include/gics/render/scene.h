// SPDX-License-Identifier: MIT
// What the renderer draws: shapes laid out in a grid of cells, each with its own quantities
// (a per-vertex scalar, curves, point markers), one scalar style shared by all shapes (so one
// colorbar reads every cell), cameras and overlays. Plain data with version counters: the
// renderer re-uploads a buffer only when its version changed (STYLE.md §11–12).
#pragma once

#include "gics/render/camera.h"
#include "gics/render/colormap.h"

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace gics {
class Mesh;
}

namespace gics::render {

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

  std::uint64_t scalar_version() const { return scalar_version_; }
  std::uint64_t curves_version() const { return curves_version_; }
  std::uint64_t markers_version() const { return markers_version_; }

  bool visible = true;
  Rgb base_color{0.78f, 0.78f, 0.80f};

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

/// What is drawn over the 3D cells: colorbar, shape names, text lines, a plot.
struct Overlays {
  bool enabled = true;
  bool colorbar = true;  ///< when any shape has a scalar
  std::string colorbar_label;
  bool shape_labels = true;
  std::vector<std::string> text;  ///< lines at the top left (pick readout, status)
  bool plot = false;
  std::string plot_title, plot_x_label, plot_y_label;
  std::vector<PlotSeries> plot_series;
};

struct Scene {
  std::vector<std::shared_ptr<ShapeView>> shapes;
  int columns = 0;            ///< grid columns; 0 picks ceil(sqrt(#shapes))
  bool shared_camera = true;  ///< one camera for all cells, else `cell_cameras`
  Camera camera;
  std::vector<Camera> cell_cameras;  ///< one per shape when !shared_camera
  ScalarStyle scalar;
  bool flat_shading = false;
  bool wireframe = false;
  float wireframe_width_px = 1.0f;
  Rgb wireframe_color{0.15f, 0.15f, 0.18f};
  float curve_width_px = 3.0f;
  Rgba background{1.0f, 1.0f, 1.0f, 1.0f};
  Overlays overlays;

  /// The camera of cell i.
  const Camera& camera_for(std::size_t cell) const;
  /// Fits the shared camera to the largest shape and each cell camera to its shape, for cells
  /// of the given aspect (width / height).
  void fit_all(float cell_aspect = 1.0f);
  /// Number of (columns, rows) of the grid for the current shapes.
  std::pair<int, int> grid() const;
};

}  // namespace gics::render
