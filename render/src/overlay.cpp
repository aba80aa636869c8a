// SPDX-License-Identifier: MIT
#include "overlay.h"

#include "font.h"
#include "gics/core/support/error.h"
#include "gics/render/plot_axes.h"
#include "gics/render/renderer.h"

#include <backends/imgui_impl_opengl3.h>
#include <epoxy/gl.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace gics::render {
namespace {

constexpr ImU32 kInk = IM_COL32(25, 25, 25, 255);
constexpr ImU32 kGridLine = IM_COL32(225, 225, 225, 255);

ImU32 to_u32(const Rgba& c) {
  return ImGui::ColorConvertFloat4ToU32(ImVec4(c[0], c[1], c[2], c[3]));
}

ImVec2 v2(float x, float y) {
  return {x, y};
}

// Text of the background's contrast colour, so labels read on dark and light backgrounds.
ImU32 text_color(const Scene& scene) {
  const float luminance =
      0.3f * scene.background[0] + 0.59f * scene.background[1] + 0.11f * scene.background[2];
  return luminance > 0.5f || scene.background[3] < 0.5f ? kInk : IM_COL32(235, 235, 235, 255);
}

struct Painter {
  ImDrawList& list;
  float f;  // font pixels
  float s;  // pixel scale

  float width_of(const std::string& text) const {
    return ImGui::GetFont()->CalcTextSizeA(f, 1e9f, 0.0f, text.c_str()).x;
  }
  void text(float x, float y, ImU32 color, const std::string& t) const {
    list.AddText(ImGui::GetFont(), f, v2(x, y), color, t.c_str());
  }
  // Text centred at (cx, top).
  void text_centred(float cx, float y, ImU32 color, const std::string& t) const {
    text(cx - 0.5f * width_of(t), y, color, t);
  }
  // Text read from bottom to top, centred at (cx, cy).
  void text_vertical(float cx, float cy, ImU32 color, const std::string& t) const {
    const float w = width_of(t);
    const int first = list.VtxBuffer.Size;
    text(cx - 0.5f * w, cy - 0.5f * f, color, t);
    for (int i = first; i < list.VtxBuffer.Size; ++i) {
      ImVec2& p = list.VtxBuffer[i].pos;
      const float dx = p.x - cx, dy = p.y - cy;
      p = v2(cx + dy, cy - dx);  // a quarter turn counterclockwise on screen
    }
  }
};

void draw_colorbar(const Painter& p, const Scene& scene, const FrameLayout& L) {
  const float s = p.s;
  const CellRect& r = L.colorbar;
  const ScalarStyle& style = scene.scalar;
  const ImU32 ink = text_color(scene);
  const int steps = std::max(1, r.width);
  for (int i = 0; i < steps; ++i) {
    // Left column is the colormap's start (t = 0), right column its end (t = 1).
    const float t = (static_cast<float>(i) + 0.5f) / static_cast<float>(steps);
    const Rgb c = colormap_color(style.colormap, t);
    p.list.AddRectFilled(v2(static_cast<float>(r.x + i), static_cast<float>(r.y)),
                         v2(static_cast<float>(r.x + i + 1), static_cast<float>(r.y + r.height)),
                         to_u32(Rgba{c[0], c[1], c[2], 1.0f}));
  }
  p.list.AddRect(
      v2(static_cast<float>(r.x) - 0.5f, static_cast<float>(r.y) - 0.5f),
      v2(static_cast<float>(r.x + r.width) + 0.5f, static_cast<float>(r.y + r.height) + 0.5f), ink,
      0.0f, 0, std::max(1.0f, s));
  const int count = std::clamp(static_cast<int>(static_cast<float>(r.width) / (4.0f * p.f)), 2, 6);
  const float span = style.max - style.min;
  const float bottom = static_cast<float>(r.y + r.height);
  for (const double v : nice_ticks(style.min, style.max, count)) {
    const float x = static_cast<float>(r.x) +
                    static_cast<float>((v - style.min) / span) * static_cast<float>(r.width);
    p.list.AddLine(v2(x, bottom), v2(x, bottom + 4.0f * s), ink, std::max(1.0f, s));
    p.text_centred(x, bottom + 5.0f * s, ink, format_tick(v));
  }
  if (!scene.overlays.colorbar_label.empty())
    p.text(static_cast<float>(L.colorbar_panel.x),
           static_cast<float>(r.y) + 0.5f * (static_cast<float>(r.height) - p.f), ink,
           scene.overlays.colorbar_label);
}

void draw_plot(const Painter& p, const Scene& scene, const CellRect& r) {
  const Overlays& o = scene.overlays;
  const float f = p.f, s = p.s;
  const PlotAxes axes = plot_axes(o.plot_series, o.plot_marks);
  float y_tick_w = 0.0f;
  for (const double t : axes.y_ticks) y_tick_w = std::max(y_tick_w, p.width_of(format_tick(t)));
  const float x_last_w = p.width_of(format_tick(axes.x1));
  const float left = static_cast<float>(r.x), top = static_cast<float>(r.y);
  const float right = static_cast<float>(r.x + r.width),
              bottom = static_cast<float>(r.y + r.height);
  float y = top;
  if (!o.plot_title.empty()) {
    p.text(left, y, kInk, o.plot_title);
    y += 1.35f * f;
  }
  // The legend in rows above the axes, never over the curves.
  float x = left;
  const float swatch = 1.4f * f, gap = 0.8f * f;
  auto legend_item = [&](const std::string& name, auto&& draw_swatch) {
    const float w = swatch + 0.3f * f + p.width_of(name);
    if (x > left && x + w > right) {
      x = left;
      y += 1.25f * f;
    }
    draw_swatch(x, y + 0.55f * f);
    p.text(x + swatch + 0.3f * f, y, kInk, name);
    x += w + gap;
  };
  for (const PlotSeries& series : o.plot_series) {
    if (series.name.empty()) continue;
    legend_item(series.name, [&](float sx, float sy) {
      p.list.AddLine(v2(sx, sy), v2(sx + swatch, sy), to_u32(series.color), 2.0f * s);
    });
  }
  if (!o.plot_marks.empty()) {
    legend_item(o.plot_marks_label, [&](float sx, float sy) {
      const std::size_t n = o.plot_marks.size();
      for (int k = 0; k < 4; ++k) {
        const std::size_t i = n == 1 ? 0 : static_cast<std::size_t>(k) * (n - 1) / 3;
        const float mx = sx + (static_cast<float>(k) + 0.5f) * swatch / 4.0f;
        p.list.AddLine(v2(mx, sy - 0.4f * f), v2(mx, sy + 0.4f * f), to_u32(o.plot_marks[i].color),
                       std::max(1.5f, 2.0f * s));
      }
    });
  }
  if (x > left) y += 1.25f * f;
  y += 0.5f * f;
  // The axes' box: y label and tick labels at its left, tick labels and x label below.
  const float ax0 = left + (o.plot_y_label.empty() ? 0.0f : 1.4f * f) + y_tick_w + 6.0f * s;
  const float ax1 = right - 0.5f * x_last_w - 2.0f * s;
  const float ay0 = y + 0.5f * f;
  const float ay1 = bottom - 1.3f * f - (o.plot_x_label.empty() ? 0.0f : 1.3f * f);
  if (ax1 - ax0 < 4.0f * f || ay1 - ay0 < 3.0f * f) return;  // too small to read
  const auto X = [&](double v) {
    return ax0 + static_cast<float>((v - axes.x0) / (axes.x1 - axes.x0)) * (ax1 - ax0);
  };
  const auto Y = [&](double v) {
    return ay1 - static_cast<float>((v - axes.y0) / (axes.y1 - axes.y0)) * (ay1 - ay0);
  };
  const float line = std::max(1.0f, s);
  p.list.AddRectFilled(v2(ax0, ay0), v2(ax1, ay1), IM_COL32(255, 255, 255, 255));
  for (const double t : axes.x_ticks) {
    p.list.AddLine(v2(X(t), ay0), v2(X(t), ay1), kGridLine, line);
    p.list.AddLine(v2(X(t), ay1), v2(X(t), ay1 + 4.0f * s), kInk, line);
    p.text_centred(X(t), ay1 + 5.0f * s, kInk, format_tick(t));
  }
  for (const double t : axes.y_ticks) {
    p.list.AddLine(v2(ax0, Y(t)), v2(ax1, Y(t)), kGridLine, line);
    p.list.AddLine(v2(ax0 - 4.0f * s, Y(t)), v2(ax0, Y(t)), kInk, line);
    const std::string label = format_tick(t);
    p.text(ax0 - 6.0f * s - p.width_of(label), Y(t) - 0.5f * f, kInk, label);
  }
  p.list.AddLine(v2(ax0, ay1), v2(ax1, ay1), kInk, line);
  p.list.AddLine(v2(ax0, ay0), v2(ax0, ay1), kInk, line);
  if (!o.plot_x_label.empty())
    p.text_centred(0.5f * (ax0 + ax1), ay1 + 5.0f * s + 1.3f * f, kInk, o.plot_x_label);
  if (!o.plot_y_label.empty()) {
    // Along the axis when it fits; else without its parenthesis (the unit); else not at all.
    std::string label = o.plot_y_label;
    if (p.width_of(label) > ay1 - ay0) label = label.substr(0, label.find(" ("));
    if (p.width_of(label) <= ay1 - ay0)
      p.text_vertical(left + 0.6f * f, 0.5f * (ay0 + ay1), kInk, label);
  }
  p.list.PushClipRect(v2(ax0, ay0 - 4.0f * s), v2(ax1 + 4.0f * s, ay1 + 1.0f), true);
  for (const PlotMark& m : o.plot_marks)
    if (std::isfinite(m.x))
      p.list.AddLine(v2(X(m.x), ay1), v2(X(m.x), ay1 - 0.7f * f), to_u32(m.color),
                     std::max(1.5f, 2.0f * s));
  for (const PlotSeries& series : o.plot_series) {
    std::vector<ImVec2> points;
    for (std::size_t i = 0; i < series.x.size() && i < series.y.size(); ++i)
      if (std::isfinite(series.x[i]) && std::isfinite(series.y[i]))
        points.push_back(v2(X(series.x[i]), Y(series.y[i])));
    const ImU32 c = to_u32(series.color);
    if (points.size() >= 2)
      p.list.AddPolyline(points.data(), static_cast<int>(points.size()), c, 0, 1.8f * s);
    for (const std::size_t e : series.events)
      if (e < series.x.size() && e < series.y.size())
        p.list.AddCircle(v2(X(series.x[e]), Y(series.y[e])), 3.5f * s, c, 12, 1.5f * s);
  }
  p.list.PopClipRect();
}

// Each shape's labels in its cell: a box (one line of text a '\n'-separated line) beside the
// anchor, above and to the right of it, kept inside the cell, with a leader line from the anchor
// to the box's nearest point. Anchors behind the eye are skipped; labels are not hidden by the
// surface (MeshLab's measurements show through too), so one on the far side still reads.
void draw_labels(const Painter& p, const Scene& scene, const FrameLayout& L) {
  const float s = p.s, pad = 3.0f * s, line = std::max(1.0f, 1.5f * s);
  for (std::size_t i = 0; i < scene.shapes.size() && i < L.cells.size(); ++i) {
    const ShapeView& shape = *scene.shapes[i];
    const CellRect& r = L.cells[i];
    if (!shape.visible || r.empty() || shape.labels().empty()) continue;
    const glm::mat4 m = Renderer::projection(scene, i, r) * Renderer::model_view(scene, i);
    const float x0 = static_cast<float>(r.x), y0 = static_cast<float>(r.y);
    const float x1 = x0 + static_cast<float>(r.width), y1 = y0 + static_cast<float>(r.height);
    p.list.PushClipRect(v2(x0, y0), v2(x1, y1), true);
    for (const Label& label : shape.labels()) {
      const Eigen::Vector3f& q = label.position;
      const glm::vec4 clip = m * glm::vec4(q.x(), q.y(), q.z(), 1.0f);
      if (clip.w <= 0.0f || label.text.empty()) continue;
      const float ax = x0 + (0.5f * clip.x / clip.w + 0.5f) * static_cast<float>(r.width);
      const float ay = y0 + (0.5f - 0.5f * clip.y / clip.w) * static_cast<float>(r.height);
      const ImVec2 size = ImGui::GetFont()->CalcTextSizeA(p.f, 1e9f, 0.0f, label.text.c_str());
      const float w = size.x + 2.0f * pad, h = size.y + 2.0f * pad;
      const float bx = std::clamp(ax + 10.0f * s, x0 + 2.0f * s, std::max(x0, x1 - w - 2.0f * s));
      const float by =
          std::clamp(ay - 10.0f * s - h, y0 + 2.0f * s, std::max(y0, y1 - h - 2.0f * s));
      const ImU32 edge = to_u32(label.color);
      p.list.AddLine(v2(ax, ay), v2(std::clamp(ax, bx, bx + w), std::clamp(ay, by, by + h)), kInk,
                     line);
      p.list.AddRectFilled(v2(bx, by), v2(bx + w, by + h), IM_COL32(255, 255, 255, 230), 2.0f * s);
      p.list.AddRect(v2(bx, by), v2(bx + w, by + h), edge, 2.0f * s, 0, line);
      p.text(bx + pad, by + pad, kInk, label.text);
    }
    p.list.PopClipRect();
  }
}

// Whether the surface drawn at pixel (x, y) (origin top left) of a frame `height` tall lies in
// front of view-space point `eye` by more than `slack`: the frame's depth buffer, unprojected
// through `unproject`, the inverse of the cell's projection.
bool hidden_at(float x, float y, int height, const CellRect& cell, const glm::mat4& unproject,
               const glm::vec3& eye, float slack) {
  const int px = static_cast<int>(x), py = height - 1 - static_cast<int>(y);
  GLfloat depth = 1.0f;
  glReadPixels(px, py, 1, 1, GL_DEPTH_COMPONENT, GL_FLOAT, &depth);
  if (!(depth < 1.0f)) return false;  // background: nothing in front
  const float nx = 2.0f * (x - static_cast<float>(cell.x)) / static_cast<float>(cell.width) - 1.0f;
  const float ny = 1.0f - 2.0f * (y - static_cast<float>(cell.y)) / static_cast<float>(cell.height);
  const glm::vec4 v = unproject * glm::vec4(nx, ny, 2.0f * depth - 1.0f, 1.0f);
  if (!(std::abs(v.w) > 0.0f)) return false;
  const float surface = -v.z / v.w;  // distance along the view axis of what was drawn there
  return surface < -eye.z - slack;
}

// The ranks of tagged markers (best matches) beside them, and in a line at the cell's lower
// edge for those facing away or hidden behind the surface ("hidden: 2, 4 (N)"), so no match
// goes unseen. Reads the frame's depth buffer, so it runs before anything else is drawn on it.
void draw_marker_tags(const Painter& p, const Scene& scene, const FrameLayout& L, int height) {
  const float s = p.s, pad = 2.0f * s;
  for (std::size_t i = 0; i < scene.shapes.size() && i < L.cells.size(); ++i) {
    const ShapeView& shape = *scene.shapes[i];
    const CellRect& r = L.cells[i];
    if (!shape.visible || r.empty()) continue;
    const glm::mat4 mv = Renderer::model_view(scene, i);
    const glm::mat4 proj = Renderer::projection(scene, i, r);
    const glm::mat4 m = proj * mv, unproject = glm::inverse(proj);
    const float x0 = static_cast<float>(r.x), y0 = static_cast<float>(r.y);
    const float x1 = x0 + static_cast<float>(r.width), y1 = y0 + static_cast<float>(r.height);
    // 2% of the shape's size as drawn: the marker's own surface is never "in front" of it
    const float slack = 0.02f * shape.radius() * shape.display_scale;
    std::string far;
    ImU32 far_color = kInk;
    p.list.PushClipRect(v2(x0, y0), v2(x1, y1), true);
    for (const Marker& marker : shape.markers()) {
      if (marker.label.empty()) continue;
      const Eigen::Vector3f& q = marker.position;
      const glm::vec4 eye = mv * glm::vec4(q.x(), q.y(), q.z(), 1.0f);
      bool facing = true;
      if (marker.vertex >= 0 && marker.vertex < shape.normals().rows()) {
        const Eigen::Vector3f n = shape.normals().row(marker.vertex);
        const glm::vec3 nv = glm::mat3(mv) * glm::vec3(n.x(), n.y(), n.z());
        facing = glm::dot(nv, -glm::vec3(eye)) > 0.0f;
      }
      const glm::vec4 clip = m * glm::vec4(q.x(), q.y(), q.z(), 1.0f);
      const float ax = x0 + (0.5f * clip.x / clip.w + 0.5f) * static_cast<float>(r.width);
      const float ay = y0 + (0.5f - 0.5f * clip.y / clip.w) * static_cast<float>(r.height);
      const bool in_cell = clip.w > 0.0f && ax >= x0 && ax < x1 && ay >= y0 && ay < y1;
      if (!facing || !in_cell || hidden_at(ax, ay, height, r, unproject, glm::vec3(eye), slack)) {
        far += (far.empty() ? "" : ", ") + marker.label;
        far_color = to_u32(
            Rgba{0.45f * marker.color[0], 0.45f * marker.color[1], 0.45f * marker.color[2], 1.0f});
        continue;
      }
      const float w = p.width_of(marker.label) + 2.0f * pad, h = p.f + 2.0f * pad;
      const float bx = ax + 0.5f * marker.size_px * s + 1.0f * s, by = ay - h - 1.0f * s;
      p.list.AddRectFilled(v2(bx, by), v2(bx + w, by + h), IM_COL32(255, 255, 255, 220), 2.0f * s);
      p.list.AddRect(v2(bx, by), v2(bx + w, by + h), to_u32(marker.color), 2.0f * s, 0,
                     std::max(1.0f, s));
      p.text(bx + pad, by + pad, kInk, marker.label);
    }
    if (!far.empty() && scene.overlays.hints) {
      const std::string line = "hidden: " + far + " (N)";
      const float h = p.f + 4.0f * s;
      p.list.AddRectFilled(v2(x0 + 2.0f * s, y1 - h - 2.0f * s),
                           v2(x0 + 6.0f * s + p.width_of(line), y1 - 2.0f * s),
                           IM_COL32(255, 255, 255, 200), 2.0f * s);
      p.text(x0 + 4.0f * s, y1 - h, far_color, line);
    }
    p.list.PopClipRect();
  }
}

}  // namespace

