// SPDX-License-Identifier: MIT
// The 2D overlays (colorbar with ticks, shape names, text lines, the signature plot), drawn with
// Dear ImGui's OpenGL 3 backend into the panels of the frame's layout (layout.h), so they never
// cover a shape and screenshots include them; and the shapes' labels (ShapeView::labels), the
// one overlay drawn inside the cells, beside the points they name. Text is the embedded vector
// font (font.h), rasterized at the frame's pixel size.
#pragma once

#include "gics/render/layout.h"
#include "gics/render/scene.h"

struct ImGuiContext;

namespace gics::render {

class OverlayPainter {
 public:
  OverlayPainter();  // creates the ImGui context and its GL objects (needs a current context)
  ~OverlayPainter();
  OverlayPainter(const OverlayPainter&) = delete;
  OverlayPainter& operator=(const OverlayPainter&) = delete;

  /// Draws the scene's overlays into the panels of `layout`, a width×height frame (the
  /// framebuffer already bound).
  void draw(const Scene& scene, const FrameLayout& layout, int width, int height);

 private:
  void use_font(float pixels);  // rebuilds the atlas when the size changes

  ImGuiContext* context_ = nullptr;
  float font_pixels_ = 0.0f;
};

}  // namespace gics::render
