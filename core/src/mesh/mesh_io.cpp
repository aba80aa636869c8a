// SPDX-License-Identifier: MIT
#include "gics/core/mesh/mesh_io.h"

#include "gics/core/support/atomic_file.h"
#include "gics/core/support/error.h"
#include "readers.h"
#include "support/text_lines.h"

#include <algorithm>
#include <cctype>
#include <charconv>

namespace gics {

PolygonSoup read_polygon_soup(const std::filesystem::path& path, const ReadLimits& limits) {
  const std::string name = path.string();
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext != ".off" && ext != ".obj" && ext != ".ply" && ext != ".stl")
    throw IoError(name + ": unknown mesh format '" + ext + "' (supported: .off .obj .ply .stl)");
  const std::string text = detail::read_file(name);
  if (ext == ".off") return detail::read_off(name, text, limits);
  if (ext == ".obj") return detail::read_obj(name, text, limits);
  if (ext == ".ply") return detail::read_ply(name, text, limits);
  return detail::read_stl(name, text, limits);
}

BuiltMesh load_mesh(const std::filesystem::path& path, const BuildOptions& options,
                    const ReadLimits& limits) {
  return build_mesh(read_polygon_soup(path, limits), options, path.string());
}

void write_off(std::ostream& out, const Mesh& mesh) {
  out << "OFF\n" << mesh.n_vertices() << ' ' << mesh.n_faces() << " 0\n";
  char buffer[32];
  for (int i = 0; i < mesh.n_vertices(); ++i) {
    for (int c = 0; c < 3; ++c) {
      const auto r = std::to_chars(buffer, buffer + sizeof buffer, mesh.V()(i, c));
      out.write(buffer, r.ptr - buffer);
      out << (c < 2 ? ' ' : '\n');
    }
  }
  for (int f = 0; f < mesh.n_faces(); ++f)
    out << "3 " << mesh.F()(f, 0) << ' ' << mesh.F()(f, 1) << ' ' << mesh.F()(f, 2) << '\n';
}

void write_off(const std::filesystem::path& path, const Mesh& mesh) {
  write_file_atomically(path, [&](std::ostream& out) { write_off(out, mesh); });
}

}  // namespace gics