OverlayPainter::OverlayPainter() {
  IMGUI_CHECKVERSION();
  ImGuiContext* previous = ImGui::GetCurrentContext();
  context_ = ImGui::CreateContext();
  ImGui::SetCurrentContext(context_);
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // no imgui.ini beside the user's files
  io.LogFilename = nullptr;
  const bool ok =
      ImGui_ImplOpenGL3_Init("#version 330 core") && ImGui_ImplOpenGL3_CreateDeviceObjects();
  if (!ok) {
    ImGui::DestroyContext(context_);
    ImGui::SetCurrentContext(previous);
    throw InternalError("Dear ImGui's OpenGL 3 backend failed to initialise");
  }
  ImGui::SetCurrentContext(previous);
}

OverlayPainter::~OverlayPainter() {
  ImGuiContext* previous = ImGui::GetCurrentContext();
  ImGui::SetCurrentContext(context_);
  ImGui_ImplOpenGL3_Shutdown();
  ImGui::DestroyContext(context_);
  ImGui::SetCurrentContext(previous == context_ ? nullptr : previous);
}

void OverlayPainter::use_font(float pixels) {
  if (pixels == font_pixels_) return;
  ImFontAtlas& atlas = *ImGui::GetIO().Fonts;
  atlas.Clear();
  ImFontConfig config;
  config.FontDataOwnedByAtlas = false;          // the bytes are the embedded array
  config.OversampleH = pixels < 24.0f ? 2 : 1;  // large text needs no subpixel oversampling
  config.OversampleV = 1;
  const auto font = overlay_font();
  if (!atlas.AddFontFromMemoryTTF(const_cast<unsigned char*>(font.data()),
                                  static_cast<int>(font.size()), pixels, &config,
                                  overlay_glyph_ranges()))
    throw InternalError("the embedded overlay font could not be loaded");
  ImGui_ImplOpenGL3_DestroyFontsTexture();
  if (!ImGui_ImplOpenGL3_CreateFontsTexture())
    throw InternalError("the overlay font's texture could not be created");
  font_pixels_ = pixels;
}

