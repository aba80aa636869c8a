// SPDX-License-Identifier: MIT
#include "gics/core/mesh/procedural.h"

#include "gics/core/mesh/mesh_build.h"
#include "gics/core/support/error.h"

#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

namespace gics::procedural {
namespace {

using Points = std::vector<Eigen::Vector3d>;
using Faces = std::vector<Eigen::Vector3i>;

Mesh to_mesh(const Points& points, const Faces& faces, const char* name) {
  Eigen::MatrixX3d V(static_cast<Eigen::Index>(points.size()), 3);
  Eigen::MatrixX3i F(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t i = 0; i < points.size(); ++i) V.row(static_cast<Eigen::Index>(i)) = points[i];
  for (size_t f = 0; f < faces.size(); ++f) F.row(static_cast<Eigen::Index>(f)) = faces[f];
  return make_mesh(V, F, name);
}

void require(bool ok, const std::string& message) {
  if (!ok) throw InvalidArgument(message);
}

/// Quads of a (nu+1) × (nv+1) vertex grid, optionally wrapping in u and/or v.
Faces grid_faces(int nu, int nv, bool wrap_u, bool wrap_v) {
  const int cols = wrap_u ? nu : nu + 1;
  const int rows = wrap_v ? nv : nv + 1;
  const auto id = [&](int i, int j) { return (j % rows) * cols + (i % cols); };
  Faces faces;
  faces.reserve(static_cast<size_t>(2 * nu * nv));
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const int a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      faces.emplace_back(a, b, c);
      faces.emplace_back(a, c, d);
    }
  return faces;
}

}  // namespace

Mesh plane_patch(double width, double height, int nx, int ny, double jitter, unsigned seed) {
  require(width > 0 && height > 0 && nx >= 1 && ny >= 1,
          "plane_patch: sizes and counts must be positive");
  require(jitter >= 0 && jitter < 0.5, "plane_patch: jitter must be in [0, 0.5)");
  const double dx = width / nx, dy = height / ny;
  Points points;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) points.emplace_back(i * dx, j * dy, 0.0);
  const Faces faces = grid_faces(nx, ny, false, false);
  if (jitter == 0.0) return to_mesh(points, faces, "plane_patch");

  // Jitter interior vertices one at a time. Beyond 1/6 of a cell a displacement can fold a
  // triangle over, so a draw that would leave an incident triangle with less than a tenth of
  // its grid area (or flipped) is drawn again; after 16 failures the vertex stays put.
  std::vector<std::vector<int>> incident(points.size());
  for (int f = 0; f < static_cast<int>(faces.size()); ++f)
    for (int k = 0; k < 3; ++k) incident[faces[f][k]].push_back(f);
  const auto signed_area = [&](const Eigen::Vector3i& t) {
    const Eigen::Vector3d u = points[t[1]] - points[t[0]], w = points[t[2]] - points[t[0]];
    return 0.5 * (u.x() * w.y() - u.y() * w.x());
  };
  const double min_area = 0.1 * 0.5 * dx * dy;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> offset(-jitter, jitter);
  for (int j = 1; j < ny; ++j)
    for (int i = 1; i < nx; ++i) {
      const int v = j * (nx + 1) + i;
      const Eigen::Vector3d home = points[v];
      for (int attempt = 0; attempt < 16; ++attempt) {
        points[v] = home + Eigen::Vector3d(offset(rng) * dx, offset(rng) * dy, 0.0);
        bool valid = true;
        for (const int f : incident[v]) valid = valid && signed_area(faces[f]) > min_area;
        if (valid) break;
        points[v] = home;
      }
    }
  return to_mesh(points, faces, "plane_patch");
}

