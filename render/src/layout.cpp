// SPDX-License-Identifier: MIT
#include "gics/render/layout.h"

#include "gics/render/scene.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gics::render {
namespace {

int px(float v) {
  return static_cast<int>(std::lround(v));
}

// The grid's column count: Scene::columns when set, else the count at which the shapes,
// framed as they were last fitted (Scene::layout_aspect), show largest (the smallest
// of them, by the geometric mean of its sides); within 3% of that, a count that fills every
// row wins. Picks and camera moves leave it alone: only the shapes, a fit and the frame count.
int choose_columns(const Scene& scene, const std::vector<std::size_t>& shown, int width, int height,
                   int title) {
  const int n = static_cast<int>(shown.size());
  if (scene.columns > 0) return std::min(scene.columns, n);
  std::vector<float> aspects;
  for (const std::size_t i : shown) aspects.push_back(scene.layout_aspect(i));
  const auto shape_size = [&](int c) {
    const int r = (n + c - 1) / c;
    const float w = static_cast<float>(width) / static_cast<float>(c);
    const float h = static_cast<float>(height) / static_cast<float>(r) - static_cast<float>(title);
    if (!(w > 0.0f) || !(h > 0.0f)) return 0.0f;
    float smallest = std::numeric_limits<float>::max();
    for (const float a : aspects) {  // the shape's box scaled into the cell: height × aspect
      const float shown_h = std::min(h, w / a);
      smallest = std::min(smallest, shown_h * std::sqrt(a));
    }
    return smallest;
  };
  int best = 1;
  for (int c = 2; c <= n; ++c)
    if (shape_size(c) > shape_size(best)) best = c;
  int full = 0;
  for (int c = 1; c <= n; ++c)
    if (n % c == 0 && shape_size(c) >= 0.97f * shape_size(best) &&
        (full == 0 || shape_size(c) > shape_size(full)))
      full = c;
  return full > 0 ? full : best;
}

}  // namespace

std::vector<CellRect> FrameLayout::overlay_rects() const {
  std::vector<CellRect> rects;
  for (const CellRect& r : {plot, colorbar_panel, text})
    if (!r.empty()) rects.push_back(r);
  for (const CellRect& r : titles)
    if (!r.empty()) rects.push_back(r);
  return rects;
}

