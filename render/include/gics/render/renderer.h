// SPDX-License-Identifier: MIT
// gics::render::Renderer: draws a Scene into a framebuffer it is handed (the window's, or an
// offscreen target for screenshots and tests) — one code path for all three. Needs a current
// OpenGL 3.3 core context (context.h, or the viewer's QOpenGLWidget) for its whole life.
#pragma once

#include "gics/render/image.h"
#include "gics/render/layout.h"
#include "gics/render/scene.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <memory>
#include <optional>

namespace gics::render {

/// What lies under a pixel.
struct PickHit {
  std::size_t shape = 0;             ///< index into Scene::shapes
  std::uint32_t face = 0;            ///< face index of that shape
  Eigen::Vector3f barycentric;       ///< of the point in the face (sums to 1)
  Eigen::Vector3f position;          ///< the point, in the shape's coordinates
  std::uint32_t nearest_vertex = 0;  ///< the face's corner nearest to the point
};

/// What the renderer has done so far, for tests and benchmarks of its dirty tracking.
struct RenderStats {
  std::uint64_t buffer_uploads = 0;  ///< vertex/index buffers (re)uploaded
  std::uint64_t programs_built = 0;  ///< GLSL programs compiled and linked
};

struct ExportOptions {
  int width = 1920;
  int height = 1080;
  int supersample = 2;       ///< render at this multiple and average down (1 = off)
  bool transparent = false;  ///< alpha 0 where nothing is drawn
  bool overlays = true;
  /// Multiplies text, panels, line widths and marker sizes (on top of the supersampling):
  /// 1 draws them at their screen size; figure_scale() makes them proportional to the image.
  float scale = 1.0f;
};

/// The scale at which a width×height export reads like a 1280×720 one: sqrt(w·h / (1280·720)),
/// at least 0.5, so an image 4x larger each side has text, lines and markers 4x larger.
float figure_scale(int width, int height);

class Renderer {
 public:
  /// Compiles the programs and uploads the colormaps. Throws RenderError on a shader error
  /// (message: file:line and the driver's text).
  Renderer();
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Draws the scene into `framebuffer` (a GL framebuffer name; 0 is the default) of
  /// width×height pixels, laid out by layout_frame(). `pixel_scale` multiplies line widths,
  /// marker sizes, text and panels (for supersampled exports and high-DPI windows).
  void draw(const Scene& scene, int width, int height, unsigned framebuffer = 0,
            float pixel_scale = 1.0f);

  /// The shape, face and barycentric point under pixel (x, y) of a width×height frame (origin
  /// top left), or nothing over the background.
  std::optional<PickHit> pick(const Scene& scene, int width, int height, int x, int y,
                              float pixel_scale = 1.0f);

  /// Renders the scene offscreen at any size up to the GL limit. Throws RenderError beyond it.
  Image render_image(const Scene& scene, const ExportOptions& options);

  /// Pixel position (origin top left) of a point of shape `shape`, or nothing when behind the eye.
  std::optional<glm::vec2> project(const Scene& scene, int width, int height, std::size_t shape,
                                   const Eigen::Vector3f& point, float pixel_scale = 1.0f) const;

  RenderStats stats() const;

  /// Largest width or height render_image() accepts after supersampling.
  int max_image_size() const;

  /// The 3D viewport of `shape` in a width×height frame drawn at `pixel_scale` (below its
  /// title, beside the panels: layout_frame()).
  static CellRect cell_rect(const Scene& scene, int width, int height, std::size_t shape,
                            float pixel_scale = 1.0f);
  /// View and projection matrices of a shape's cell (the shape centred at the origin and turned
  /// so that its ShapeView::up is +y).
  static glm::mat4 model_view(const Scene& scene, std::size_t shape);
  static glm::mat4 projection(const Scene& scene, std::size_t shape, const CellRect& cell);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gics::render
