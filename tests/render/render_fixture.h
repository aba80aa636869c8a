// SPDX-License-Identifier: MIT
// Shared set-up of the render tests: one EGL context and renderer per test program, scenes of
// small procedural meshes, and pixel helpers.
#pragma once

#include "gics/core/mesh/mesh.h"
#include "gics/render/context.h"
#include "gics/render/renderer.h"

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include <memory>

namespace gics::test {

class RenderTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite();
  static void TearDownTestSuite();
  static render::Renderer& renderer() { return *renderer_; }

  /// A scene of the given meshes, white background, fitted cameras.
  static render::Scene scene_of(const std::vector<const Mesh*>& meshes);

 private:
  static std::unique_ptr<render::GlContext> context_;
  static std::unique_ptr<render::Renderer> renderer_;
};

/// One coordinate of every vertex, as a per-vertex scalar.
std::vector<float> coordinate(const Mesh& mesh, int axis);
/// Largest per-channel difference between a pixel and a colour in [0, 1].
int channel_distance(const std::uint8_t* pixel, const render::Rgba& color);
/// True when every pixel of the rectangle equals `color` to within `tolerance` per channel.
bool region_is(const render::Image& image, int x0, int y0, int x1, int y1,
               const render::Rgba& color, int tolerance);
/// Number of pixels that differ from `color` by more than `tolerance` in some channel.
int count_not(const render::Image& image, int x0, int y0, int x1, int y1, const render::Rgba& color,
              int tolerance);

}  // namespace gics::test
