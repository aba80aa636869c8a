// SPDX-License-Identifier: MIT
#include "gics/render/renderer.h"

#include "gics/render/context.h"
#include "gl_handles.h"
#include "gl_program.h"
#include "gpu_shape.h"
#include "overlay.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_map>
#include <unordered_set>

namespace gics::render {
namespace {

glm::vec3 vec3(const Rgb& c) {
  return {c[0], c[1], c[2]};
}

// An offscreen framebuffer: colour attachments of the given formats and a depth buffer.
struct Target {
  GlFramebuffer framebuffer;
  std::vector<GlRenderbuffer> colors;
  GlRenderbuffer depth;
  int width = 0, height = 0;

  Target(int w, int h, std::initializer_list<GLenum> formats)
      : framebuffer(make_framebuffer()), width(w), height(h) {
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer.get());
    std::vector<GLenum> draw_buffers;
    for (GLenum format : formats) {
      colors.push_back(make_renderbuffer());
      glBindRenderbuffer(GL_RENDERBUFFER, colors.back().get());
      glRenderbufferStorage(GL_RENDERBUFFER, format, w, h);
      const GLenum attachment = GL_COLOR_ATTACHMENT0 + static_cast<GLenum>(draw_buffers.size());
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, attachment, GL_RENDERBUFFER, colors.back().get());
      draw_buffers.push_back(attachment);
    }
    depth = make_renderbuffer();
    glBindRenderbuffer(GL_RENDERBUFFER, depth.get());
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth.get());
    glDrawBuffers(static_cast<GLsizei>(draw_buffers.size()), draw_buffers.data());
    const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    if (status != GL_FRAMEBUFFER_COMPLETE)
      throw RenderError("offscreen framebuffer of " + std::to_string(w) + "x" + std::to_string(h) +
                        " is incomplete (status " + std::to_string(status) + ")");
  }
};

}  // namespace

struct Renderer::Impl {
  GlProgram mesh{"mesh.vert", "mesh.geom", "mesh.frag"};
  GlProgram pick{"mesh.vert", "mesh.geom", "pick.frag"};
  GlProgram curve{"curve.vert", "curve.geom", "curve.frag"};
  GlProgram point{"point.vert", "point.geom", "point.frag"};
  GlTexture colormaps = make_texture();
  std::unordered_map<std::uint64_t, GpuShape> shapes;
  std::unique_ptr<Target> pick_target;
  std::unique_ptr<OverlayPainter> overlays;
  int max_size = 0;
  RenderStats stats{0, 4};  // the four programs above

