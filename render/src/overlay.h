// SPDX-License-Identifier: MIT
// The 2D overlays (colorbar with ticks, shape names, text lines, the signature plot), drawn with
// Dear ImGui's OpenGL 3 backend into the frame being rendered, so screenshots include them.
#pragma once

#include "gics/render/renderer.h"
#include "gics/render/scene.h"

struct ImGuiContext;

namespace gics::render {

class OverlayPainter {
 public:
  OverlayPainter();  // creates the ImGui context and its GL objects (needs a current context)
  ~OverlayPainter();
  OverlayPainter(const OverlayPainter&) = delete;
  OverlayPainter& operator=(const OverlayPainter&) = delete;

  /// Draws the scene's overlays over a width×height frame (the framebuffer already bound).
  void draw(const Scene& scene, int width, int height, float pixel_scale);

 private:
  ImGuiContext* context_ = nullptr;
};

/// The colorbar's rectangle in a width×height frame (origin top left): the gradient runs from
/// the colormap's end at the top to its start at the bottom.
CellRect colorbar_rect(int width, int height, float pixel_scale);

}  // namespace gics::render
