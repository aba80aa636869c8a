// SPDX-License-Identifier: MIT
#include "gics/render/scene.h"

#include "gics/core/mesh/mesh.h"
#include "gics/core/support/error.h"

#include <Eigen/Geometry>

#include <atomic>
#include <cmath>

namespace gics::render {
namespace {

std::uint64_t next_shape_id() {
  static std::atomic<std::uint64_t> counter{1};
  return counter++;
}

}  // namespace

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

const Camera& Scene::camera_for(std::size_t cell) const {
  if (shared_camera || cell >= cell_cameras.size()) return camera;
  return cell_cameras[cell];
}

void Scene::fit_all(float cell_aspect) {
  float radius = 0.0f;
  for (const auto& s : shapes) radius = std::max(radius, s->radius());
  camera.fit(glm::vec3(0.0f), radius > 0.0f ? radius : 1.0f, cell_aspect);
  cell_cameras.resize(shapes.size(), camera);
  for (std::size_t i = 0; i < shapes.size(); ++i)
    cell_cameras[i].fit(glm::vec3(0.0f), shapes[i]->radius(), cell_aspect);
}

std::pair<int, int> Scene::grid() const {
  const int n = std::max<int>(1, static_cast<int>(shapes.size()));
  int cols = columns > 0 ? std::min(columns, n)
                         : static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  cols = std::max(cols, 1);
  return {cols, (n + cols - 1) / cols};
}

}  // namespace gics::render
