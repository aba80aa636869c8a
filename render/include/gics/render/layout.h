// SPDX-License-Identifier: MIT
// Where everything of a frame goes: a grid of shape cells (each a title band above its 3D
// viewport), the signature plot's panel, the colorbar's band and the text lines. Panels sit
// beside or below the grid and never over a cell, so no overlay covers geometry. Text, margins
// and panels grow with the frame's pixel scale, so a figure rendered 4x larger reads the same.
#pragma once

#include <string_view>
#include <vector>

namespace gics::render {

struct Scene;

/// A rectangle in pixels, origin at the top left of the frame.
struct CellRect {
  int x = 0, y = 0, width = 0, height = 0;
  bool empty() const { return width <= 0 || height <= 0; }
  /// True when the two rectangles share an interior point.
  bool overlaps(const CellRect& o) const {
    return !empty() && !o.empty() && x < o.x + o.width && o.x < x + width && y < o.y + o.height &&
           o.y < y + height;
  }
};

/// Height of overlay text in pixels at pixel scale 1 (DejaVu Sans, see font.h).
constexpr float kFontPixels = 15.0f;

struct FrameLayout {
  int columns = 1, rows = 1;
  std::vector<CellRect> cells;   ///< each shape's 3D viewport (empty for a hidden shape)
  std::vector<CellRect> titles;  ///< each shape's name band, just above its viewport
  CellRect plot;                 ///< the signature plot's panel (empty: no plot)
  CellRect colorbar;             ///< the gradient itself, horizontal (empty: no colorbar)
  CellRect colorbar_panel;       ///< the gradient with its label and tick labels
  CellRect text;                 ///< the text lines (empty: none)
  float scale = 1.0f;            ///< the pixel scale the layout was made for
  float font_pixels = kFontPixels;

  /// Every overlay rectangle (plot, colorbar panel, text, titles), for overlap checks.
  std::vector<CellRect> overlay_rects() const;
};

/// The layout of `scene` in a width×height frame at `pixel_scale` (text, margins and marker
/// sizes multiply by it). `overlays` false (an export without overlays) gives the whole frame
/// to the grid. The grid has a cell for each visible shape (a hidden one leaves no gap); its
/// column count is Scene::columns when set, else the one at which the shapes, framed as they
/// were last fitted (Scene::layout_aspect), show largest (within 3%, one that fills every
/// row). With Scene::tight_cells, cells are no larger than those framings need and the grid is
/// centred in its room; an incomplete last row is centred, so no empty cell shows.
/// Overlays::reserve_panels keeps the panels' places while they are empty.
FrameLayout layout_frame(const Scene& scene, int width, int height, float pixel_scale = 1.0f,
                         bool overlays = true);

/// Width in pixels of `text` (UTF-8) in the overlay font at `font_pixels`.
float text_width(std::string_view text, float font_pixels);

}  // namespace gics::render
