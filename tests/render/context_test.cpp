// SPDX-License-Identifier: MIT
// The two context providers draw the same scene: EGL surfaceless and a hidden GLFW window
// (run under xvfb-run by ctest; skipped where no display can be opened).
#include "golden.h"

#include "gics/core/mesh/procedural.h"
#include "gics/render/context.h"
#include "gics/render/renderer.h"

#include <gtest/gtest.h>

namespace gics::test {
namespace {

render::Image draw_with(render::ContextBackend backend) {
  const auto context = render::create_context(backend);
  render::Renderer renderer;
  const Mesh sphere = procedural::icosphere(1.0, 3);
  render::Scene scene;
  scene.shapes.push_back(std::make_shared<render::ShapeView>("sphere", sphere));
  std::vector<float> y(static_cast<std::size_t>(sphere.n_vertices()));
  for (int v = 0; v < sphere.n_vertices(); ++v)
    y[static_cast<std::size_t>(v)] = static_cast<float>(sphere.V()(v, 1));
  scene.shapes[0]->set_scalar(y);
  scene.scalar.min = -1.0f;
  scene.scalar.isolines = true;
  scene.scalar.isoline_period = 0.2f;
  scene.wireframe = true;
  scene.fit_all();
  return renderer.render_image(scene, {200, 150, 2, false, true});
}

TEST(ContextTest, EglAndGlfwDrawTheSameScene) {
  const render::Image egl = draw_with(render::ContextBackend::egl);
  render::Image glfw;
  try {
    glfw = draw_with(render::ContextBackend::glfw);
  } catch (const render::RenderError& e) {
    GTEST_SKIP() << "no GLFW window here: " << e.what();
  }
  ASSERT_EQ(glfw.width, egl.width);
  ASSERT_EQ(glfw.height, egl.height);
  // The same rasterizer family behind both; allow drivers to differ on a few edge pixels.
  EXPECT_LE(bad_pixels(egl, glfw, 24), egl.width * egl.height / 200);
}

TEST(ContextTest, UnknownBackendNameIsRefused) {
  EXPECT_THROW(render::parse_context_backend("vulkan"), InvalidArgument);
  EXPECT_EQ(render::parse_context_backend("egl"), render::ContextBackend::egl);
}

}  // namespace
}  // namespace gics::test
