// SPDX-License-Identifier: MIT
// PLY and STL go through OpenMesh's readers; since those accept truncated files silently,
// the counts a header declares and the sizes a binary layout implies are checked here.
#include "gics/core/support/error.h"
#include "readers.h"
#include "soup_importer.h"
#include "support/text_lines.h"

#include <OpenMesh/Core/IO/IOManager.hh>
#include <OpenMesh/Core/IO/MeshIO.hh>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>

namespace gics::detail {
namespace {

/// What a PLY header declares.
struct PlyHeader {
  std::string format;  // ascii, binary_little_endian, binary_big_endian
  long long vertices = -1;
  long long faces = -1;
  long long vertex_bytes = 0;    // bytes of one binary vertex record, -1 if variable
  long long face_min_bytes = 0;  // smallest binary face record (a triangle)
  size_t data_offset = 0;        // first byte after end_header
};

int ply_type_size(std::string_view type) {
  static const std::map<std::string_view, int> sizes = {
      {"char", 1},  {"uchar", 1},   {"int8", 1},   {"uint8", 1},  {"short", 2}, {"ushort", 2},
      {"int16", 2}, {"uint16", 2},  {"int", 4},    {"uint", 4},   {"int32", 4}, {"uint32", 4},
      {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
  const auto it = sizes.find(type);
  return it == sizes.end() ? -1 : it->second;
}

PlyHeader parse_ply_header(const std::string& path, const std::string& text) {
  const size_t end = text.find("end_header");
  if (text.rfind("ply", 0) != 0) throw FormatError(path + ": not a PLY file (no 'ply' magic)");
  if (end == std::string::npos) throw FormatError(path + ": truncated PLY header (no end_header)");
  PlyHeader header;
  header.data_offset = text.find('\n', end);
  header.data_offset =
      header.data_offset == std::string::npos ? text.size() : header.data_offset + 1;
  TextLines lines(std::string_view(text).substr(0, end));
  std::string element;
  while (lines.next()) {
    const auto& t = lines.tokens();
    if (t[0] == "format" && t.size() >= 2) header.format = std::string(t[1]);
    if (t[0] == "element" && t.size() >= 3) {
      element = std::string(t[1]);
      long long count = 0;
      if (!parse_integer(t[2], count) || count < 0)
        throw FormatError(path + ":" + std::to_string(lines.line()) + ": malformed element count");
      if (element == "vertex") header.vertices = count;
      if (element == "face") header.faces = count;
    }
    if (t[0] == "property" && t.size() >= 3) {
      if (t[1] == "list" && t.size() >= 5) {
        const int count_size = ply_type_size(t[2]);
        const int index_size = ply_type_size(t[3]);
        if (element == "vertex") header.vertex_bytes = -1;
        if (element == "face" && count_size > 0 && index_size > 0)
          header.face_min_bytes += count_size + 3 * index_size;
      } else {
        const int size = ply_type_size(t[1]);
        if (element == "vertex" && header.vertex_bytes >= 0) header.vertex_bytes += size;
        if (element == "face" && size > 0) header.face_min_bytes += size;
      }
    }
  }
  if (header.vertices < 0 || header.faces < 0)
    throw FormatError(path + ": PLY header declares no vertex or no face element");
  return header;
}

void check_ply_truncation(const std::string& path, const std::string& text, const PlyHeader& h) {
  const long long elements = h.vertices + h.faces;
  if (h.format == "ascii") {
    TextLines data(std::string_view(text).substr(h.data_offset));
    long long lines = 0;
    while (lines < elements && data.next()) ++lines;
    if (lines < elements)
      throw FormatError(path + ": truncated: the header declares " + std::to_string(h.vertices) +
                        " vertices and " + std::to_string(h.faces) + " faces, but the file has " +
                        std::to_string(lines) + " data lines");
    return;
  }
  if (h.vertex_bytes < 0) return;  // variable-size vertices: leave it to the reader
  const long long needed = h.vertices * h.vertex_bytes + h.faces * h.face_min_bytes;
  const auto available = static_cast<long long>(text.size() - h.data_offset);
  if (available < needed)
    throw FormatError(path + ": truncated: the header declares " + std::to_string(h.vertices) +
                      " vertices and " + std::to_string(h.faces) + " faces, which need at least " +
                      std::to_string(needed) + " bytes, but the file has " +
                      std::to_string(available));
}

// OpenMesh reads "vertex 0 NaN 0" as a valid triple (a failed stream read leaves 0), so an
// ASCII STL's coordinates are checked here first: three finite numbers after each "vertex".
void check_ascii_stl_vertices(const std::string& path, const std::string& text) {
  TextLines lines(text);
  while (lines.next()) {
    const auto& t = lines.tokens();
    if (t.front() != "vertex") continue;
    if (t.size() != 4)
      throw FormatError(at(path, lines.line()) +
                        "malformed: a vertex needs three coordinates, got " +
                        std::to_string(t.size() - 1));
    for (std::size_t k = 1; k < 4; ++k) {
      double value = 0.0;
      if (!parse_double(t[k], value) || !std::isfinite(value))
        throw FormatError(at(path, lines.line()) + "vertex coordinate '" + std::string(t[k]) +
                          "' is not a finite number");
    }
  }
}

}  // namespace

PolygonSoup read_with_openmesh(const std::string& path) {
  PolygonSoup soup;
  SoupImporter importer(soup);
  OpenMesh::IO::Options options;
  if (!OpenMesh::IO::IOManager().read(path, importer, options))
    throw FormatError(path + ": OpenMesh could not parse the file (malformed)");
  if (importer.used_unsupported_calls())
    throw FormatError(path + ": the file describes halfedges, not faces; convert it to OFF or PLY");
  return soup;
}

PolygonSoup read_ply(const std::string& path, const std::string& text) {
  const PlyHeader header = parse_ply_header(path, text);
  check_ply_truncation(path, text, header);
  PolygonSoup soup = read_with_openmesh(path);
  if (static_cast<long long>(soup.points.size()) != header.vertices ||
      static_cast<long long>(soup.polygons.size()) != header.faces)
    throw FormatError(path + ": malformed: the header declares " + std::to_string(header.vertices) +
                      " vertices and " + std::to_string(header.faces) + " faces, but " +
                      std::to_string(soup.points.size()) + " and " +
                      std::to_string(soup.polygons.size()) + " could be read");
  return soup;
}

PolygonSoup read_stl(const std::string& path, const std::string& text) {
  // Binary STL: 80-byte header, uint32 triangle count, 50 bytes per triangle.
  std::uint32_t count = 0;
  if (text.size() >= 84) std::memcpy(&count, text.data() + 80, sizeof(count));
  const unsigned long long binary_size = 84ULL + 50ULL * count;
  const bool looks_ascii = text.rfind("solid", 0) == 0;
  if (looks_ascii && !(text.size() >= 84 && text.size() == binary_size)) {
    const size_t tail = text.size() > 512 ? text.size() - 512 : 0;
    if (text.find("endsolid", tail) == std::string::npos)
      throw FormatError(path + ": truncated: ASCII STL without a closing 'endsolid'");
    check_ascii_stl_vertices(path, text);
    return read_with_openmesh(path);
  }
  if (text.size() < 84)
    throw FormatError(path + ": truncated: " + std::to_string(text.size()) +
                      " bytes is shorter than a binary STL header (84 bytes)");
  if (text.size() < binary_size)
    throw FormatError(path + ": truncated: the binary STL header declares " +
                      std::to_string(count) + " triangles (" + std::to_string(binary_size) +
                      " bytes), but the file has " + std::to_string(text.size()) + " bytes");
  return read_with_openmesh(path);
}

}  // namespace gics::detail