  Impl() {
    // One row of 256 texels per colormap, linear filtering, clamped: the CPU table exactly.
    std::vector<float> texels;
    for (Colormap map : kColormaps)
      for (const Rgb& c : colormap_table(map)) texels.insert(texels.end(), {c[0], c[1], c[2]});
    glBindTexture(GL_TEXTURE_2D, colormaps.get());
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB32F, 256, static_cast<GLsizei>(kColormaps.size()), 0,
                 GL_RGB, GL_FLOAT, texels.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glBindTexture(GL_TEXTURE_2D, 0);
    GLint renderbuffer = 0, viewport[2] = {0, 0};
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &renderbuffer);
    glGetIntegerv(GL_MAX_VIEWPORT_DIMS, viewport);
    max_size = std::min({renderbuffer, viewport[0], viewport[1]});
    overlays = std::make_unique<OverlayPainter>();
  }

  // The GPU copy of every shape in the scene, brought up to date; copies of removed shapes go.
  void sync(const Scene& scene) {
    std::unordered_set<std::uint64_t> alive;
    for (const auto& s : scene.shapes) {
      alive.insert(s->id());
      auto it = shapes.find(s->id());
      if (it == shapes.end())
        shapes.emplace(s->id(), GpuShape(*s, stats.buffer_uploads));
      else
        it->second.sync(*s);
    }
    std::erase_if(shapes, [&](const auto& entry) { return !alive.contains(entry.first); });
  }

  void set_cell_viewport(const CellRect& r, int frame_height) {
    const int y = frame_height - (r.y + r.height);
    glViewport(r.x, y, r.width, r.height);
    glScissor(r.x, y, r.width, r.height);
  }

  void draw_cell(const Scene& scene, std::size_t i, const CellRect& r, float scale) {
    const ShapeView& shape = *scene.shapes[i];
    GpuShape& gpu = shapes.at(shape.id());
    const glm::mat4 mv = model_view(scene, i), p = projection(scene, i, r);
    const glm::vec2 viewport(static_cast<float>(r.width), static_cast<float>(r.height));
    const ScalarStyle& style = scene.scalar;

    mesh.use();
    mesh.set("u_model_view", mv);
    mesh.set("u_projection", p);
    mesh.set("u_viewport", viewport);
    mesh.set("u_use_scalar", gpu.has_scalar() ? 1 : 0);
    mesh.set("u_scalar_colors", style.colors ? 1 : 0);
    mesh.set("u_range", glm::vec2(style.min, style.max));
    mesh.set("u_base_color", vec3(shape.base_color));
    const float opacity =
        std::isfinite(shape.opacity) ? std::clamp(shape.opacity, 0.0f, 1.0f) : 1.0f;
    mesh.set("u_opacity", opacity);
    mesh.set("u_flat", scene.flat_shading ? 1 : 0);
    mesh.set("u_wireframe", scene.wireframe ? 1 : 0);
    mesh.set("u_wire_width", scene.wireframe_width_px * scale);
    mesh.set("u_wire_color", vec3(scene.wireframe_color));
    mesh.set("u_colormaps", 0);
    mesh.set("u_colormap_row",
             (static_cast<float>(style.colormap) + 0.5f) / static_cast<float>(kColormaps.size()));
    int mode = 0;
    if (style.isolines && !style.isoline_levels.empty())
      mode = 2;
    else if (style.isolines && style.isoline_period > 0.0f)
      mode = 1;
    mesh.set("u_iso_mode", mode);
    mesh.set("u_iso_period", style.isoline_period);
    const int count = std::min<int>(static_cast<int>(style.isoline_levels.size()), 128);
    if (count > 0) mesh.set("u_iso_levels", style.isoline_levels.data(), count);
    mesh.set("u_iso_count", count);
    mesh.set("u_iso_width", style.isoline_width_px * scale);
    mesh.set("u_iso_color", vec3(style.isoline_color));
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, colormaps.get());
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1.0f, 1.0f);  // curves and markers on the surface win the depth test
    glDisable(GL_BLEND);
    glDepthMask(GL_TRUE);
    if (opacity < 1.0f) {
      // See-through: the nearest layer alone, blended over the background (a depth pass
      // first, so the shape's own hidden parts do not add up in an order-dependent mess).
      glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
      gpu.draw_surface();
      glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
      glEnable(GL_BLEND);
      glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    }
    gpu.draw_surface();
    glDisable(GL_POLYGON_OFFSET_FILL);

    glEnable(GL_BLEND);
    glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    glDepthMask(GL_FALSE);
    const float bias = 0.004f * shape.radius() * shape.display_scale;
    if (gpu.has_curves()) {
      curve.use();
      curve.set("u_model_view", mv);
      curve.set("u_projection", p);
      curve.set("u_viewport", viewport);
      curve.set("u_width", (scene.curve_width_px + 2.0f * scene.curve_outline_px) * scale);
      curve.set("u_outline", scene.curve_outline_px * scale);
      curve.set("u_depth_bias", bias);
      gpu.draw_curves();
    }
    if (gpu.has_markers()) {
      point.use();
      point.set("u_model_view", mv);
      point.set("u_projection", p);
      point.set("u_viewport", viewport);
      point.set("u_depth_bias", 4.0f * bias);
      point.set("u_scale", scale);
      for (std::size_t m = 0; m < gpu.marker_sizes().size(); ++m) {
        point.set("u_size", gpu.marker_sizes()[m] * scale);
        gpu.draw_marker(m);
      }
    }
    glDepthMask(GL_TRUE);
    glDisable(GL_BLEND);
  }

  void draw(const Scene& scene, int width, int height, GLuint framebuffer, float scale,
            const Rgba& background, bool with_overlays) {
    if (width <= 0 || height <= 0) return;
    sync(scene);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
    glDisable(GL_SCISSOR_TEST);
    glViewport(0, 0, width, height);
    glClearColor(background[0], background[1], background[2], background[3]);
    glClearDepth(1.0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glDisable(GL_CULL_FACE);
    glEnable(GL_SCISSOR_TEST);
    const bool overlays_on = with_overlays && scene.overlays.enabled;
    const FrameLayout layout = layout_frame(scene, width, height, scale, overlays_on);
    for (std::size_t i = 0; i < scene.shapes.size(); ++i) {
      if (!scene.shapes[i]->visible) continue;
      const CellRect r = layout.cells[i];
      if (r.width <= 0 || r.height <= 0) continue;
      set_cell_viewport(r, height);
      draw_cell(scene, i, r, scale);
    }
    glDisable(GL_SCISSOR_TEST);
    glDisable(GL_DEPTH_TEST);
    glViewport(0, 0, width, height);
    if (overlays_on) overlays->draw(scene, layout, width, height);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
  }
};

