// SPDX-License-Identifier: MIT
// The GPU copy of one ShapeView: vertex arrays for the surface, its curves and markers, each
// re-uploaded only when the shape's matching version changes.
#pragma once

#include "gics/render/scene.h"
#include "gl_handles.h"

#include <cstdint>

namespace gics::render {

class GpuShape {
 public:
  /// Uploads positions, normals and faces; `uploads` counts every buffer upload.
  GpuShape(const ShapeView& shape, std::uint64_t& uploads);

  /// Re-uploads the scalar, curves and markers whose versions changed since the last call.
  void sync(const ShapeView& shape);

  void draw_surface() const;
  void draw_curves() const;
  void draw_markers() const;
  bool has_scalar() const { return has_scalar_; }
  bool has_curves() const { return curve_indices_ > 0; }
  bool has_markers() const { return marker_count_ > 0; }
  /// Marker sizes (pixels) in the order draw_markers() draws them.
  const std::vector<float>& marker_sizes() const { return marker_sizes_; }
  void draw_marker(std::size_t i) const;

 private:
  GlVertexArray surface_vao_;
  GlBuffer positions_, normals_, scalar_, faces_;
  GLsizei face_indices_ = 0;
  bool has_scalar_ = false;

  GlVertexArray curve_vao_;
  GlBuffer curve_vertices_, curve_elements_;
  GLsizei curve_indices_ = 0;

  GlVertexArray marker_vao_;
  GlBuffer marker_vertices_;
  GLsizei marker_count_ = 0;
  std::vector<float> marker_sizes_;

  std::uint64_t* uploads_;
  std::uint64_t scalar_version_ = ~std::uint64_t{0};
  std::uint64_t curves_version_ = ~std::uint64_t{0};
  std::uint64_t markers_version_ = ~std::uint64_t{0};
};

}  // namespace gics::render
