// SPDX-License-Identifier: MIT
#include "render_fixture.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace gics::test {

std::unique_ptr<render::GlContext> RenderTest::context_;
std::unique_ptr<render::Renderer> RenderTest::renderer_;

void RenderTest::SetUpTestSuite() {
  if (!context_) {
    context_ = render::create_context(render::ContextBackend::egl);
    renderer_ = std::make_unique<render::Renderer>();
  }
}

void RenderTest::TearDownTestSuite() {
  // Kept for the whole program: contexts are costly and tests share them.
}

render::Scene RenderTest::scene_of(const std::vector<const Mesh*>& meshes) {
  render::Scene scene;
  int i = 0;
  for (const Mesh* mesh : meshes)
    scene.shapes.push_back(
        std::make_shared<render::ShapeView>("shape" + std::to_string(i++), *mesh));
  scene.overlays.enabled = false;
  scene.fit_all(1.0f);  // framed for square cells, as the goldens were drawn
  return scene;
}

std::vector<float> coordinate(const Mesh& mesh, int axis) {
  std::vector<float> v(static_cast<std::size_t>(mesh.n_vertices()));
  for (int i = 0; i < mesh.n_vertices(); ++i)
    v[static_cast<std::size_t>(i)] = static_cast<float>(mesh.V()(i, axis));
  return v;
}

int channel_distance(const std::uint8_t* pixel, const render::Rgba& color) {
  int worst = 0;
  for (int c = 0; c < 4; ++c)
    worst = std::max(worst, std::abs(static_cast<int>(pixel[c]) -
                                     static_cast<int>(std::lround(color[c] * 255.0f))));
  return worst;
}

int count_not(const render::Image& image, int x0, int y0, int x1, int y1, const render::Rgba& color,
              int tolerance) {
  int n = 0;
  for (int y = std::max(0, y0); y < std::min(image.height, y1); ++y)
    for (int x = std::max(0, x0); x < std::min(image.width, x1); ++x)
      if (channel_distance(image.pixel(x, y), color) > tolerance) ++n;
  return n;
}

bool region_is(const render::Image& image, int x0, int y0, int x1, int y1,
               const render::Rgba& color, int tolerance) {
  return count_not(image, x0, y0, x1, y1, color, tolerance) == 0;
}

}  // namespace gics::test
