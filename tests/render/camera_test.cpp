// SPDX-License-Identifier: MIT
// The camera's geometry, without GL: standard views, turntable, trackball, fit, zoom.
#include "gics/render/camera.h"
#include "gics/core/support/error.h"

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace gics::test {
namespace {

using render::Camera;

// Direction the camera looks along, in world coordinates.
glm::vec3 forward(const Camera& c) {
  return glm::normalize(c.target() - c.eye());
}
glm::vec3 up(const Camera& c) {
  return glm::vec3(glm::inverse(c.view_matrix()) * glm::vec4(0, 1, 0, 0));
}

void expect_near(const glm::vec3& a, const glm::vec3& b, float tol = 1e-5f) {
  EXPECT_NEAR(glm::length(a - b), 0.0f, tol)
      << a.x << ' ' << a.y << ' ' << a.z << " vs " << b.x << ' ' << b.y << ' ' << b.z;
}

TEST(Camera, StandardViewsLookAlongTheAxes) {
  Camera c;
  c.set_view(render::StandardView::front);
  expect_near(forward(c), {0, 0, -1});
  expect_near(up(c), {0, 1, 0});
  c.set_view(render::StandardView::right);
  expect_near(forward(c), {-1, 0, 0});
  c.set_view(render::StandardView::top);
  expect_near(forward(c), {0, -1, 0});
  EXPECT_THROW(render::parse_standard_view("diagonal"), InvalidArgument);
}

TEST(Camera, FaceLooksAgainstTheNormalWithinTheElevationLimits) {
  Camera c;
  c.face({1.0f, 0.0f, 0.0f});
  EXPECT_GT(glm::dot(forward(c), glm::vec3(-1.0f, 0.0f, 0.0f)), 0.9999f);
  c.face({0.0f, 0.2f, -1.0f});
  EXPECT_GT(glm::dot(-forward(c), glm::normalize(glm::vec3(0.0f, 0.2f, -1.0f))), 0.9999f);
  c.face({0.0f, 1.0f, 0.0f});  // straight up: seen from 50° above, not from the pole
  EXPECT_NEAR(std::asin(-forward(c).y), glm::radians(50.0f), 1e-4f);
  c.face({0.0f, -1.0f, 0.0f});
  EXPECT_NEAR(std::asin(-forward(c).y), glm::radians(-25.0f), 1e-4f);
}

TEST(Camera, FitPointsFramesAnElongatedShapeTighterThanItsSphere) {
  // A 4×1 box seen from the front in a 4:1 view: its bounding sphere (radius √17/2) is framed by
  // the view's height and wastes most of it; the projection of the points fills 94% of it.
  std::vector<glm::vec3> points;
  for (const float x : {-2.0f, 2.0f})
    for (const float y : {-0.5f, 0.5f})
      for (const float z : {-0.1f, 0.1f}) points.emplace_back(x, y, z);
  Camera by_points, by_sphere;
  by_points.set_view(render::StandardView::front);
  by_sphere.set_view(render::StandardView::front);
  by_points.fit_points(points, std::sqrt(17.0f) / 2.0f, 4.0f);
  by_sphere.fit(glm::vec3(0.0f), std::sqrt(17.0f) / 2.0f, 4.0f);
  EXPECT_LT(by_points.distance(), 0.5f * by_sphere.distance());
  const glm::mat4 pv = by_points.projection_matrix(4.0f) * by_points.view_matrix();
  float widest = 0.0f;
  for (const glm::vec3& p : points) {
    const glm::vec4 clip = pv * glm::vec4(p, 1.0f);
    widest = std::max({widest, std::abs(clip.x / clip.w), std::abs(clip.y / clip.w)});
    EXPECT_LE(std::abs(clip.x / clip.w), 1.0f);
    EXPECT_LE(std::abs(clip.y / clip.w), 1.0f);
  }
  EXPECT_NEAR(widest, 0.94f, 0.01f);
}

TEST(Camera, FitPointsForAnyAspectKeepsTheShapeWholeAndFilledInEveryView) {
  // The 4x1 box framed for its own aspect: in a view of any aspect, from 1:5 to 5:1 (a cell
  // after any layout change), every corner is inside and the limiting side is 94% filled.
  std::vector<glm::vec3> points;
  for (const float x : {-2.0f, 2.0f})
    for (const float y : {-0.5f, 0.5f})
      for (const float z : {-0.1f, 0.1f}) points.emplace_back(x, y, z);
  for (const bool ortho : {false, true}) {
    Camera c;
    c.set_view(render::StandardView::front);
    c.set_orthographic(ortho);
    c.fit_points(points, std::sqrt(17.0f) / 2.0f);
    EXPECT_NEAR(c.frame_aspect(), 4.0f, 0.2f);
    for (const float aspect : {0.2f, 0.5f, 1.0f, 2.0f, 4.0f, 5.0f}) {
      const glm::mat4 pv = c.projection_matrix(aspect) * c.view_matrix();
      float widest = 0.0f;
      for (const glm::vec3& p : points) {
        const glm::vec4 clip = pv * glm::vec4(p, 1.0f);
        EXPECT_LE(std::abs(clip.x / clip.w), 1.0f) << aspect;
        EXPECT_LE(std::abs(clip.y / clip.w), 1.0f) << aspect;
        widest = std::max({widest, std::abs(clip.x / clip.w), std::abs(clip.y / clip.w)});
      }
      EXPECT_NEAR(widest, 0.94f, 0.02f) << aspect << (ortho ? " orthographic" : "");
    }
  }
}

TEST(Camera, AppliedToAFramingKeepsTheZoomAndTheOrientation) {
  Camera shared = Camera::from_spherical(30.0f, 10.0f, 3.0f), frame;
  shared.fit(glm::vec3(0.0f), 1.0f);
  frame.fit(glm::vec3(0.0f), 0.25f);  // a shape a quarter the size, framed alone
  shared.zoom(0.5f);                  // the user zooms in twice
  const Camera c = shared.applied_to(frame);
  EXPECT_NEAR(c.distance(), 0.5f * frame.distance(), 1e-5f);
  EXPECT_NEAR(glm::length(glm::normalize(c.eye() - c.target()) -
                          glm::normalize(shared.eye() - shared.target())),
              0.0f, 1e-5f);
}

TEST(Camera, TurntableKeepsTheWorldUpAndStopsShortOfThePoles) {
  Camera c = Camera::from_spherical(0, 0, 3);
  c.turntable(0.7f, 0.3f);
  // No roll: the camera's right axis stays horizontal.
  const glm::vec3 right = glm::cross(forward(c), up(c));
  EXPECT_NEAR(right.y, 0.0f, 1e-5f);
  EXPECT_NEAR(glm::length(c.eye() - c.target()), 3.0f, 1e-4f);
  for (int i = 0; i < 100; ++i) c.turntable(0.0f, 0.1f);  // try to go over the top
  EXPECT_LT(std::abs(forward(c).y), std::sin(glm::radians(89.5f)));
}

TEST(Camera, TrackballRotatesTheViewAndKeepsTheDistance) {
  Camera c = Camera::from_spherical(0, 0, 3);
  const glm::vec3 before = forward(c);
  c.trackball({0.0f, 0.0f}, {0.0f, 0.0f});
  expect_near(forward(c), before);  // no drag, no turn
  c.trackball({0.0f, 0.0f}, {0.5f, 0.0f});
  EXPECT_LT(glm::dot(forward(c), before), 0.99f);
  EXPECT_NEAR(glm::length(c.eye() - c.target()), 3.0f, 1e-4f);
  // Dragging right turns the scene right: the camera moves to the left (towards -x).
  EXPECT_LT(c.eye().x, 0.0f);
}

TEST(Camera, FitFramesTheSphereInTheView) {
  Camera c;
  c.fit({1.0f, 2.0f, 3.0f}, 2.0f);
  const glm::mat4 m = c.projection_matrix(1.0f) * c.view_matrix();
  // Points on the framed sphere, seen from anywhere the camera's orbit reaches, land in the view.
  for (const glm::vec3 d : {glm::vec3(1, 0, 0), glm::vec3(0, 1, 0), glm::vec3(0, 0, 1),
                            glm::vec3(-1, 0, 0), glm::vec3(0, -1, 0)}) {
    const glm::vec4 clip = m * glm::vec4(glm::vec3(1, 2, 3) + 2.0f * d, 1.0f);
    ASSERT_GT(clip.w, 0.0f);
    EXPECT_LE(std::abs(clip.x / clip.w), 1.0f);
    EXPECT_LE(std::abs(clip.y / clip.w), 1.0f);
    EXPECT_LE(std::abs(clip.z / clip.w), 1.0f);  // within the clip planes
  }
  const float d = c.distance();
  c.zoom(0.5f);
  EXPECT_NEAR(c.distance(), 0.5f * d, 1e-4f);
  c.zoom(1e-9f);  // clamped, never through the target
  EXPECT_GT(c.distance(), 0.0f);
}

TEST(Camera, FitInANarrowViewFramesTheSphereHorizontally) {
  for (const float aspect : {0.25f, 0.6f, 1.0f, 2.0f}) {
    Camera c = Camera::from_spherical(0, 0, 1);
    c.fit({0.0f, 0.0f, 0.0f}, 1.0f, aspect);
    const glm::mat4 m = c.projection_matrix(aspect) * c.view_matrix();
    for (const glm::vec3 p :
         {glm::vec3(1, 0, 0), glm::vec3(-1, 0, 0), glm::vec3(0, 1, 0), glm::vec3(0, -1, 0)}) {
      const glm::vec4 clip = m * glm::vec4(p, 1.0f);
      EXPECT_LE(std::abs(clip.x / clip.w), 1.0f) << aspect;
      EXPECT_LE(std::abs(clip.y / clip.w), 1.0f) << aspect;
    }
  }
}

TEST(Camera, BadSphericalParametersAreRefused) {
  EXPECT_THROW(Camera::from_spherical(0, 0, -1), InvalidArgument);
  EXPECT_THROW(Camera::from_spherical(NAN, 0, 1), InvalidArgument);
}

}  // namespace
}  // namespace gics::test