Mesh icosphere(double radius, int subdivisions) {
  require(radius > 0 && subdivisions >= 0 && subdivisions <= 9,
          "icosphere: radius > 0, 0 <= subdivisions <= 9");
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  Points points = {{-1, t, 0},  {1, t, 0},  {-1, -t, 0}, {1, -t, 0}, {0, -1, t},  {0, 1, t},
                   {0, -1, -t}, {0, 1, -t}, {t, 0, -1},  {t, 0, 1},  {-t, 0, -1}, {-t, 0, 1}};
  Faces faces = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                 {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                 {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                 {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (auto& p : points) p.normalize();
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<int, int>, int> midpoint;
    const auto mid = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto [it, inserted] = midpoint.try_emplace(key, static_cast<int>(points.size()));
      if (inserted) points.push_back((points[a] + points[b]).normalized());
      return it->second;
    };
    Faces next;
    next.reserve(faces.size() * 4);
    for (const auto& f : faces) {
      const int ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
      next.emplace_back(f[0], ab, ca);
      next.emplace_back(f[1], bc, ab);
      next.emplace_back(f[2], ca, bc);
      next.emplace_back(ab, bc, ca);
    }
    faces = std::move(next);
  }
  for (auto& p : points) p *= radius;
  return to_mesh(points, faces, "icosphere");
}

Mesh uv_sphere(double radius, int rings, int segments) {
  require(radius > 0 && rings >= 2 && segments >= 3,
          "uv_sphere: radius > 0, rings >= 2, segments >= 3");
  const double pi = std::numbers::pi;
  Points points = {{0, 0, radius}};
  for (int r = 1; r < rings; ++r) {
    const double theta = pi * r / rings;
    for (int s = 0; s < segments; ++s) {
      const double phi = 2 * pi * s / segments;
      points.emplace_back(radius * std::sin(theta) * std::cos(phi),
                          radius * std::sin(theta) * std::sin(phi), radius * std::cos(theta));
    }
  }
  const int south = static_cast<int>(points.size());
  points.emplace_back(0, 0, -radius);
  const auto ring = [&](int r, int s) { return 1 + (r - 1) * segments + (s % segments); };
  Faces faces;
  for (int s = 0; s < segments; ++s) {
    faces.emplace_back(0, ring(1, s), ring(1, s + 1));
    faces.emplace_back(south, ring(rings - 1, s + 1), ring(rings - 1, s));
  }
  for (int r = 1; r + 1 < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      faces.emplace_back(ring(r, s), ring(r + 1, s), ring(r + 1, s + 1));
      faces.emplace_back(ring(r, s), ring(r + 1, s + 1), ring(r, s + 1));
    }
  return to_mesh(points, faces, "uv_sphere");
}

Mesh torus(double major, double minor, int n_major, int n_minor) {
  require(major > minor && minor > 0 && n_major >= 3 && n_minor >= 3,
          "torus: major > minor > 0, at least 3 vertices around each circle");
  const double pi = std::numbers::pi;
  Points points;
  for (int j = 0; j < n_minor; ++j)
    for (int i = 0; i < n_major; ++i) {
      const double u = 2 * pi * i / n_major, v = 2 * pi * j / n_minor;
      const double rho = major + minor * std::cos(v);
      points.emplace_back(rho * std::cos(u), rho * std::sin(u), minor * std::sin(v));
    }
  return to_mesh(points, grid_faces(n_major, n_minor, true, true), "torus");
}

Mesh cylinder(double radius, double height, int n_around, int n_along) {
  require(radius > 0 && height > 0 && n_around >= 3 && n_along >= 1,
          "cylinder: radius, height > 0, n_around >= 3, n_along >= 1");
  const double pi = std::numbers::pi;
  Points points;
  for (int j = 0; j <= n_along; ++j)
    for (int i = 0; i < n_around; ++i) {
      const double u = 2 * pi * i / n_around;
      points.emplace_back(radius * std::cos(u), radius * std::sin(u), height * j / n_along);
    }
  return to_mesh(points, grid_faces(n_around, n_along, true, false), "cylinder");
}

Mesh bent_strip(double length, double width, int nx, int ny, double angle) {
  require(length > 0 && width > 0 && nx >= 1 && ny >= 1,
          "bent_strip: sizes and counts must be positive");
  require(std::abs(angle) < 2 * std::numbers::pi, "bent_strip: |angle| must be below 2 pi");
  // Column i sits at the i-th corner of a polygon whose edges have the flat column width and
  // turn by angle/nx at each corner.
  const double step = length / nx, turn = angle / nx;
  std::vector<Eigen::Vector2d> column(static_cast<size_t>(nx + 1), Eigen::Vector2d::Zero());
  for (int i = 1; i <= nx; ++i) {
    const double heading = turn * (i - 0.5);
    column[i] = column[i - 1] + step * Eigen::Vector2d(std::cos(heading), std::sin(heading));
  }
  Points points;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) points.emplace_back(column[i].x(), width * j / ny, column[i].y());
  return to_mesh(points, grid_faces(nx, ny, false, false), "bent_strip");
}

}  // namespace gics::procedural