Renderer::Renderer() : impl_(std::make_unique<Impl>()) {}
Renderer::~Renderer() = default;

void Renderer::draw(const Scene& scene, int width, int height, unsigned framebuffer,
                    float pixel_scale) {
  impl_->draw(scene, width, height, framebuffer, pixel_scale, scene.background, true);
}

std::optional<PickHit> Renderer::pick(const Scene& scene, int width, int height, int x, int y,
                                      float pixel_scale) {
  if (x < 0 || y < 0 || x >= width || y >= height) return std::nullopt;
  std::size_t cell = scene.shapes.size();
  CellRect rect;
  const FrameLayout layout = layout_frame(scene, width, height, pixel_scale);
  for (std::size_t i = 0; i < scene.shapes.size(); ++i) {
    rect = layout.cells[i];
    if (x >= rect.x && x < rect.x + rect.width && y >= rect.y && y < rect.y + rect.height) {
      cell = i;
      break;
    }
  }
  if (cell == scene.shapes.size() || !scene.shapes[cell]->visible) return std::nullopt;
  impl_->sync(scene);
  auto& target = impl_->pick_target;
  if (!target || target->width != width || target->height != height)
    target = std::make_unique<Target>(width, height,
                                      std::initializer_list<GLenum>{GL_R32UI, GL_RGBA32F});
  glBindFramebuffer(GL_FRAMEBUFFER, target->framebuffer.get());
  glDisable(GL_BLEND);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDepthMask(GL_TRUE);
  glEnable(GL_SCISSOR_TEST);
  impl_->set_cell_viewport(rect, height);
  const int gl_y = height - 1 - y;
  glScissor(x, gl_y, 1, 1);  // only the picked pixel is rasterized
  const GLuint no_face[4] = {0, 0, 0, 0};
  const GLfloat uncovered[4] = {0, 0, 0, 0};
  glClearBufferuiv(GL_COLOR, 0, no_face);
  glClearBufferfv(GL_COLOR, 1, uncovered);
  glClearDepth(1.0);
  glClear(GL_DEPTH_BUFFER_BIT);
  GlProgram& program = impl_->pick;
  program.use();
  program.set("u_model_view", model_view(scene, cell));
  program.set("u_projection", projection(scene, cell, rect));
  program.set("u_viewport",
              glm::vec2(static_cast<float>(rect.width), static_cast<float>(rect.height)));
  impl_->shapes.at(scene.shapes[cell]->id()).draw_surface();
  glDisable(GL_SCISSOR_TEST);
  GLuint face = 0;
  GLfloat bary[4] = {0, 0, 0, 0};
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glReadPixels(x, gl_y, 1, 1, GL_RED_INTEGER, GL_UNSIGNED_INT, &face);
  glReadBuffer(GL_COLOR_ATTACHMENT1);
  glReadPixels(x, gl_y, 1, 1, GL_RGBA, GL_FLOAT, bary);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  if (bary[3] < 0.5f) return std::nullopt;
  const ShapeView& shape = *scene.shapes[cell];
  if (face >= static_cast<GLuint>(shape.faces().rows())) return std::nullopt;
  PickHit hit;
  hit.shape = cell;
  hit.face = face;
  Eigen::Vector3f b(std::max(bary[0], 0.0f), std::max(bary[1], 0.0f), std::max(bary[2], 0.0f));
  const float sum = b.sum();
  hit.barycentric =
      sum > 0.0f ? Eigen::Vector3f(b / sum) : Eigen::Vector3f(1.0f / 3, 1.0f / 3, 1.0f / 3);
  hit.position = Eigen::Vector3f::Zero();
  for (int k = 0; k < 3; ++k)
    hit.position += hit.barycentric[k] * shape.positions().row(shape.faces()(face, k)).transpose();
  float best = std::numeric_limits<float>::max();
  for (int k = 0; k < 3; ++k) {
    const std::uint32_t v = shape.faces()(face, k);
    const float d = (shape.positions().row(v).transpose() - hit.position).squaredNorm();
    if (d < best) {
      best = d;
      hit.nearest_vertex = v;
    }
  }
  return hit;
}

