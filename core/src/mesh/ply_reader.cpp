// SPDX-License-Identifier: MIT
// A strict PLY reader (ASCII, binary little and big endian). OpenMesh's reader loops forever on
// some header typos, reads a face list of -1 corners for half a minute, accepts a second face
// element and prints its own diagnostics; this one checks the header completely and every
// declared count against the bytes that follow before it allocates anything.
#include "byte_cursor.h"
#include "gics/core/support/error.h"
#include "readers.h"
#include "support/checked_count.h"
#include "support/progress_poll.h"
#include "support/text_lines.h"

#include <algorithm>

#include <cmath>
#include <map>
#include <optional>

namespace gics::detail {
namespace {

enum class PlyFormat { ascii, binary_little_endian, binary_big_endian };

struct PlyType {
  int size = 0;          // bytes in binary files
  bool integer = false;  // integer types take integer tokens in ASCII files
  bool is_signed = false;
};

struct PlyProperty {
  std::string name;
  bool is_list = false;
  PlyType count_type;  // lists only
  PlyType type;        // the scalar, or the list's item type
};

struct PlyElement {
  std::string name;
  long long count = 0;
  long long line = 0;
  std::vector<PlyProperty> properties;
};

struct PlyHeader {
  PlyFormat format = PlyFormat::ascii;
  std::vector<PlyElement> elements;
  size_t data_offset = 0;   // first byte after the end_header line
  long long data_line = 0;  // the line number of that byte (ASCII messages)
};

std::optional<PlyType> ply_type(std::string_view name) {
  static const std::map<std::string_view, PlyType> types = {
      {"char", {1, true, true}},    {"int8", {1, true, true}},     {"uchar", {1, true, false}},
      {"uint8", {1, true, false}},  {"short", {2, true, true}},    {"int16", {2, true, true}},
      {"ushort", {2, true, false}}, {"uint16", {2, true, false}},  {"int", {4, true, true}},
      {"int32", {4, true, true}},   {"uint", {4, true, false}},    {"uint32", {4, true, false}},
      {"float", {4, false, true}},  {"float32", {4, false, true}}, {"double", {8, false, true}},
      {"float64", {8, false, true}}};
  const auto it = types.find(name);
  if (it == types.end()) return std::nullopt;
  return it->second;
}

/// Splits one header line into whitespace tokens (PLY has no '#' comments).
std::vector<std::string_view> header_tokens(std::string_view line) {
  std::vector<std::string_view> tokens;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
  return tokens;
}

std::string quoted(std::string_view token) {
  std::string text = "'";  // appended piecewise: GCC 12 warns falsely on "'" + std::string
  text += token.substr(0, 40);
  text += token.size() > 40 ? "...'" : "'";
  return text;
}

PlyHeader parse_header(const std::string& path, std::string_view text, const Progress& progress) {
  if (text.substr(0, 3) != "ply" || (text.size() > 3 && text[3] != '\n' && text[3] != '\r'))
    throw FormatError(path + ": not a PLY file (no 'ply' magic)");
  PlyHeader header;
  bool has_format = false;
  std::map<std::string, long long> element_lines;
  size_t pos = 0;
  long long line = 0;
  ProgressPoll poll(&progress);  // a header of a billion comment lines is a long read too
  while (true) {
    if (pos >= text.size()) throw FormatError(path + ": truncated PLY header (no end_header)");
    poll.step([&] { return static_cast<double>(pos) / static_cast<double>(text.size()); });
    size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view raw = text.substr(pos, end - pos);
    pos = end + 1;
    ++line;
    if (line == 1) continue;  // the magic
    const std::vector<std::string_view> t = header_tokens(raw);
    if (t.empty()) continue;
    const std::string here = at(path, line);
    const std::string_view keyword = t[0];
    if (keyword == "end_header") {
      if (t.size() != 1) throw FormatError(here + "malformed end_header line");
      header.data_offset = std::min(pos, text.size());
      header.data_line = line + 1;
      break;
    }
    if (keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "format") {
      double version = 0.0;
      if (has_format) throw FormatError(here + "a second format line");
      if (t.size() != 3 || !parse_double(t[2], version) || version != 1.0)
        throw FormatError(here +
                          "malformed format line: expected 'format ascii|"
                          "binary_little_endian|binary_big_endian 1.0'");
      if (t[1] == "ascii")
        header.format = PlyFormat::ascii;
      else if (t[1] == "binary_little_endian")
        header.format = PlyFormat::binary_little_endian;
      else if (t[1] == "binary_big_endian")
        header.format = PlyFormat::binary_big_endian;
      else
        throw FormatError(here + "unknown PLY format " + quoted(t[1]));
      has_format = true;
      continue;
    }
    if (!has_format) throw FormatError(here + "expected the format line after 'ply'");
    if (keyword == "element") {
      long long count = 0;
      if (t.size() != 3 || !parse_integer(t[2], count) || count < 0)
        throw FormatError(here + "malformed element line: expected 'element NAME COUNT'");
      const std::string name(t[1]);
      if (const auto seen = element_lines.find(name); seen != element_lines.end())
        throw FormatError(here + "a second '" + name.substr(0, 40) + "' element (the first is " +
                          "at line " + std::to_string(seen->second) + ")");
      element_lines[name] = line;
      header.elements.push_back({name, count, line, {}});
      continue;
    }
    if (keyword == "property") {
      if (header.elements.empty()) throw FormatError(here + "a property before any element");
      PlyProperty property;
      if (t.size() == 5 && t[1] == "list") {
        const auto count_type = ply_type(t[2]);
        const auto item_type = ply_type(t[3]);
        if (!count_type || !count_type->integer || !item_type)
          throw FormatError(here + "malformed list property: expected 'property list " +
                            "INTEGER_TYPE TYPE NAME'");
        property = {std::string(t[4]), true, *count_type, *item_type};
      } else if (t.size() == 3) {
        const auto type = ply_type(t[1]);
        if (!type) throw FormatError(here + "unknown property type " + quoted(t[1]));
        property = {std::string(t[2]), false, {}, *type};
      } else {
        throw FormatError(here + "malformed property line: expected 'property TYPE NAME'");
      }
      header.elements.back().properties.push_back(std::move(property));
      continue;
    }
    throw FormatError(here + "unknown PLY header keyword " + quoted(keyword));
  }
  return header;
}

/// The fewest bytes one record of `element` can take; the face's corner list (property
/// `corner_list`, -1 for other elements) counts three corners since faces with fewer are
/// refused, other lists none.
long long min_record_bytes(const PlyElement& element, PlyFormat format, int corner_list) {
  long long bytes = 0;
  for (size_t k = 0; k < element.properties.size(); ++k) {
    const PlyProperty& p = element.properties[k];
    const bool corners = static_cast<int>(k) == corner_list;
    if (format == PlyFormat::ascii)  // a token and its separator
      bytes += p.is_list ? 2 + (corners ? 3 * 2 : 0) : 2;
    else
      bytes += p.is_list ? p.count_type.size + (corners ? 3 * p.type.size : 0) : p.type.size;
  }
  return bytes;
}

/// Reads a PLY's data, one number at a time, in either encoding.
class PlyValues {
 public:
  PlyValues(const std::string& path, std::string_view data, PlyFormat format, long long line,
            size_t offset, const Progress& progress)
      : path_(path),
        format_(format),
        bytes_(path, data, format == PlyFormat::binary_big_endian),
        tokens_(data, line) {
    bytes_.set_base(offset);
    if (format == PlyFormat::ascii)
      tokens_.set_progress(&progress, offset);
    else
      bytes_.set_progress(&progress);
  }

