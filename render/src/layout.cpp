// SPDX-License-Identifier: MIT
#include "gics/render/layout.h"

#include "gics/render/scene.h"

#include <algorithm>
#include <cmath>

namespace gics::render {
namespace {

int px(float v) {
  return static_cast<int>(std::lround(v));
}

// The grid's column count: Scene::columns when set, else the count whose cells (taken as
// square, the common shape of a framed mesh) are largest; within 10% of that, a count that
// fills every row wins.
int choose_columns(const Scene& scene, int n, int width, int height, int title) {
  if (scene.columns > 0) return std::min(scene.columns, n);
  const auto cell_size = [&](int c) {
    const int r = (n + c - 1) / c;
    return std::min(static_cast<float>(width) / static_cast<float>(c),
                    static_cast<float>(height) / static_cast<float>(r) - static_cast<float>(title));
  };
  int best = 1;
  for (int c = 2; c <= n; ++c)
    if (cell_size(c) > cell_size(best)) best = c;
  int full = 0;
  for (int c = 1; c <= n; ++c)
    if (n % c == 0 && cell_size(c) >= 0.9f * cell_size(best) &&
        (full == 0 || cell_size(c) > cell_size(full)))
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
  const bool want_colorbar = on && o.colorbar && any_scalar && scene.scalar.colors;
  const bool want_plot = on && o.plot && !o.plot_series.empty();
  const bool want_text = on && !o.text.empty();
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
      text_h = px(static_cast<float>(o.text.size()) * 1.3f * f + 4.0f * s);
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
    if (band > height / 3) band = 0;  // too small a frame for a band: leave it to the shapes
    if (band > 0) {
      const int top = height - band + m;
      if (want_text) L.text = {m, top, text_w, text_h};
      if (block_w > 0) {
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
  const int c = choose_columns(scene, k, grid.width, grid.height, title);
  const int r = (k + c - 1) / c;
  L.columns = c;
  L.rows = r;
  for (int i = 0; i < k; ++i) {
    const int row = i / c, col = i % c;
    const int in_row = row == r - 1 ? k - c * (r - 1) : c;
    // An incomplete last row is centred: half a cell of offset per missing cell.
    const int x0 = grid.x + (2 * col + (c - in_row)) * grid.width / (2 * c);
    const int x1 = grid.x + (2 * (col + 1) + (c - in_row)) * grid.width / (2 * c);
    const int y0 = grid.y + row * grid.height / r, y1 = grid.y + (row + 1) * grid.height / r;
    const int t = std::min(title, y1 - y0);
    const std::size_t shape = shown[static_cast<std::size_t>(i)];
    if (want_titles) L.titles[shape] = {x0, y0, x1 - x0, t};
    L.cells[shape] = {x0, y0 + t, x1 - x0, y1 - y0 - t};
  }
  return L;
}

}  // namespace gics::render