Image Renderer::render_image(const Scene& scene, const ExportOptions& options) {
  const int s = std::max(1, options.supersample);
  if (options.width <= 0 || options.height <= 0)
    throw InvalidArgument("image size must be positive, got " + std::to_string(options.width) +
                          "x" + std::to_string(options.height));
  const long long w = static_cast<long long>(options.width) * s,
                  h = static_cast<long long>(options.height) * s;
  if (w > impl_->max_size || h > impl_->max_size)
    throw RenderError("an image of " + std::to_string(options.width) + "x" +
                      std::to_string(options.height) + " with supersampling " + std::to_string(s) +
                      " exceeds this GL's limit of " + std::to_string(impl_->max_size) +
                      " pixels a side; lower --size or the supersampling");
  Target target(static_cast<int>(w), static_cast<int>(h), {GL_RGBA8});
  Rgba background = scene.background;
  if (options.transparent) background[3] = 0.0f;
  const float scale = options.scale > 0.0f && std::isfinite(options.scale) ? options.scale : 1.0f;
  impl_->draw(scene, target.width, target.height, target.framebuffer.get(),
              static_cast<float>(s) * scale, background, options.overlays);
  glBindFramebuffer(GL_FRAMEBUFFER, target.framebuffer.get());
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  Image full{target.width, target.height,
             std::vector<std::uint8_t>(4 * static_cast<std::size_t>(w) * h)};
  glReadPixels(0, 0, target.width, target.height, GL_RGBA, GL_UNSIGNED_BYTE, full.rgba.data());
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  // GL rows run bottom to top.
  const std::size_t row = 4 * static_cast<std::size_t>(w);
  for (int y = 0; y < target.height / 2; ++y)
    std::swap_ranges(
        full.rgba.begin() + static_cast<std::ptrdiff_t>(y * row),
        full.rgba.begin() + static_cast<std::ptrdiff_t>((y + 1) * row),
        full.rgba.begin() + static_cast<std::ptrdiff_t>((target.height - 1 - y) * row));
  return downsample(full, s);
}

std::optional<glm::vec2> Renderer::project(const Scene& scene, int width, int height,
                                           std::size_t shape, const Eigen::Vector3f& point,
                                           float pixel_scale) const {
  const CellRect r = cell_rect(scene, width, height, shape, pixel_scale);
  const glm::vec4 clip = projection(scene, shape, r) * model_view(scene, shape) *
                         glm::vec4(point.x(), point.y(), point.z(), 1.0f);
  if (clip.w <= 0.0f) return std::nullopt;
  const glm::vec3 ndc = glm::vec3(clip) / clip.w;
  return glm::vec2(static_cast<float>(r.x) + (0.5f * ndc.x + 0.5f) * static_cast<float>(r.width),
                   static_cast<float>(r.y) + (0.5f - 0.5f * ndc.y) * static_cast<float>(r.height));
}

RenderStats Renderer::stats() const {
  return impl_->stats;
}

int Renderer::max_image_size() const {
  return impl_->max_size;
}

float figure_scale(int width, int height) {
  const double area = static_cast<double>(std::max(width, 1)) * std::max(height, 1);
  return std::max(0.5f, static_cast<float>(std::sqrt(area / (1280.0 * 720.0))));
}

CellRect Renderer::cell_rect(const Scene& scene, int width, int height, std::size_t shape,
                             float pixel_scale) {
  const FrameLayout layout = layout_frame(scene, width, height, pixel_scale);
  return shape < layout.cells.size() ? layout.cells[shape] : CellRect{};
}

glm::mat4 Renderer::model_view(const Scene& scene, std::size_t shape) {
  const ShapeView& s = *scene.shapes[shape];
  const Eigen::Vector3f c = s.center();
  const Eigen::Matrix3f r = up_rotation(s.up);
  glm::mat4 upright(1.0f);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) upright[j][i] = r(i, j);  // glm is column-major
  const float k = s.display_scale > 0.0f && std::isfinite(s.display_scale) ? s.display_scale : 1.0f;
  return scene.camera_for(shape).view_matrix() * upright *
         glm::scale(glm::mat4(1.0f), glm::vec3(k)) *
         glm::translate(glm::mat4(1.0f), glm::vec3(-c.x(), -c.y(), -c.z()));
}

glm::mat4 Renderer::projection(const Scene& scene, std::size_t shape, const CellRect& cell) {
  const float aspect =
      cell.height > 0 ? static_cast<float>(cell.width) / static_cast<float>(cell.height) : 1.0f;
  return scene.camera_for(shape).projection_matrix(aspect);
}

}  // namespace gics::render
