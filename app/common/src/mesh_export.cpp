// SPDX-License-Identifier: MIT
#include "gics/app/mesh_export.h"

#include "gics/core/support/error.h"
#include "gics/render/colormap.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>

namespace gics::app {
namespace {

static_assert(std::endian::native == std::endian::little, "the binary PLY is little-endian");

template <typename T>
void put(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));
}

std::string one_line(std::string text) {  // a comment never breaks the header
  std::replace(text.begin(), text.end(), '\n', ' ');
  std::replace(text.begin(), text.end(), '\r', ' ');
  return text;
}

}  // namespace

std::string polylines_obj(std::span<const Polyline> curves, const std::string& comment) {
  std::ostringstream out;
  out.precision(17);
  out << "# " << one_line(comment) << "\n";
  for (const Polyline& curve : curves)
    for (const auto& p : curve.points) out << "v " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  std::size_t base = 1;
  for (const Polyline& curve : curves) {
    if (curve.points.empty()) continue;
    out << 'l';
    for (std::size_t i = 0; i < curve.points.size(); ++i) out << ' ' << base + i;
    if (curve.closed) out << ' ' << base;
    out << '\n';
    base += curve.points.size();
  }
  return out.str();
}

std::string polylines_ply(std::span<const Polyline> curves, const std::string& comment) {
  std::size_t vertices = 0, edges = 0;
  for (const Polyline& curve : curves) {
    const std::size_t n = curve.points.size();
    vertices += n;
    if (n > 1) edges += n - 1 + (curve.closed ? 1 : 0);
  }
  std::ostringstream out;
  out.precision(17);
  out << "ply\nformat ascii 1.0\ncomment " << one_line(comment) << "\nelement vertex " << vertices
      << "\nproperty double x\nproperty double y\nproperty double z\nelement edge " << edges
      << "\nproperty int vertex1\nproperty int vertex2\nend_header\n";
  for (const Polyline& curve : curves)
    for (const auto& p : curve.points) out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  std::size_t base = 0;
  for (const Polyline& curve : curves) {
    const std::size_t n = curve.points.size();
    for (std::size_t i = 0; i + 1 < n; ++i) out << base + i << ' ' << base + i + 1 << '\n';
    if (curve.closed && n > 1) out << base + n - 1 << ' ' << base << '\n';
    base += n;
  }
  return out.str();
}

std::string colored_mesh_ply(const Mesh& mesh, std::span<const float> values,
                             const render::ScalarStyle& style, render::Rgb base,
                             const std::string& comment) {
  const auto n = static_cast<std::size_t>(mesh.n_vertices());
  if (values.size() != n)
    throw InvalidArgument(std::to_string(values.size()) + " values for a mesh of " +
                          std::to_string(n) + " vertices");
  std::string out = "ply\nformat binary_little_endian 1.0\ncomment " + one_line(comment) +
                    "\nelement vertex " + std::to_string(n) +
                    "\nproperty float x\nproperty float y\nproperty float z\n"
                    "property uchar red\nproperty uchar green\nproperty uchar blue\n"
                    "property float value\nelement face " +
                    std::to_string(mesh.n_faces()) +
                    "\nproperty list uchar int vertex_indices\nend_header\n";
  out.reserve(out.size() + n * 19 + static_cast<std::size_t>(mesh.n_faces()) * 13);
  const float span = style.max > style.min ? style.max - style.min : 1.0f;
  const auto byte = [](float c) {
    return static_cast<std::uint8_t>(std::lround(std::clamp(c, 0.0f, 1.0f) * 255.0f));
  };
  for (std::size_t v = 0; v < n; ++v) {
    for (int k = 0; k < 3; ++k)
      put(out, static_cast<float>(mesh.V()(static_cast<Eigen::Index>(v), k)));
    const float value = values[v];
    const render::Rgb c =
        std::isfinite(value) && style.colors
            ? render::colormap_color(style.colormap,
                                     std::clamp((value - style.min) / span, 0.0f, 1.0f))
            : base;
    for (int k = 0; k < 3; ++k) put(out, byte(c[static_cast<std::size_t>(k)]));
    put(out, value);
  }
  for (int f = 0; f < mesh.n_faces(); ++f) {
    put(out, std::uint8_t{3});
    for (int k = 0; k < 3; ++k) put(out, static_cast<std::int32_t>(mesh.F()(f, k)));
  }
  return out;
}

}  // namespace gics::app
