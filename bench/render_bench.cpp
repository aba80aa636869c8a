// SPDX-License-Identifier: MIT
// Renderer speed on this machine's software rasterizer (Mesa llvmpipe through EGL): the frame
// time of a 100k-face mesh with a scalar field, isolines and wireframe at 1920x1080, and the time
// to export a 4K screenshot (with and without 2x supersampling). glFinish ends every frame.
#include "gics/core/mesh/procedural.h"
#include "gics/render/context.h"
#include "gics/render/renderer.h"

#include <benchmark/benchmark.h>
#include <epoxy/gl.h>

#include <cmath>
#include <memory>

namespace {

using namespace gics;

struct Fixture {
  std::unique_ptr<render::GlContext> context = render::create_context(render::ContextBackend::egl);
  render::Renderer renderer;
  Mesh mesh = procedural::uv_sphere(1.0, 224, 224);  // 2·224·223 ≈ 100k faces
  render::Scene scene;
  GLuint framebuffer = 0, color = 0, depth = 0;

  Fixture() {
    scene.shapes.push_back(std::make_shared<render::ShapeView>("sphere", mesh));
    std::vector<float> y(static_cast<std::size_t>(mesh.n_vertices()));
    for (int v = 0; v < mesh.n_vertices(); ++v)
      y[static_cast<std::size_t>(v)] = static_cast<float>(mesh.V()(v, 1));
    scene.shapes[0]->set_scalar(y);
    scene.scalar.min = -1.0f;
    scene.scalar.isolines = true;
    scene.scalar.isoline_period = 0.1f;
    scene.fit_all();
    // A window-sized framebuffer, as the viewer's QOpenGLWidget hands the renderer.
    glGenFramebuffers(1, &framebuffer);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
    glGenRenderbuffers(1, &color);
    glBindRenderbuffer(GL_RENDERBUFFER, color);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, 1920, 1080);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, color);
    glGenRenderbuffers(1, &depth);
    glBindRenderbuffer(GL_RENDERBUFFER, depth);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, 1920, 1080);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    renderer.draw(scene, 1920, 1080, framebuffer);  // uploads the buffers: not part of a frame
    glFinish();
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void BM_Frame100kFaces1080p(benchmark::State& state) {
  Fixture& f = fixture();
  f.scene.wireframe = state.range(0) != 0;
  for (auto _ : state) {
    f.scene.camera.turntable(0.01f, 0.0f);
    f.renderer.draw(f.scene, 1920, 1080, f.framebuffer);
    glFinish();
  }
  state.counters["faces"] = static_cast<double>(f.mesh.n_faces());
  state.SetLabel(state.range(0) ? "with wireframe" : "scalar + isolines");
}
BENCHMARK(BM_Frame100kFaces1080p)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Pick100kFaces1080p(benchmark::State& state) {
  Fixture& f = fixture();
  for (auto _ : state) benchmark::DoNotOptimize(f.renderer.pick(f.scene, 1920, 1080, 960, 540));
}
BENCHMARK(BM_Pick100kFaces1080p)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Export4K(benchmark::State& state) {
  Fixture& f = fixture();
  const int supersample = static_cast<int>(state.range(0));
  for (auto _ : state)
    benchmark::DoNotOptimize(
        f.renderer.render_image(f.scene, {3840, 2160, supersample, false, true}));
  state.SetLabel(supersample > 1 ? "3840x2160, 2x supersampling" : "3840x2160");
}
BENCHMARK(BM_Export4K)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

// The figure at 4K: three shapes in a row with isocontour curves, markers, every panel (plot
// with 100 samples, legend and marks, colorbar, titles) and text at figure_scale (3 at 4K,
// so the font atlas is rebuilt at 45 px·supersampling once, then reused).
void BM_Figure4K(benchmark::State& state) {
  Fixture& f = fixture();
  const int supersample = static_cast<int>(state.range(0));
  render::Scene scene = f.scene;
  scene.shapes = {f.scene.shapes[0], f.scene.shapes[0], f.scene.shapes[0]};
  std::vector<render::Curve> curves;
  for (int k = 1; k <= 14; ++k) {
    render::Curve c;
    const float y = -1.0f + 2.0f * static_cast<float>(k) / 15.0f, r = std::sqrt(1.0f - y * y);
    for (int i = 0; i < 128; ++i) {
      const float a = 6.2831853f * static_cast<float>(i) / 128.0f;
      c.points.emplace_back(r * std::cos(a), y, r * std::sin(a));
    }
    c.closed = true;
    curves.push_back(std::move(c));
  }
  scene.shapes[0]->set_curves(curves);
  scene.shapes[0]->set_markers({{Eigen::Vector3f(0.0f, 1.0f, 0.0f), {1, 0.3f, 0.1f, 1}, 12.0f}});
  scene.columns = 3;
  scene.overlays.colorbar_label = "D_GICS to the source";
  scene.overlays.plot = true;
  scene.overlays.plot_title = "GICS signature of sphere v:0";
  scene.overlays.plot_x_label = "geodesic radius r (mesh units)";
  scene.overlays.plot_y_label = "isocontour length (mesh units)";
  render::PlotSeries series;
  for (int i = 1; i <= 100; ++i) {
    const float r = 3.14159f * std::pow(static_cast<float>(i) / 100.0f, 4.0f);
    series.x.push_back(r);
    series.y.push_back(6.2831853f * std::sin(r));
  }
  scene.overlays.plot_series = {series};
  for (int k = 1; k <= 14; ++k)
    scene.overlays.plot_marks.push_back({0.22f * static_cast<float>(k), {0, 0, 0, 1}});
  scene.fit_all();
  const float scale = render::figure_scale(3840, 2160);
  for (auto _ : state)
    benchmark::DoNotOptimize(
        f.renderer.render_image(scene, {3840, 2160, supersample, false, true, scale}));
  f.scene.shapes[0]->set_curves({});
  f.scene.shapes[0]->set_markers({});
  state.SetLabel(supersample > 1 ? "3 shapes, 3840x2160, 2x supersampling" : "3 shapes, 3840x2160");
}
BENCHMARK(BM_Figure4K)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
