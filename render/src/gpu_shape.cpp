// SPDX-License-Identifier: MIT
#include "gpu_shape.h"

#include <algorithm>
#include <array>
#include <vector>

namespace gics::render {
namespace {

// Interleaved curve and marker vertex: position then RGBA colour.
struct ColoredVertex {
  float x, y, z;
  float r, g, b, a;
};

void vertex_attribute(GLuint location, GLint size, GLsizei stride, std::size_t offset) {
  glEnableVertexAttribArray(location);
  glVertexAttribPointer(location, size, GL_FLOAT, GL_FALSE, stride,
                        reinterpret_cast<const void*>(offset));
}

template <typename T>
void upload(GLenum target, const GlBuffer& buffer, const T* data, std::size_t count,
            std::uint64_t* uploads) {
  ++*uploads;
  glBindBuffer(target, buffer.get());
  glBufferData(target, static_cast<GLsizeiptr>(count * sizeof(T)), data, GL_STATIC_DRAW);
}

}  // namespace

GpuShape::GpuShape(const ShapeView& shape, std::uint64_t& uploads)
    : surface_vao_(make_vertex_array()),
      positions_(make_buffer()),
      normals_(make_buffer()),
      scalar_(make_buffer()),
      faces_(make_buffer()),
      curve_vao_(make_vertex_array()),
      curve_vertices_(make_buffer()),
      curve_elements_(make_buffer()),
      marker_vao_(make_vertex_array()),
      marker_vertices_(make_buffer()),
      uploads_(&uploads) {
  // Eigen matrices are column-major: repack rows as interleaved xyz.
  const auto n = static_cast<std::size_t>(shape.positions().rows());
  std::vector<float> xyz(3 * n), normals(3 * n);
  for (std::size_t v = 0; v < n; ++v)
    for (int c = 0; c < 3; ++c) {
      xyz[3 * v + c] = shape.positions()(static_cast<Eigen::Index>(v), c);
      normals[3 * v + c] = shape.normals()(static_cast<Eigen::Index>(v), c);
    }
  const auto nf = static_cast<std::size_t>(shape.faces().rows());
  std::vector<std::uint32_t> indices(3 * nf);
  for (std::size_t f = 0; f < nf; ++f)
    for (int c = 0; c < 3; ++c) indices[3 * f + c] = shape.faces()(static_cast<Eigen::Index>(f), c);
  face_indices_ = static_cast<GLsizei>(indices.size());

  glBindVertexArray(surface_vao_.get());
  upload(GL_ARRAY_BUFFER, positions_, xyz.data(), xyz.size(), uploads_);
  vertex_attribute(0, 3, 0, 0);
  upload(GL_ARRAY_BUFFER, normals_, normals.data(), normals.size(), uploads_);
  vertex_attribute(1, 3, 0, 0);
  upload(GL_ELEMENT_ARRAY_BUFFER, faces_, indices.data(), indices.size(), uploads_);
  glBindVertexArray(0);
  sync(shape);
}

void GpuShape::sync(const ShapeView& shape) {
  if (shape.scalar_version() != scalar_version_) {
    scalar_version_ = shape.scalar_version();
    has_scalar_ = shape.has_scalar();
    glBindVertexArray(surface_vao_.get());
    if (has_scalar_) {
      upload(GL_ARRAY_BUFFER, scalar_, shape.scalar().data(), shape.scalar().size(), uploads_);
      vertex_attribute(2, 1, 0, 0);
    } else {
      glDisableVertexAttribArray(2);
    }
    glBindVertexArray(0);
  }
  if (shape.curves_version() != curves_version_) {
    curves_version_ = shape.curves_version();
    std::vector<ColoredVertex> vertices;
    std::vector<std::uint32_t> elements;  // lines_adjacency: previous, a, b, next
    for (const Curve& curve : shape.curves()) {
      const std::size_t n = curve.points.size();
      if (n < 2) continue;
      const auto base = static_cast<std::uint32_t>(vertices.size());
      for (std::size_t i = 0; i < n; ++i) {
        const Rgba& c = curve.colors.empty() ? curve.color : curve.colors[i];
        const Eigen::Vector3f& p = curve.points[i];
        vertices.push_back({p.x(), p.y(), p.z(), c[0], c[1], c[2], c[3]});
      }
      const std::size_t segments = curve.closed ? n : n - 1;
      auto index = [&](std::ptrdiff_t i) {
        const auto count = static_cast<std::ptrdiff_t>(n);
        if (curve.closed)
          i = ((i % count) + count) % count;
        else
          i = std::clamp<std::ptrdiff_t>(i, 0, count - 1);
        return base + static_cast<std::uint32_t>(i);
      };
      for (std::size_t s = 0; s < segments; ++s) {
        const auto i = static_cast<std::ptrdiff_t>(s);
        // At an open end the neighbour repeats the end point, which the shader reads as "no join".
        elements.insert(elements.end(), {index(i - 1), index(i), index(i + 1), index(i + 2)});
      }
    }
    glBindVertexArray(curve_vao_.get());
    upload(GL_ARRAY_BUFFER, curve_vertices_, vertices.data(), vertices.size(), uploads_);
    vertex_attribute(0, 3, sizeof(ColoredVertex), 0);
    vertex_attribute(1, 4, sizeof(ColoredVertex), 3 * sizeof(float));
    upload(GL_ELEMENT_ARRAY_BUFFER, curve_elements_, elements.data(), elements.size(), uploads_);
    glBindVertexArray(0);
    curve_indices_ = static_cast<GLsizei>(elements.size());
  }
  if (shape.markers_version() != markers_version_) {
    markers_version_ = shape.markers_version();
    std::vector<ColoredVertex> vertices;
    marker_sizes_.clear();
    for (const Marker& m : shape.markers()) {
      vertices.push_back({m.position.x(), m.position.y(), m.position.z(), m.color[0], m.color[1],
                          m.color[2], m.color[3]});
      marker_sizes_.push_back(m.size_px);
    }
    glBindVertexArray(marker_vao_.get());
    upload(GL_ARRAY_BUFFER, marker_vertices_, vertices.data(), vertices.size(), uploads_);
    vertex_attribute(0, 3, sizeof(ColoredVertex), 0);
    vertex_attribute(1, 4, sizeof(ColoredVertex), 3 * sizeof(float));
    glBindVertexArray(0);
    marker_count_ = static_cast<GLsizei>(vertices.size());
  }
}

void GpuShape::draw_surface() const {
  glBindVertexArray(surface_vao_.get());
  if (!has_scalar_) glVertexAttrib1f(2, 0.0f);
  glDrawElements(GL_TRIANGLES, face_indices_, GL_UNSIGNED_INT, nullptr);
  glBindVertexArray(0);
}

void GpuShape::draw_curves() const {
  glBindVertexArray(curve_vao_.get());
  glDrawElements(GL_LINES_ADJACENCY, curve_indices_, GL_UNSIGNED_INT, nullptr);
  glBindVertexArray(0);
}

void GpuShape::draw_markers() const {
  glBindVertexArray(marker_vao_.get());
  glDrawArrays(GL_POINTS, 0, marker_count_);
  glBindVertexArray(0);
}

void GpuShape::draw_marker(std::size_t i) const {
  glBindVertexArray(marker_vao_.get());
  glDrawArrays(GL_POINTS, static_cast<GLint>(i), 1);
  glBindVertexArray(0);
}

}  // namespace gics::render