void OverlayPainter::draw(const Scene& scene, const FrameLayout& L, int width, int height) {
  ImGuiContext* previous = ImGui::GetCurrentContext();
  ImGui::SetCurrentContext(context_);
  use_font(L.font_pixels);
  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = ImVec2(static_cast<float>(width), static_cast<float>(height));
  io.DisplayFramebufferScale = ImVec2(1.0f, 1.0f);
  io.DeltaTime = 1.0f / 60.0f;
  ImGui_ImplOpenGL3_NewFrame();
  ImGui::NewFrame();
  const Painter p{*ImGui::GetForegroundDrawList(), L.font_pixels, L.scale};
  const Overlays& o = scene.overlays;
  if (!L.colorbar.empty()) draw_colorbar(p, scene, L);
  for (std::size_t i = 0; i < L.titles.size() && i < scene.shapes.size(); ++i) {
    const CellRect& r = L.titles[i];
    if (r.empty()) continue;
    p.list.PushClipRect(v2(static_cast<float>(r.x), static_cast<float>(r.y)),
                        v2(static_cast<float>(r.x + r.width), static_cast<float>(r.y + r.height)),
                        true);
    p.text_centred(static_cast<float>(r.x) + 0.5f * static_cast<float>(r.width),
                   static_cast<float>(r.y) + 0.5f * (static_cast<float>(r.height) - p.f),
                   text_color(scene), scene.shapes[i]->name());
    p.list.PopClipRect();
  }
  if (!L.text.empty()) {
    const CellRect& r = L.text;
    float y = static_cast<float>(r.y) + 2.0f * L.scale;
    for (const std::string& line : o.text) {
      p.text(static_cast<float>(r.x) + 4.0f * L.scale, y, text_color(scene), line);
      y += 1.3f * p.f;
    }
  }
  draw_labels(p, scene, L);
  draw_marker_tags(p, scene, L, height);
  if (!L.plot.empty() && !o.plot_series.empty()) {
    draw_plot(p, scene, L.plot);
  } else if (!L.plot.empty()) {  // reserved: say what will come, in the panel's middle
    const CellRect& r = L.plot;
    const Rgba grey{0.45f, 0.45f, 0.48f, 1.0f};
    p.text_centred(static_cast<float>(r.x) + 0.5f * static_cast<float>(r.width),
                   static_cast<float>(r.y) + 0.5f * (static_cast<float>(r.height) - p.f),
                   to_u32(grey), "signature: click a shape");
  }
  ImGui::Render();
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  ImGui::SetCurrentContext(previous == context_ ? nullptr : previous);
}

}  // namespace gics::render
