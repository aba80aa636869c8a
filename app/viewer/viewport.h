// SPDX-License-Identifier: MIT
// The 3D viewport: one QOpenGLWidget that draws the Session's scene through gics::render into
// Qt's framebuffer. Mouse: left-drag rotates (turntable, or trackball), right- or middle-drag
// pans, the wheel zooms; a click picks the source, shift-click adds a sketch point, a
// double-click or Enter finishes the sketch, Backspace undoes its last point; in measure mode a
// click gives a measurement's A, then its B.
#pragma once

#include "gics/render/renderer.h"

#include <QOpenGLWidget>
#include <QPoint>
#include <QTimer>

#include <memory>
#include <optional>
#include <vector>

namespace gics::viewer {

class Session;

class Viewport : public QOpenGLWidget {
  Q_OBJECT

 public:
  /// Asks Qt for the context gics::render needs (OpenGL 3.3 core, depth and alpha): call before
  /// the QApplication exists (gics-viewer's main and the tests that show a window).
  static void request_gl_format();
  explicit Viewport(Session& session, QWidget* parent = nullptr);
  ~Viewport() override;

  void set_trackball(bool on) { trackball_ = on; }
  /// Sketch mode: plain clicks add polyline points too (as shift-clicks always do).
  void set_sketch_mode(bool on) { sketch_mode_ = on; }
  /// Measure mode: plain clicks are a measurement's A, then its B (shift-clicks still sketch).
  void set_measure_mode(bool on) { measure_mode_ = on; }
  bool measure_mode() const { return measure_mode_; }
  bool trackball() const { return trackball_; }

  /// Frame size in device pixels (what the renderer draws and picks in).
  int frame_width() const;
  int frame_height() const;
  /// What lies under widget pixel (x, y), in logical (widget) coordinates.
  std::optional<render::PickHit> pick_at(QPoint widget_pos);
  /// Widget position of a point of shape `shape` (for tests and scripts), or nothing.
  std::optional<QPoint> project(std::size_t shape, const Eigen::Vector3f& point) const;
  /// Renders the scene offscreen (screenshots). Throws gics::Error.
  render::Image render_image(const render::ExportOptions& options);
  /// Whether GL is up (initializeGL ran and the renderer was created).
  bool ready() const { return renderer_ != nullptr; }
  /// Buffers uploaded and programs built so far (tests of the dirty tracking).
  render::RenderStats render_stats() const {
    return renderer_ ? renderer_->stats() : render::RenderStats{};
  }
  QString gl_error() const { return gl_error_; }
  /// Frame timing (gics-viewer --log): each paint then waits for the GPU (glFinish) and its
  /// milliseconds are kept in frame_ms().
  void set_frame_timing(bool on) { frame_timing_ = on; }
  const std::vector<double>& frame_ms() const { return frame_ms_; }

 signals:
  /// A short message for the status bar (e.g. a sketch click that missed every shape).
  void status(const QString& text);
  void hovered(const QString& readout);
  void gl_failed(const QString& message);

 protected:
  void initializeGL() override;
  void paintGL() override;
  void resizeEvent(QResizeEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void mouseDoubleClickEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void keyPressEvent(QKeyEvent* event) override;
  void leaveEvent(QEvent* event) override;

 private:
  render::Camera& camera_at(QPoint widget_pos);  // the camera of the cell pressed (drag_cell_)
  std::size_t cell_at(QPoint widget_pos) const;
  glm::vec2 cell_coords(QPoint widget_pos) const;  // [-1, 1]² in the cell under the press
  void release_gl();
  void hover();

  Session& session_;
  std::unique_ptr<render::Renderer> renderer_;
  QString gl_error_;
  bool trackball_ = false;
  bool sketch_mode_ = false;
  bool measure_mode_ = false;
  QPoint press_pos_, last_pos_;
  Qt::MouseButton button_ = Qt::NoButton;
  bool dragged_ = false;
  std::size_t drag_cell_ = 0;
  QTimer hover_timer_;  // coalesces hover picks to one per frame
  QPoint hover_pos_;
  bool frame_timing_ = false;
  std::vector<double> frame_ms_;
};

}  // namespace gics::viewer
