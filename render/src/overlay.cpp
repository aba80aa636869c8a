// SPDX-License-Identifier: MIT
#include "overlay.h"

#include "gics/core/support/error.h"

#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace gics::render {
namespace {

ImU32 to_u32(const Rgba& c) {
  return ImGui::ColorConvertFloat4ToU32(ImVec4(c[0], c[1], c[2], c[3]));
}
ImU32 to_u32(const Rgb& c, float alpha = 1.0f) {
  return to_u32(Rgba{c[0], c[1], c[2], alpha});
}

std::string format_value(float v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", static_cast<double>(v));
  return buffer;
}

// Text of the background's contrast colour, so labels read on dark and light backgrounds.
ImU32 text_color(const Scene& scene) {
  const float luminance =
      0.3f * scene.background[0] + 0.59f * scene.background[1] + 0.11f * scene.background[2];
  return luminance > 0.5f || scene.background[3] < 0.5f ? IM_COL32(20, 20, 20, 255)
                                                        : IM_COL32(235, 235, 235, 255);
}

void draw_colorbar(ImDrawList& list, const Scene& scene, int width, int height, float scale) {
  const CellRect r = colorbar_rect(width, height, scale);
  const ScalarStyle& style = scene.scalar;
  const int steps = std::max(1, r.height);
  for (int i = 0; i < steps; ++i) {
    // Top row is the colormap's end (t = 1), bottom row its start (t = 0).
    const float t = 1.0f - (static_cast<float>(i) + 0.5f) / static_cast<float>(steps);
    const ImU32 c = to_u32(colormap_color(style.colormap, t));
    list.AddRectFilled(ImVec2(static_cast<float>(r.x), static_cast<float>(r.y + i)),
                       ImVec2(static_cast<float>(r.x + r.width), static_cast<float>(r.y + i + 1)),
                       c);
  }
  const ImU32 ink = text_color(scene);
  list.AddRect(
      ImVec2(static_cast<float>(r.x) - 1, static_cast<float>(r.y) - 1),
      ImVec2(static_cast<float>(r.x + r.width) + 1, static_cast<float>(r.y + r.height) + 1), ink);
  constexpr int kTicks = 5;
  const float font = ImGui::GetFontSize();
  for (int k = 0; k < kTicks; ++k) {
    const float f = static_cast<float>(k) / (kTicks - 1);
    const float y = static_cast<float>(r.y) + (1.0f - f) * static_cast<float>(r.height);
    const float value = style.min + f * (style.max - style.min);
    const std::string label = format_value(value);
    const ImVec2 size = ImGui::CalcTextSize(label.c_str());
    list.AddLine(ImVec2(static_cast<float>(r.x) - 5 * scale, y), ImVec2(static_cast<float>(r.x), y),
                 ink, scale);
    list.AddText(ImVec2(static_cast<float>(r.x) - 8 * scale - size.x, y - 0.5f * font), ink,
                 label.c_str());
  }
  if (!scene.overlays.colorbar_label.empty()) {
    const ImVec2 size = ImGui::CalcTextSize(scene.overlays.colorbar_label.c_str());
    list.AddText(
        ImVec2(static_cast<float>(r.x + r.width) - size.x, static_cast<float>(r.y) - 1.6f * font),
        ink, scene.overlays.colorbar_label.c_str());
  }
}

void draw_plot(ImDrawList& list, const Scene& scene, int width, int height, float scale) {
  const Overlays& o = scene.overlays;
  const float w = std::min(0.4f * static_cast<float>(width), 420.0f * scale);
  const float h = std::min(0.35f * static_cast<float>(height), 260.0f * scale);
  const float margin = 10.0f * scale, pad = 34.0f * scale;
  const ImVec2 lo(margin, static_cast<float>(height) - margin - h),
      hi(margin + w, static_cast<float>(height) - margin);
  list.AddRectFilled(lo, hi, IM_COL32(255, 255, 255, 225), 4.0f * scale);
  list.AddRect(lo, hi, IM_COL32(90, 90, 90, 255), 4.0f * scale);
  float x_min = std::numeric_limits<float>::max(), x_max = -x_min, y_min = 0.0f, y_max = 0.0f;
  for (const PlotSeries& s : o.plot_series) {
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x_min = std::min(x_min, s.x[i]);
      x_max = std::max(x_max, s.x[i]);
      y_max = std::max(y_max, s.y[i]);
    }
  }
  if (x_min > 0.0f) x_min = 0.0f;  // radii: the axis starts at the source
  if (!(x_max > x_min)) {
    x_min = 0.0f;
    x_max = 1.0f;
  }
  if (!(y_max > y_min)) y_max = 1.0f;
  const ImVec2 a(lo.x + pad + 8 * scale, lo.y + 1.6f * ImGui::GetFontSize()),
      b(hi.x - 8 * scale, hi.y - pad);
  auto to_screen = [&](float x, float y) {
    return ImVec2(a.x + (x - x_min) / (x_max - x_min) * (b.x - a.x),
                  b.y - (y - y_min) / (y_max - y_min) * (b.y - a.y));
  };
  const ImU32 ink = IM_COL32(30, 30, 30, 255);
  list.AddLine(ImVec2(a.x, b.y), b, ink, scale);
  list.AddLine(ImVec2(a.x, b.y), a, ink, scale);
  list.AddText(ImVec2(lo.x + 6 * scale, lo.y + 4 * scale), ink, o.plot_title.c_str());
  list.AddText(ImVec2(a.x, b.y + 4 * scale), ink, format_value(x_min).c_str());
  const std::string xmax = format_value(x_max);
  list.AddText(ImVec2(b.x - ImGui::CalcTextSize(xmax.c_str()).x, b.y + 4 * scale), ink,
               xmax.c_str());
  const std::string ymax = format_value(y_max);
  list.AddText(ImVec2(a.x - ImGui::CalcTextSize(ymax.c_str()).x - 4 * scale, a.y), ink,
               ymax.c_str());
  const ImVec2 xl = ImGui::CalcTextSize(o.plot_x_label.c_str());
  list.AddText(ImVec2(0.5f * (a.x + b.x) - 0.5f * xl.x, b.y + 4 * scale), ink,
               o.plot_x_label.c_str());
  list.AddText(ImVec2(lo.x + 4 * scale, 0.5f * (a.y + b.y)), ink, o.plot_y_label.c_str());
  float legend_y = a.y;
  for (const PlotSeries& s : o.plot_series) {
    std::vector<ImVec2> points;
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i]))
        points.push_back(to_screen(s.x[i], s.y[i]));
    const ImU32 c = to_u32(s.color);
    if (points.size() >= 2)
      list.AddPolyline(points.data(), static_cast<int>(points.size()), c, 0, 1.8f * scale);
    for (std::size_t e : s.events)
      if (e < s.x.size() && e < s.y.size())
        list.AddCircle(to_screen(s.x[e], s.y[e]), 3.5f * scale, c, 12, 1.5f * scale);
    if (!s.name.empty()) {
      const ImVec2 size = ImGui::CalcTextSize(s.name.c_str());
      list.AddText(ImVec2(b.x - size.x, legend_y), c, s.name.c_str());
      legend_y += size.y;
    }
  }
}

}  // namespace

