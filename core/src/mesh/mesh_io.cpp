// SPDX-License-Identifier: MIT
#include "gics/core/mesh/mesh_io.h"

#include "gics/core/support/atomic_file.h"
#include "gics/core/support/error.h"
#include "gics/core/support/format_bytes.h"
#include "readers.h"
#include "support/regular_file.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <limits>

namespace gics {
namespace {

/// Throws IoError when `file` is larger than `limits` allow, saying by how much and what bound.
void check_size(const std::string& name, const detail::RegularFile& file,
                const ReadLimits& limits) {
  const std::uint64_t bound = limits.byte_limit();
  if (file.size() <= bound) return;
  std::string message = name + ": the file is " + format_bytes(static_cast<double>(file.size())) +
                        " (" + std::to_string(file.size()) + " bytes), more than the ";
  if (limits.max_bytes > 0)
    message += format_bytes(static_cast<double>(bound)) + " (" + std::to_string(bound) +
               " bytes) allowed for a mesh file";
  else
    message += format_bytes(static_cast<double>(bound)) + " a mesh of at most " +
               std::to_string(limits.max_faces) + " faces can take (" +
               std::to_string(ReadLimits::kBytesPerFace) + " bytes a face)" + limits.raise_hint();
  throw IoError(message);
}

/// The soup of a file's `text` by the reader of its extension `ext` (lower case).
PolygonSoup parse(const std::string& name, const std::string& ext, const std::string& text,
                  const ReadLimits& limits) {
  if (ext == ".off") return detail::read_off(name, text, limits);
  if (ext == ".obj") return detail::read_obj(name, text, limits);
  if (ext == ".ply") return detail::read_ply(name, text, limits);
  return detail::read_stl(name, text, limits);
}

}  // namespace

std::uint64_t ReadLimits::byte_limit() const {
  if (max_bytes > 0) return max_bytes;
  if (max_faces <= 0) return 0;
  const auto faces = static_cast<std::uint64_t>(max_faces);
  constexpr std::uint64_t most = std::numeric_limits<std::uint64_t>::max();
  return faces > most / kBytesPerFace ? most : faces * kBytesPerFace;
}

std::string ReadLimits::raise_hint() const {
  return limit_option.empty() ? std::string() : " (raise it with " + limit_option + ")";
}

PolygonSoup read_polygon_soup(const std::filesystem::path& path, const ReadLimits& limits) {
  const std::string name = path.string();
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext != ".off" && ext != ".obj" && ext != ".ply" && ext != ".stl")
    throw IoError(name + ": unknown mesh format '" + ext + "' (supported: .off .obj .ply .stl)");
  detail::RegularFile file(name);
  check_size(name, file, limits);
  if (!limits.progress) return parse(name, ext, file.read_all(), limits);

  // Reading takes the fraction up to kReadFraction, parsing the rest; never backwards (binary
  // OFF may parse twice, once in each byte order).
  const Progress reading = [&limits](double f) {
    return limits.progress(ReadLimits::kReadFraction * f);
  };
  const std::string text = file.read_all(&reading, ReadLimits::kChunkBytes);
  ReadLimits parsing = limits;
  parsing.progress = [&limits, last = 0.0](double f) mutable {
    last = std::max(last, f);
    return limits.progress(ReadLimits::kReadFraction + (1.0 - ReadLimits::kReadFraction) * last);
  };
  PolygonSoup soup = parse(name, ext, text, parsing);
  if (!limits.progress(1.0)) throw Cancelled();
  return soup;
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