  /// The next number as a double (coordinates).
  double real(const PlyType& type) {
    if (format_ != PlyFormat::ascii) return bytes_.number(type.size, type.integer, type.is_signed);
    const std::string_view token = next_token();
    double value = 0.0;
    if (!parse_double(token, value))
      throw FormatError(at(path_, tokens_.line()) + quoted(token) + " is not a number");
    return value;
  }

  /// The next number, which must be an integer (counts and indices).
  long long integer(const PlyType& type) {
    if (format_ != PlyFormat::ascii) {
      if (!type.integer) {
        const double value = bytes_.number(type.size, false, true);
        if (!(std::abs(value) < 9.0e15) || value != std::floor(value))
          throw FormatError(path_ + ": byte " + std::to_string(bytes_.offset()) +
                            ": a vertex index that is not an integer");
        return static_cast<long long>(value);
      }
      return static_cast<long long>(bytes_.number(type.size, true, type.is_signed));
    }
    const std::string_view token = next_token();
    long long value = 0;
    if (!parse_integer(token, value))
      throw FormatError(at(path_, tokens_.line()) + quoted(token) + " is not an integer");
    return value;
  }

  /// Bytes (binary) or characters (ASCII) not read yet.
  long long remaining() const {
    return format_ == PlyFormat::ascii ? tokens_.remaining() : bytes_.remaining();
  }

  /// "path:line: " or "path: byte N: " for a message about the next number.
  std::string where() {
    if (format_ != PlyFormat::ascii)
      return path_ + ": byte " + std::to_string(bytes_.offset()) + ": ";
    tokens_.skip_space();
    return at(path_, tokens_.line());
  }

 private:
  std::string_view next_token() {
    const std::string_view token = tokens_.next();
    if (token.empty())
      throw FormatError(path_ + ": truncated: the file ends at line " +
                        std::to_string(tokens_.line()) + " before the data the header declares");
    return token;
  }

