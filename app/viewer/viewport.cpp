// SPDX-License-Identifier: MIT
#include "viewport.h"

#include "session.h"

#include "gics/render/context.h"

#include <QElapsedTimer>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <QSurfaceFormat>
#include <QWheelEvent>

#include <cmath>

namespace gics::viewer {
namespace {

constexpr int kClickSlopPx = 3;  // a press that moves less than this is a click
constexpr float kRadiansPerPixel = 0.008f;

}  // namespace

Viewport::Viewport(Session& session, QWidget* parent) : QOpenGLWidget(parent), session_(session) {
  setMouseTracking(true);
  setFocusPolicy(Qt::StrongFocus);
  setMinimumSize(320, 240);
  connect(&session_, &Session::changed, this, qOverload<>(&QWidget::update));
  hover_timer_.setSingleShot(true);
  hover_timer_.setInterval(16);
  connect(&hover_timer_, &QTimer::timeout, this, &Viewport::hover);
}

void Viewport::hover() {
  if (auto hit = pick_at(hover_pos_))
    emit hovered(session_.readout(hit->shape, static_cast<int>(hit->nearest_vertex),
                                  static_cast<int>(hit->face)));
  else
    emit hovered(QString());
}

Viewport::~Viewport() {
  // ~QOpenGLWidget destroys the context after this body: without the disconnect its
  // aboutToBeDestroyed would call release_gl on an object that is no longer a Viewport.
  if (QOpenGLContext* gl = context())
    disconnect(gl, &QOpenGLContext::aboutToBeDestroyed, this, &Viewport::release_gl);
  release_gl();
}

void Viewport::release_gl() {
  if (!renderer_) return;
  makeCurrent();
  renderer_.reset();  // GL objects die with their context current
  doneCurrent();
}

void Viewport::initializeGL() {
  connect(context(), &QOpenGLContext::aboutToBeDestroyed, this, &Viewport::release_gl,
          Qt::UniqueConnection);
  try {
    renderer_ = std::make_unique<render::Renderer>();
  } catch (const std::exception& e) {
    gl_error_ = QString("OpenGL 3.3 renderer unavailable: %1").arg(e.what());
    emit gl_failed(gl_error_);
  }
}

void Viewport::request_gl_format() {
  QSurfaceFormat format;
  format.setVersion(3, 3);
  format.setProfile(QSurfaceFormat::CoreProfile);
  format.setDepthBufferSize(24);
  format.setAlphaBufferSize(8);
  QSurfaceFormat::setDefaultFormat(format);
}

int Viewport::frame_width() const {
  return static_cast<int>(std::lround(width() * devicePixelRatioF()));
}
int Viewport::frame_height() const {
  return static_cast<int>(std::lround(height() * devicePixelRatioF()));
}

void Viewport::resizeEvent(QResizeEvent* event) {
  session_.set_frame_size(frame_width(), frame_height(), static_cast<float>(devicePixelRatioF()));
  QOpenGLWidget::resizeEvent(event);
}

void Viewport::paintGL() {
  if (!renderer_) return;
  try {
    QElapsedTimer timer;
    timer.start();
    renderer_->draw(session_.scene(), frame_width(), frame_height(), defaultFramebufferObject(),
                    static_cast<float>(devicePixelRatioF()));
    if (frame_timing_) {
      context()->functions()->glFinish();
      frame_ms_.push_back(static_cast<double>(timer.nsecsElapsed()) * 1e-6);
    }
  } catch (const std::exception& e) {
    gl_error_ = e.what();
    emit gl_failed(gl_error_);
  }
}

std::optional<render::PickHit> Viewport::pick_at(QPoint p) {
  if (!renderer_ || session_.scene().shapes.empty()) return std::nullopt;
  const double s = devicePixelRatioF();
  makeCurrent();
  std::optional<render::PickHit> hit;
  try {
    hit = renderer_->pick(session_.scene(), frame_width(), frame_height(),
                          static_cast<int>(p.x() * s), static_cast<int>(p.y() * s),
                          static_cast<float>(s));
  } catch (const std::exception& e) {  // e.g. no memory for the pick buffer: report, go on
    emit gl_failed(QString("picking failed: %1").arg(e.what()));
  }
  doneCurrent();
  return hit;
}

std::optional<QPoint> Viewport::project(std::size_t shape, const Eigen::Vector3f& point) const {
  if (!renderer_ || shape >= session_.scene().shapes.size()) return std::nullopt;
  const double s = devicePixelRatioF();
  const auto px = renderer_->project(session_.scene(), frame_width(), frame_height(), shape, point,
                                     static_cast<float>(s));
  if (!px) return std::nullopt;
  return QPoint(static_cast<int>(std::floor(px->x / s)), static_cast<int>(std::floor(px->y / s)));
}

render::Image Viewport::render_image(const render::ExportOptions& options) {
  if (!renderer_)
    throw render::RenderError(gl_error_.isEmpty() ? "no OpenGL context yet"
                                                  : gl_error_.toStdString());
  makeCurrent();
  struct Done {
    Viewport* v;
    ~Done() { v->doneCurrent(); }
  } done{this};
  // A figure has no empty panels: the places the window keeps for a plot or a colorbar still
  // to come go to the shapes (the grid re-flows for the image's aspect, same order, cameras).
  render::Scene scene = session_.scene();
  scene.overlays.reserve_panels = false;
  scene.overlays.hints = false;  // "hidden: 2, 4 (N)" is for the window, not the page
  return renderer_->render_image(scene, options);
}

render::Camera& Viewport::camera_at(QPoint) {
  render::Scene& scene = session_.scene();
  if (scene.shared_camera || scene.shapes.empty()) return scene.camera;
  scene.cell_cameras.resize(scene.shapes.size(), scene.camera);
  return scene.cell_cameras[std::min(drag_cell_, scene.shapes.size() - 1)];
}

glm::vec2 Viewport::cell_coords(QPoint p) const {
  const render::Scene& scene = session_.scene();
  const double s = devicePixelRatioF();
  render::CellRect r{0, 0, frame_width(), frame_height()};
  if (!scene.shapes.empty())
    r = render::Renderer::cell_rect(scene, frame_width(), frame_height(), drag_cell_,
                                    static_cast<float>(s));
  const float x = static_cast<float>((p.x() * s - r.x) / std::max(1, r.width));
  const float y = static_cast<float>((p.y() * s - r.y) / std::max(1, r.height));
  return {2.0f * x - 1.0f, 1.0f - 2.0f * y};
}

std::size_t Viewport::cell_at(QPoint p) const {
  const render::Scene& scene = session_.scene();
  const double s = devicePixelRatioF(), x = p.x() * s, y = p.y() * s;
  const render::FrameLayout layout =
      render::layout_frame(scene, frame_width(), frame_height(), static_cast<float>(s));
  for (std::size_t i = 0; i < layout.cells.size(); ++i) {
    const render::CellRect& r = layout.cells[i];
    if (x >= r.x && x < r.x + r.width && y >= r.y && y < r.y + r.height) return i;
  }
  return 0;
}

void Viewport::mousePressEvent(QMouseEvent* event) {
  press_pos_ = last_pos_ = event->position().toPoint();
  button_ = event->button();
  dragged_ = false;
  drag_cell_ = cell_at(press_pos_);
}

void Viewport::mouseMoveEvent(QMouseEvent* event) {
  const QPoint pos = event->position().toPoint();
  if (button_ == Qt::NoButton) {  // hover readout, at most one pick a frame
    hover_pos_ = pos;
    if (!hover_timer_.isActive()) hover_timer_.start();
    return;
  }
  if (!dragged_ && (pos - press_pos_).manhattanLength() < kClickSlopPx) return;
  dragged_ = true;
  const QPoint d = pos - last_pos_;
  render::Camera& camera = camera_at(press_pos_);
  if (button_ == Qt::LeftButton && !(event->modifiers() & Qt::ShiftModifier)) {
    if (trackball_)
      camera.trackball(cell_coords(last_pos_), cell_coords(pos));
    else
      camera.turntable(-kRadiansPerPixel * static_cast<float>(d.x()),
                       kRadiansPerPixel * static_cast<float>(d.y()));
  } else if (button_ == Qt::RightButton || button_ == Qt::MiddleButton) {
    const double dpr = devicePixelRatioF();
    const render::CellRect cell = render::Renderer::cell_rect(
        session_.scene(), frame_width(), frame_height(), drag_cell_, static_cast<float>(dpr));
    const float cell_h = static_cast<float>(std::max(1.0, cell.height / dpr));
    camera.pan({static_cast<float>(d.x()) / cell_h, -static_cast<float>(d.y()) / cell_h});
  }
  last_pos_ = pos;
  update();
}

void Viewport::mouseReleaseEvent(QMouseEvent* event) {
  const bool click = !dragged_ && event->button() == Qt::LeftButton && button_ == Qt::LeftButton;
  const bool turned =
      dragged_ && button_ == Qt::LeftButton && !(event->modifiers() & Qt::ShiftModifier);
  button_ = Qt::NoButton;
  if (turned) session_.camera_turned(drag_cell_);  // framed for the new view: shapes stay whole
  if (!click) return;
  const auto hit = pick_at(event->position().toPoint());
  const bool shift = event->modifiers() & Qt::ShiftModifier;
  const bool sketching = sketch_mode_ || shift;
  const bool measuring = measure_mode_ && !shift;
  if (!hit) {
    if (measuring)
      emit status("measure: that click missed the shapes; click on a surface");
    else if (sketching)
      emit status("sketch: that click missed the shapes; click on a surface");
    return;
  }
  const Eigen::Vector3d bary =
      hit->barycentric.cast<double>() / hit->barycentric.cast<double>().sum();
  if (measuring)
    session_.measure_click(hit->shape, static_cast<int>(hit->face), bary);
  else if (sketching)
    session_.sketch_add(hit->shape, static_cast<int>(hit->face), bary);
  else
    session_.pick(hit->shape, static_cast<int>(hit->face), bary,
                  static_cast<int>(hit->nearest_vertex));
}

void Viewport::mouseDoubleClickEvent(QMouseEvent* event) {
  if (session_.state().sketch)
    session_.sketch_finish();
  else
    QOpenGLWidget::mouseDoubleClickEvent(event);
}

void Viewport::wheelEvent(QWheelEvent* event) {
  const float steps = static_cast<float>(event->angleDelta().y()) / 120.0f;
  drag_cell_ = cell_at(event->position().toPoint());
  camera_at(event->position().toPoint()).zoom(std::pow(0.85f, steps));
  update();
}

void Viewport::keyPressEvent(QKeyEvent* event) {
  switch (event->key()) {
    case Qt::Key_Return:
    case Qt::Key_Enter:
      session_.sketch_finish();
      return;
    case Qt::Key_Backspace:
      session_.sketch_undo();
      return;
    case Qt::Key_Escape:
      session_.sketch_cancel();
      session_.measure_cancel();
      return;
    default:
      QOpenGLWidget::keyPressEvent(event);
  }
}

void Viewport::leaveEvent(QEvent* event) {
  hover_timer_.stop();
  emit hovered(QString());
  QOpenGLWidget::leaveEvent(event);
}

}  // namespace gics::viewer