FrameLayout layout_frame(const Scene& scene, int width, int height, float pixel_scale,
                         bool overlays) {
  FrameLayout L;
  const float s = pixel_scale > 0.0f && std::isfinite(pixel_scale) ? pixel_scale : 1.0f;
  L.scale = s;
  L.font_pixels = std::max(6.0f, std::round(kFontPixels * s));
  const float f = L.font_pixels;
  if (width <= 0 || height <= 0) return L;
  const Overlays& o = scene.overlays;
  const bool on = overlays && o.enabled;
  bool any_scalar = false;
  for (const auto& shape : scene.shapes)
    any_scalar = any_scalar || (shape->visible && shape->has_scalar());
  const bool reserve = on && o.reserve_panels;
  const bool want_colorbar = on && o.colorbar && ((any_scalar && scene.scalar.colors) || reserve);
  const bool want_plot = on && o.plot && (!o.plot_series.empty() || reserve);
  const bool want_text = on && (!o.text.empty() || reserve);
  const bool want_titles = on && o.shape_labels;
  const int m = px(8.0f * s);

  // The bottom band: text lines at its left, the colorbar (label, gradient, ticks) centred.
  int band = 0;
  if (want_colorbar || want_text) {
    int text_w = 0, text_h = 0;
    if (want_text) {
      float w = 0.0f;
      for (const std::string& line : o.text) w = std::max(w, text_width(line, f));
      text_w = px(w + 8.0f * s);
      const std::size_t lines = std::max(o.text.size(), std::size_t{reserve ? 2u : 0u});
      text_h = px(static_cast<float>(lines) * 1.3f * f + 4.0f * s);
    }
    int bar_w = 0, bar_h = 0, label_w = 0, block_w = 0, block_h = 0;
    if (want_colorbar) {
      label_w = o.colorbar_label.empty() ? 0 : px(text_width(o.colorbar_label, f) + 10.0f * s);
      const int end_pad = px(1.8f * f);  // half a tick label beyond each end of the gradient
      bar_w = std::clamp(px(0.3f * static_cast<float>(width)), px(80.0f * s), px(360.0f * s));
      bar_w = std::min(bar_w, width - 2 * m - label_w - 2 * end_pad);
      bar_h = px(0.8f * f);
      block_w = label_w + bar_w + 2 * end_pad;
      block_h = bar_h + px(6.0f * s) + px(1.2f * f);
      if (bar_w < px(40.0f * s)) block_w = 0;  // no room for a readable gradient
    }
    const bool side_by_side = text_w + block_w + 3 * m <= width;
    band = side_by_side ? std::max(text_h, block_h) + 2 * m : text_h + block_h + 3 * m;
    // Reserved: room for two lines of up to 45% of the width beside the colorbar (else above
    // it), so that the readout a pick brings does not move the cells.
    if (reserve && block_w > 0) {
      const bool room_beside = px(0.45f * static_cast<float>(width)) + block_w + 3 * m <= width;
      band = std::max(band,
                      room_beside ? std::max(text_h, block_h) + 2 * m : text_h + block_h + 3 * m);
    }
    if (band > height / 3) band = 0;  // too small a frame for a band: leave it to the shapes
    if (band > 0) {
      const int top = height - band + m;
      if (want_text && !o.text.empty()) L.text = {m, top, text_w, text_h};
      if (block_w > 0 && any_scalar && scene.scalar.colors) {  // reserved alone: left blank
        int x = std::max((width - block_w) / 2, side_by_side && want_text ? text_w + 2 * m : m);
        x = std::min(x, width - m - block_w);
        const int y = side_by_side || !want_text ? top : top + text_h + m;
        L.colorbar_panel = {x, y, block_w, block_h};
        L.colorbar = {x + label_w + px(1.8f * f), y, bar_w, bar_h};
      }
    }
  }
  const int above = height - band;

  // The plot: a panel at the right of a landscape frame, below the grid in a portrait one.
  CellRect grid{0, 0, width, above};
  if (want_plot) {
    if (width >= above) {
      int pw = std::clamp(px(0.3f * static_cast<float>(width)), px(220.0f * s), px(520.0f * s));
      pw = std::min(pw, px(0.45f * static_cast<float>(width)));
      const int ph = std::min(above - 2 * m, px(0.8f * static_cast<float>(pw)));
      if (pw - m >= px(120.0f * s) && ph >= px(90.0f * s)) {
        L.plot = {width - pw, (above - ph) / 2, pw - m, ph};
        grid.width = width - pw;
      }
    } else {
      const int ph = std::clamp(px(0.3f * static_cast<float>(above)), px(160.0f * s),
                                std::max(px(160.0f * s), px(0.45f * static_cast<float>(above))));
      if (width - 2 * m >= px(120.0f * s) && ph < above / 2) {
        L.plot = {m, above - ph, width - 2 * m, ph - m};
        grid.height = above - ph;
      }
    }
  }

  // Only visible shapes get a cell: hiding one closes its gap.
  std::vector<std::size_t> shown;
  for (std::size_t i = 0; i < scene.shapes.size(); ++i)
    if (scene.shapes[i]->visible) shown.push_back(i);
  L.cells.resize(scene.shapes.size());
  L.titles.resize(scene.shapes.size());
  const int k = static_cast<int>(shown.size());
  if (k == 0) return L;
  const int title = want_titles ? px(1.6f * f) : 0;
  const int c = choose_columns(scene, shown, grid.width, grid.height, title);
  const int r = (k + c - 1) / c;
  L.columns = c;
  L.rows = r;
  // Tight cells (Scene::tight_cells): no taller than the shapes need at the cell's full width, no
  // wider than they need at that height (Scene::layout_aspect), the grid centred in its room, so a
  // figure has no bands of white between the shapes and around them that the room does not
  // force. No shape shrinks by it: each still fills its cell in its limiting direction.
  float need_h = 0.0f, need_w = 0.0f;
  const float w0 = static_cast<float>(grid.width) / static_cast<float>(c);
  const float h0 =
      static_cast<float>(grid.height) / static_cast<float>(r) - static_cast<float>(title);
  for (const std::size_t i : shown) need_h = std::max(need_h, w0 / scene.layout_aspect(i));
  const float h1 = scene.tight_cells ? std::min(h0, need_h) : h0;
  for (const std::size_t i : shown) need_w = std::max(need_w, h1 * scene.layout_aspect(i));
  const float w1 = scene.tight_cells ? std::min(w0, need_w) : w0;
  const int cell_w = std::max(1, px(w1)), row_h = std::max(1, px(h1) + title);
  const int left = grid.x + (grid.width - c * cell_w) / 2;
  const int top = grid.y + (grid.height - r * row_h) / 2;
  for (int i = 0; i < k; ++i) {
    const int row = i / c, col = i % c;
    const int in_row = row == r - 1 ? k - c * (r - 1) : c;
    // An incomplete last row is centred: half a cell of offset per missing cell.
    const int x0 = left + col * cell_w + (c - in_row) * cell_w / 2;
    const int y0 = top + row * row_h;
    const int t = std::min(title, row_h);
    const std::size_t shape = shown[static_cast<std::size_t>(i)];
    if (want_titles) L.titles[shape] = {x0, y0, cell_w, t};
    L.cells[shape] = {x0, y0 + t, cell_w, row_h - t};
  }
  return L;
}

}  // namespace gics::render