CellRect colorbar_rect(int width, int height, float pixel_scale) {
  const int bar_w = static_cast<int>(std::lround(18.0f * pixel_scale));
  const int margin = static_cast<int>(std::lround(16.0f * pixel_scale));
  const int top = static_cast<int>(std::lround(40.0f * pixel_scale));
  const int bar_h = std::max(8, std::min(static_cast<int>(0.5f * static_cast<float>(height)),
                                         static_cast<int>(std::lround(300.0f * pixel_scale))));
  return {width - margin - bar_w, top, bar_w, bar_h};
}

OverlayPainter::OverlayPainter() {
  IMGUI_CHECKVERSION();
  ImGuiContext* previous = ImGui::GetCurrentContext();
  context_ = ImGui::CreateContext();
  ImGui::SetCurrentContext(context_);
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // no imgui.ini beside the user's files
  io.LogFilename = nullptr;
  if (!ImGui_ImplOpenGL3_Init("#version 330 core")) {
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

void OverlayPainter::draw(const Scene& scene, int width, int height, float pixel_scale) {
  ImGuiContext* previous = ImGui::GetCurrentContext();
  ImGui::SetCurrentContext(context_);
  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = ImVec2(static_cast<float>(width), static_cast<float>(height));
  io.DisplayFramebufferScale = ImVec2(1.0f, 1.0f);
  io.DeltaTime = 1.0f / 60.0f;
  io.FontGlobalScale = pixel_scale;
  ImGui_ImplOpenGL3_NewFrame();
  ImGui::NewFrame();
  ImDrawList& list = *ImGui::GetForegroundDrawList();
  const Overlays& o = scene.overlays;
  const float scale = pixel_scale;
  bool any_scalar = false;
  for (const auto& s : scene.shapes) any_scalar = any_scalar || (s->visible && s->has_scalar());
  if (o.colorbar && any_scalar && scene.scalar.colors)
    draw_colorbar(list, scene, width, height, scale);
  if (o.shape_labels) {
    for (std::size_t i = 0; i < scene.shapes.size(); ++i) {
      const CellRect r = Renderer::cell_rect(scene, width, height, i);
      const std::string& name = scene.shapes[i]->name();
      const ImVec2 size = ImGui::CalcTextSize(name.c_str());
      list.AddText(ImVec2(static_cast<float>(r.x) + 0.5f * (static_cast<float>(r.width) - size.x),
                          static_cast<float>(r.y) + 6.0f * scale),
                   text_color(scene), name.c_str());
    }
  }
  if (!o.text.empty()) {
    float y = 8.0f * scale;
    for (const std::string& line : o.text) {
      const ImVec2 size = ImGui::CalcTextSize(line.c_str());
      list.AddRectFilled(ImVec2(6 * scale, y - 1), ImVec2(10 * scale + size.x, y + size.y + 1),
                         IM_COL32(255, 255, 255, 200));
      list.AddText(ImVec2(8 * scale, y), IM_COL32(20, 20, 20, 255), line.c_str());
      y += size.y + 2;
    }
  }
  if (o.plot && !o.plot_series.empty()) draw_plot(list, scene, width, height, scale);
  ImGui::Render();
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  ImGui::SetCurrentContext(previous == context_ ? nullptr : previous);
}

}  // namespace gics::render
