// SPDX-License-Identifier: MIT
#include "gics/render/camera.h"

#include "gics/core/support/error.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <string>

namespace gics::render {
namespace {

const glm::vec3 kUp(0.0f, 1.0f, 0.0f);

glm::quat spherical_orientation(float azimuth, float elevation) {
  return glm::angleAxis(azimuth, kUp) * glm::angleAxis(-elevation, glm::vec3(1.0f, 0.0f, 0.0f));
}

// A point of the cell on Shoemake's arcball (the unit sphere, with a hyperbolic sheet outside).
glm::vec3 arcball_point(const glm::vec2& p) {
  const float r2 = glm::dot(p, p);
  if (r2 <= 0.5f) return {p.x, p.y, std::sqrt(1.0f - r2)};
  return glm::normalize(glm::vec3(p.x, p.y, 0.5f / std::sqrt(r2)));
}

}  // namespace

StandardView parse_standard_view(std::string_view name) {
  if (name == "front") return StandardView::front;
  if (name == "back") return StandardView::back;
  if (name == "left") return StandardView::left;
  if (name == "right") return StandardView::right;
  if (name == "top") return StandardView::top;
  if (name == "bottom") return StandardView::bottom;
  throw InvalidArgument("unknown view '" + std::string(name) +
                        "' (expected front, back, left, right, top or bottom)");
}

Camera::Camera() : orientation_(spherical_orientation(glm::radians(30.0f), glm::radians(20.0f))) {}

Camera Camera::from_spherical(float azimuth_deg, float elevation_deg, float distance) {
  if (!(distance > 0.0f) || !std::isfinite(distance) || !std::isfinite(azimuth_deg) ||
      !std::isfinite(elevation_deg))
    throw InvalidArgument("camera: azimuth and elevation must be finite and the distance positive");
  Camera camera;
  camera.orientation_ = spherical_orientation(
      glm::radians(azimuth_deg), glm::radians(std::clamp(elevation_deg, -90.0f, 90.0f)));
  camera.distance_ = distance;
  return camera;
}

void Camera::fit(const glm::vec3& center, float radius, float aspect) {
  target_ = center;
  radius_ = radius > 0.0f && std::isfinite(radius) ? radius : 1.0f;
  // The half-angle of the narrower side of the view frames the sphere.
  float half = 0.5f * fov_y_;
  if (aspect > 0.0f && aspect < 1.0f && std::isfinite(aspect))
    half = std::atan(aspect * std::tan(half));
  distance_ = 1.08f * radius_ / std::sin(half);
  frame_aspect_ = aspect > 0.0f && aspect < 1.0f && std::isfinite(aspect) ? aspect : 1.0f;
  fit_distance_ = distance_;
}

void Camera::fit_points(std::span<const glm::vec3> points, float radius, float aspect) {
  const glm::quat to_camera = glm::inverse(orientation_);
  float a = aspect;
  if (!(a > 0.0f) || !std::isfinite(a)) {  // the aspect of the points' own projection
    float x = 0.0f, y = 0.0f;
    for (const glm::vec3& p : points) {
      const glm::vec3 c = to_camera * p;
      x = std::max(x, std::abs(c.x));
      y = std::max(y, std::abs(c.y));
    }
    a = y > 0.0f && x > 0.0f ? std::clamp(x / y, 0.1f, 10.0f) : 1.0f;
  }
  fit(glm::vec3(0.0f), radius, a);
  frame_aspect_ = a;
  if (points.empty()) return;
  const float ty = std::tan(0.5f * fov_y_), tx = a * ty;
  constexpr float kFill = 0.94f;  // the projection's share of the narrower side
  float distance = 0.0f, half_height = 0.0f;
  for (const glm::vec3& p : points) {
    const glm::vec3 c = to_camera * p;  // x right, y up, z towards the eye
    distance = std::max(distance, c.z + std::max(std::abs(c.x) / tx, std::abs(c.y) / ty) / kFill);
    half_height = std::max(half_height, std::max(std::abs(c.x) / a, std::abs(c.y)) / kFill);
  }
  // Orthographic views show distance·tan(fov/2) above the target: frame the extent, not depth.
  if (orthographic_) distance = half_height / ty;
  if (distance > 0.0f && std::isfinite(distance)) distance_ = std::max(distance, 0.05f * radius_);
  fit_distance_ = distance_;
}

Camera Camera::applied_to(const Camera& frame) const {
  Camera c = frame;
  c.orientation_ = orientation_;
  c.orthographic_ = orthographic_;
  const float zoom = fit_distance_ > 0.0f ? distance_ / fit_distance_ : 1.0f;
  const float base = frame.fit_distance_ > 0.0f ? frame.fit_distance_ : frame.distance_;
  c.distance_ = std::clamp(base * zoom, 0.01f * c.radius_, 100.0f * c.radius_);
  c.target_ = target_ * (frame.radius_ / radius_);
  return c;
}

void Camera::face(const glm::vec3& direction) {
  const float length = glm::length(direction);
  if (!(length > 0.0f) || !std::isfinite(length)) return;
  const glm::vec3 d = direction / length;
  const float azimuth = std::atan2(d.x, d.z);
  const float elevation = std::clamp(std::asin(std::clamp(d.y, -1.0f, 1.0f)), glm::radians(-25.0f),
                                     glm::radians(50.0f));
  orientation_ = spherical_orientation(azimuth, elevation);
}

void Camera::turntable(float d_azimuth, float d_elevation) {
  glm::quat next = glm::angleAxis(d_azimuth, kUp) * orientation_;
  const glm::quat pitched = next * glm::angleAxis(-d_elevation, glm::vec3(1.0f, 0.0f, 0.0f));
  const glm::vec3 back = pitched * glm::vec3(0.0f, 0.0f, 1.0f);
  if (std::abs(back.y) < std::sin(glm::radians(89.0f))) next = pitched;
  orientation_ = glm::normalize(next);
}

void Camera::trackball(const glm::vec2& from, const glm::vec2& to) {
  const glm::vec3 a = arcball_point(from), b = arcball_point(to);
  const glm::vec3 axis = glm::cross(a, b);
  if (glm::length(axis) < 1e-7f) return;
  const float angle = std::acos(std::clamp(glm::dot(a, b), -1.0f, 1.0f));
  // Dragging turns the scene with the pointer: the camera turns the other way.
  orientation_ = glm::normalize(orientation_ * glm::angleAxis(-angle, glm::normalize(axis)));
}

void Camera::pan(const glm::vec2& delta) {
  const float height = 2.0f * distance_ * std::tan(0.5f * fov_y_);
  target_ -= orientation_ * glm::vec3(delta.x * height, delta.y * height, 0.0f);
}

void Camera::zoom(float factor) {
  if (!(factor > 0.0f) || !std::isfinite(factor)) return;
  distance_ = std::clamp(distance_ * factor, 0.01f * radius_, 100.0f * radius_);
}

void Camera::set_view(StandardView view) {
  float azimuth = 0.0f, elevation = 0.0f;
  switch (view) {
    case StandardView::front:
      break;
    case StandardView::back:
      azimuth = 180.0f;
      break;
    case StandardView::left:
      azimuth = -90.0f;
      break;
    case StandardView::right:
      azimuth = 90.0f;
      break;
    case StandardView::top:
      elevation = 90.0f;
      break;
    case StandardView::bottom:
      elevation = -90.0f;
      break;
  }
  orientation_ = spherical_orientation(glm::radians(azimuth), glm::radians(elevation));
}

void Camera::set_pose(const Pose& p) {
  const float n = glm::length(p.orientation);
  const bool finite = std::isfinite(n) && std::isfinite(p.target.x) && std::isfinite(p.target.y) &&
                      std::isfinite(p.target.z);
  if (!(n > 0.0f) || !finite || !(p.distance > 0.0f) || !std::isfinite(p.distance) ||
      !(p.radius > 0.0f) || !std::isfinite(p.radius))
    return;
  orientation_ = glm::normalize(p.orientation);
  target_ = p.target;
  distance_ = p.distance;
  radius_ = p.radius;
  orthographic_ = p.orthographic;
  frame_aspect_ = p.frame_aspect > 0.0f && std::isfinite(p.frame_aspect)
                      ? std::clamp(p.frame_aspect, 0.1f, 10.0f)
                      : 1.0f;
  fit_distance_ = p.fit_distance > 0.0f && std::isfinite(p.fit_distance) ? p.fit_distance : 0.0f;
}

glm::vec3 Camera::eye() const {
  return target_ + orientation_ * glm::vec3(0.0f, 0.0f, distance_);
}

glm::mat4 Camera::view_matrix() const {
  const glm::mat4 camera_to_world =
      glm::translate(glm::mat4(1.0f), eye()) * glm::mat4_cast(orientation_);
  return glm::inverse(camera_to_world);
}

glm::mat4 Camera::projection_matrix(float aspect) const {
  const float a = aspect > 0.0f && std::isfinite(aspect) ? aspect : 1.0f;
  const float near_plane = std::max(distance_ - 4.0f * radius_, 0.002f * distance_);
  const float far_plane = distance_ + 4.0f * radius_;
  // Narrower than framed: widen, so the framed width stays in view.
  const float widen = frame_aspect_ > a ? frame_aspect_ / a : 1.0f;
  const float t = std::tan(0.5f * fov_y_) * widen;
  if (orthographic_) {
    const float h = distance_ * t;
    return glm::ortho(-h * a, h * a, -h, h, near_plane, far_plane);
  }
  return glm::perspective(2.0f * std::atan(t), a, near_plane, far_plane);
}

}  // namespace gics::render
