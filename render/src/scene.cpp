// SPDX-License-Identifier: MIT
#include "gics/render/scene.h"

#include "gics/core/mesh/mesh.h"
#include "gics/core/support/error.h"

#include <Eigen/Geometry>

#include <glm/glm.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

namespace gics::render {
namespace {

std::uint64_t next_shape_id() {
  static std::atomic<std::uint64_t> counter{1};
  return counter++;
}

// The shape's vertices as its cell shows them: centred and turned upright.
std::vector<glm::vec3> framed_points(const ShapeView& shape) {
  const Eigen::Matrix3f r = up_rotation(shape.up) * shape.display_scale;
  const Eigen::Vector3f c = shape.center();
  std::vector<glm::vec3> points;
  points.reserve(static_cast<std::size_t>(shape.positions().rows()));
  for (Eigen::Index v = 0; v < shape.positions().rows(); ++v) {
    const Eigen::Vector3f p = r * (shape.positions().row(v).transpose() - c);
    points.emplace_back(p.x(), p.y(), p.z());
  }
  return points;
}

}  // namespace

UpAxis parse_up_axis(std::string_view text) {
  const std::string t(text);
  if (t == "+x" || t == "x") return UpAxis::pos_x;
  if (t == "-x") return UpAxis::neg_x;
  if (t == "+y" || t == "y") return UpAxis::pos_y;
  if (t == "-y") return UpAxis::neg_y;
  if (t == "+z" || t == "z") return UpAxis::pos_z;
  if (t == "-z") return UpAxis::neg_z;
  throw InvalidArgument("up axis '" + t + "': expected +x, -x, +y, -y, +z or -z");
}

std::string_view to_string(UpAxis up) {
  switch (up) {
    case UpAxis::pos_x:
      return "+x";
    case UpAxis::neg_x:
      return "-x";
    case UpAxis::pos_y:
      return "+y";
    case UpAxis::neg_y:
      return "-y";
    case UpAxis::pos_z:
      return "+z";
    case UpAxis::neg_z:
      return "-z";
  }
  return "+y";
}

Eigen::Matrix3f up_rotation(UpAxis up) {
  const auto about = [](const Eigen::Vector3f& axis, float degrees) {
    return Eigen::AngleAxisf(degrees * static_cast<float>(M_PI) / 180.0f, axis).toRotationMatrix();
  };
  switch (up) {
    case UpAxis::pos_x:
      return about(Eigen::Vector3f::UnitZ(), 90.0f);
    case UpAxis::neg_x:
      return about(Eigen::Vector3f::UnitZ(), -90.0f);
    case UpAxis::pos_y:
      return Eigen::Matrix3f::Identity();
    case UpAxis::neg_y:
      return about(Eigen::Vector3f::UnitX(), 180.0f);
    case UpAxis::pos_z:
      return about(Eigen::Vector3f::UnitX(), -90.0f);
    case UpAxis::neg_z:
      return about(Eigen::Vector3f::UnitX(), 90.0f);
  }
  return Eigen::Matrix3f::Identity();
}

UpAxis guess_up_axis(const Eigen::MatrixX3f& positions) {
  if (positions.rows() == 0) return UpAxis::pos_y;
  const Eigen::Vector3f lo = positions.colwise().minCoeff(), hi = positions.colwise().maxCoeff();
  const float diagonal = (hi - lo).norm();
  const auto lowest_slab_spread = [&](int axis) {
    const float limit = lo[axis] + 0.02f * (hi[axis] - lo[axis]);
    Eigen::Vector3f a = Eigen::Vector3f::Constant(std::numeric_limits<float>::max()), b = -a;
    for (Eigen::Index v = 0; v < positions.rows(); ++v)
      if (positions(v, axis) <= limit) {
        a = a.cwiseMin(positions.row(v).transpose());
        b = b.cwiseMax(positions.row(v).transpose());
      }
    return (b - a).norm() / std::max(diagonal, 1e-30f);
  };
  return lowest_slab_spread(2) > lowest_slab_spread(1) ? UpAxis::pos_z : UpAxis::pos_y;
}

ShapeView::ShapeView(std::string name, const Mesh& mesh)
    : name_(std::move(name)), id_(next_shape_id()) {
  positions_ = mesh.V().cast<float>();
  faces_ = mesh.F().cast<std::uint32_t>();
  finish_geometry();
}

ShapeView::ShapeView(std::string name, Eigen::MatrixX3f positions,
                     Eigen::Matrix<std::uint32_t, -1, 3> faces)
    : name_(std::move(name)),
      id_(next_shape_id()),
      positions_(std::move(positions)),
      faces_(std::move(faces)) {
  if (positions_.rows() == 0 || faces_.rows() == 0)
    throw InvalidArgument("shape '" + name_ + "' has no vertices or no faces");
  if (!positions_.allFinite())
    throw InvalidArgument("shape '" + name_ + "' has non-finite positions");
  if (faces_.maxCoeff() >= positions_.rows())
    throw InvalidArgument("shape '" + name_ + "' has a face index out of range");
  finish_geometry();
}

void ShapeView::finish_geometry() {
  normals_ = Eigen::MatrixX3f::Zero(positions_.rows(), 3);
  for (Eigen::Index f = 0; f < faces_.rows(); ++f) {
    const Eigen::Vector3f a = positions_.row(faces_(f, 0)), b = positions_.row(faces_(f, 1)),
                          c = positions_.row(faces_(f, 2));
    const Eigen::Vector3f n = (b - a).cross(c - a);  // area-weighted
    for (int k = 0; k < 3; ++k) normals_.row(faces_(f, k)) += n.transpose();
  }
  for (Eigen::Index v = 0; v < normals_.rows(); ++v) {
    const float length = normals_.row(v).norm();
    if (length > 0.0f) normals_.row(v) /= length;
  }
  const Eigen::Vector3f lo = positions_.colwise().minCoeff(), hi = positions_.colwise().maxCoeff();
  center_ = 0.5f * (lo + hi);
  radius_ = 0.5f * (hi - lo).norm();
  if (!(radius_ > 0.0f)) radius_ = 1.0f;
}

void ShapeView::set_scalar(std::vector<float> values) {
  if (values.size() != static_cast<std::size_t>(positions_.rows()))
    throw InvalidArgument("scalar of " + std::to_string(values.size()) + " values for shape '" +
                          name_ + "' with " + std::to_string(positions_.rows()) + " vertices");
  scalar_ = std::move(values);
  ++scalar_version_;
}

void ShapeView::clear_scalar() {
  scalar_.clear();
  ++scalar_version_;
}

void ShapeView::set_curves(std::vector<Curve> curves) {
  for (const Curve& c : curves)
    if (!c.colors.empty() && c.colors.size() != c.points.size())
      throw InvalidArgument("curve with " + std::to_string(c.points.size()) + " points and " +
                            std::to_string(c.colors.size()) + " colours");
  curves_ = std::move(curves);
  ++curves_version_;
}

void ShapeView::set_markers(std::vector<Marker> markers) {
  markers_ = std::move(markers);
  ++markers_version_;
}

Camera Scene::camera_for(std::size_t cell) const {
  if (!shared_camera) return cell < cell_cameras.size() ? cell_cameras[cell] : camera;
  if (!frame_each || cell >= cell_cameras.size()) return camera;
  return camera.applied_to(cell_cameras[cell]);
}

void Scene::fit_all(float cell_aspect) {
  float radius = 0.0f;
  std::vector<glm::vec3> all;
  for (const auto& s : shapes) {
    radius = std::max(radius, s->radius() * s->display_scale);
    const std::vector<glm::vec3> points = framed_points(*s);
    all.insert(all.end(), points.begin(), points.end());
  }
  camera.fit_points(all, radius > 0.0f ? radius : 1.0f, cell_aspect);
  cell_cameras.resize(shapes.size(), camera);
  for (std::size_t i = 0; i < shapes.size(); ++i) fit_cell(i, cell_aspect);
}

float Scene::layout_aspect(std::size_t cell) const {
  if (cell < layout_aspects.size() && layout_aspects[cell] > 0.0f) return layout_aspects[cell];
  return camera_for(cell).frame_aspect();
}

void Scene::fit_cell(std::size_t cell, float cell_aspect) {
  if (cell >= shapes.size()) return;
  frame_cell(cell, cell_aspect);
  layout_aspects.resize(shapes.size(), 0.0f);
  layout_aspects[cell] = cell_cameras[cell].frame_aspect();
}

void Scene::frame_cell(std::size_t cell, float cell_aspect) {
  if (cell >= shapes.size()) return;
  cell_cameras.resize(shapes.size(), camera);
  Camera& c = cell_cameras[cell];
  if (shared_camera && frame_each) {  // framed as the shared camera looks
    Camera::Pose pose = c.pose();
    pose.orientation = camera.pose().orientation;
    c.set_pose(pose);
    c.set_orthographic(camera.orthographic());
  }
  const ShapeView& s = *shapes[cell];
  c.fit_points(framed_points(s), s.radius() * s.display_scale, cell_aspect);
}

void Scene::reframe(std::size_t cell) {
  if (shared_camera) {
    if (frame_each)
      for (std::size_t i = 0; i < shapes.size(); ++i) frame_cell(i, 0.0f);
    return;  // one camera for shapes of their true sizes: the user's framing stands
  }
  if (cell >= shapes.size()) return;
  cell_cameras.resize(shapes.size(), camera);
  Camera& c = cell_cameras[cell];
  const Camera::Pose before = c.pose();
  const float zoom = before.fit_distance > 0.0f ? before.distance / before.fit_distance : 1.0f;
  frame_cell(cell, 0.0f);
  Camera::Pose after = c.pose();
  after.distance *= zoom;
  after.target = before.target;
  c.set_pose(after);
}

}  // namespace gics::render
