// SPDX-License-Identifier: MIT
// Golden images of small procedural scenes (EGL). They guard the look of every pass; the
// semantic tests in renderer_test.cpp guard what the pixels mean.
#include "golden.h"
#include "render_fixture.h"

#include "gics/core/mesh/procedural.h"

#include <cmath>

namespace gics::test {
namespace {

using namespace procedural;

class GoldenTest : public RenderTest {};

TEST_F(GoldenTest, SphereWithScalarAndIsolines) {
  const Mesh sphere = icosphere(1.0, 3);
  render::Scene scene = scene_of({&sphere});
  scene.shapes[0]->set_scalar(coordinate(sphere, 1));
  scene.scalar.min = -1.0f;
  scene.scalar.max = 1.0f;
  scene.scalar.isolines = true;
  scene.scalar.isoline_period = 0.25f;
  EXPECT_TRUE(matches_golden(renderer().render_image(scene, {160, 120, 2, false, false}),
                             "sphere_scalar_isolines"));
}

TEST_F(GoldenTest, TorusFlatWireframeCurveAndMarker) {
  const Mesh t = torus(1.0, 0.35, 32, 14);
  render::Scene scene = scene_of({&t});
  scene.flat_shading = true;
  scene.wireframe = true;
  render::Curve ring;
  for (int k = 0; k < 48; ++k) {
    const double a = 2.0 * M_PI * k / 48.0;
    ring.points.emplace_back(static_cast<float>(1.35 * std::cos(a)), 0.0f,
                             static_cast<float>(1.35 * std::sin(a)));
  }
  ring.closed = true;
  scene.shapes[0]->set_curves({ring});
  scene.shapes[0]->set_markers(
      {{Eigen::Vector3f(0.0f, 0.35f, 1.0f), {0.1f, 0.4f, 1.0f, 1.0f}, 14.0f}});
  EXPECT_TRUE(matches_golden(renderer().render_image(scene, {160, 120, 2, false, false}),
                             "torus_wireframe_curve"));
}

TEST_F(GoldenTest, GridWithColorbarAndLabels) {
  const Mesh sphere = icosphere(1.0, 2);
  const Mesh cyl = cylinder(0.5, 1.5, 24, 8);
  render::Scene scene = scene_of({&sphere, &cyl});
  scene.shapes[0]->set_scalar(coordinate(sphere, 0));
  scene.shapes[1]->set_scalar(coordinate(cyl, 1));
  scene.scalar.colormap = render::Colormap::coolwarm;
  scene.scalar.min = -1.0f;
  scene.scalar.max = 1.0f;
  scene.overlays.enabled = true;
  scene.overlays.colorbar_label = "value";
  EXPECT_TRUE(matches_golden(renderer().render_image(scene, {320, 160, 1, false, true}),
                             "grid_colorbar_labels"));
}

}  // namespace
}  // namespace gics::test
