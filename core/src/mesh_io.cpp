// SPDX-License-Identifier: MIT
#include "gics/core/mesh_io.h"

#include "gics/core/error.h"
#include "readers.h"
#include "text_lines.h"

#include <algorithm>
#include <cctype>

namespace gics {

PolygonSoup read_polygon_soup(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext != ".off" && ext != ".obj" && ext != ".ply" && ext != ".stl")
    throw IoError(name + ": unknown mesh format '" + ext + "' (supported: .off .obj .ply .stl)");
  const std::string text = detail::read_file(name);
  if (ext == ".off") return detail::read_off(name, text);
  if (ext == ".obj") return detail::read_obj(name, text);
  if (ext == ".ply") return detail::read_ply(name, text);
  return detail::read_stl(name, text);
}

BuiltMesh load_mesh(const std::filesystem::path& path, const BuildOptions& options) {
  return build_mesh(read_polygon_soup(path), options, path.string());
}

}  // namespace gics