  const std::string& path_;
  PlyFormat format_;
  ByteCursor bytes_;
  TokenCursor tokens_;
};

}  // namespace

PolygonSoup read_ply(const std::string& path, const std::string& text, const ReadLimits& limits) {
  const PlyHeader header = parse_header(path, text, limits.progress);
  const PlyElement* vertices = nullptr;
  const PlyElement* faces = nullptr;
  for (const PlyElement& e : header.elements) {
    if (e.name == "vertex") vertices = &e;
    if (e.name == "face") faces = &e;
  }
  if (!vertices || !faces)
    throw FormatError(path + ": PLY header declares no vertex or no face element");
  int xyz[3] = {-1, -1, -1};
  for (size_t k = 0; k < vertices->properties.size(); ++k) {
    const PlyProperty& p = vertices->properties[k];
    for (int c = 0; c < 3; ++c)
      if (!p.is_list && p.name == std::string(1, static_cast<char>('x' + c)))
        xyz[c] = static_cast<int>(k);
  }
  if (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0)
    throw FormatError(at(path, vertices->line) + "the vertex element has no x, y and z");
  int corners = -1;
  for (size_t k = 0; k < faces->properties.size(); ++k) {
    const PlyProperty& p = faces->properties[k];
    if (p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index"))
      corners = static_cast<int>(k);
  }
  if (corners < 0)
    throw FormatError(at(path, faces->line) + "the face element has no vertex_indices list");

  // Every count against the ceiling and against the bytes after the header.
  long long needed = 0;
  for (const PlyElement& e : header.elements) {
    if (e.count > limits.max_faces)
      throw FormatError(at(path, e.line) + "the header declares " + std::to_string(e.count) + " " +
                        e.name.substr(0, 40) + " elements, more than the limit of " +
                        std::to_string(limits.max_faces) + limits.raise_hint());
    const long long record = min_record_bytes(e, header.format, &e == faces ? corners : -1);
    needed = checked_add(needed, checked_multiply(e.count, record));
  }
  const auto available = static_cast<long long>(text.size() - header.data_offset);
  // In ASCII the last number needs no separator after it.
  const long long slack = header.format == PlyFormat::ascii ? 1 : 0;
  if (needed > available + slack)
    throw FormatError(
        path + ": truncated: the header declares " + std::to_string(vertices->count) +
        " vertices and " + std::to_string(faces->count) + " faces, which need at least " +
        (needed == kCountOverflow ? std::string("more than 2^63") : std::to_string(needed)) +
        " bytes, but the file has " + std::to_string(available) + " after its header");

  PlyValues values(path, std::string_view(text).substr(header.data_offset), header.format,
                   header.data_line, header.data_offset, limits.progress);
  PolygonSoup soup;
  soup.points.reserve(static_cast<size_t>(vertices->count));
  soup.polygons.reserve(static_cast<size_t>(faces->count));
  for (const PlyElement& e : header.elements) {
    for (long long i = 0; i < e.count; ++i) {
      std::array<double, 3> point{};
      for (size_t k = 0; k < e.properties.size(); ++k) {
        const PlyProperty& p = e.properties[k];
        if (!p.is_list) {
          const double value = values.real(p.type);
          if (&e == vertices)
            for (int c = 0; c < 3; ++c)
              if (xyz[c] == static_cast<int>(k)) point[c] = value;
          continue;
        }
        const std::string where = values.where();
        const long long n = values.integer(p.count_type);
        const bool is_corners = &e == faces && static_cast<int>(k) == corners;
        const long long item_bytes = header.format == PlyFormat::ascii ? 2 : p.type.size;
        if (is_corners && n < 3)
          throw FormatError(where + "face " + std::to_string(i) + " has " + std::to_string(n) +
                            " corners; a face needs at least 3");
        if (n < 0 || n > values.remaining() / item_bytes + 1)
          throw FormatError(where + e.name.substr(0, 40) + " " + std::to_string(i) +
                            ": a list of " + std::to_string(n) + " items, more than the " +
                            std::to_string(values.remaining()) + " bytes left can hold");
        std::vector<long long> polygon;
        if (is_corners) polygon.reserve(static_cast<size_t>(n));
        for (long long j = 0; j < n; ++j) {
          if (!is_corners) {
            values.real(p.type);
            continue;
          }
          const std::string corner_at = values.where();
          const long long v = values.integer(p.type);
          if (v < 0 || v >= vertices->count)
            throw FormatError(corner_at + "face " + std::to_string(i) + " refers to vertex " +
                              std::to_string(v) + ", but the file has " +
                              std::to_string(vertices->count) + " vertices (valid ids 0.." +
                              std::to_string(vertices->count - 1) + ")");
          polygon.push_back(v);
        }
        if (is_corners) soup.polygons.push_back(std::move(polygon));
      }
      if (&e == vertices) soup.points.push_back(point);
    }
  }
  return soup;
}

}  // namespace gics::detail
