// SPDX-License-Identifier: MIT
// Binary OFF (Geomview): after the "OFF BINARY" line, int32 #vertices #faces #edges, then per
// vertex 3 float32 (plus normal, colour and texture floats for the N, C and ST variants), then
// per face int32 n, n int32 indices, int32 #colours and that many float32. Geomview writes big
// endian; OpenMesh writes the machine's order, so the order whose counts fit the file is used.
#include "byte_cursor.h"
#include "gics/core/support/error.h"
#include "readers.h"
#include "support/checked_count.h"

#include <exception>

namespace gics::detail {
namespace {

struct OffCounts {
  long long vertices = 0;
  long long faces = 0;
  long long needed = 0;  // fewest bytes the counts imply
};

constexpr long long kMinFaceBytes = 4 + 4 + 4;  // n, one index, #colours

OffCounts read_counts(const std::string& path, std::string_view data, bool big_endian,
                      int vertex_floats) {
  ByteCursor bytes(path, data, big_endian);
  OffCounts counts;
  counts.vertices = static_cast<long long>(bytes.number(4, true, true));
  counts.faces = static_cast<long long>(bytes.number(4, true, true));
  bytes.number(4, true, true);  // #edges, unused
  if (counts.vertices < 0 || counts.faces < 0) {
    counts.needed = kCountOverflow;
    return counts;
  }
  counts.needed = checked_add(12, checked_add(checked_multiply(counts.vertices, 4 * vertex_floats),
                                              checked_multiply(counts.faces, kMinFaceBytes)));
  return counts;
}

PolygonSoup read_data(const std::string& path, std::string_view data, size_t offset,
                      bool big_endian, int vertex_floats, const Progress& progress) {
  ByteCursor bytes(path, data, big_endian);
  bytes.set_base(offset);
  bytes.set_progress(&progress);
  const auto nv = static_cast<long long>(bytes.number(4, true, true));
  const auto nf = static_cast<long long>(bytes.number(4, true, true));
  bytes.number(4, true, true);
  PolygonSoup soup;
  soup.points.resize(static_cast<size_t>(nv));
  for (auto& p : soup.points)
    for (int k = 0; k < vertex_floats; ++k) {
      const double value = bytes.number(4, false, true);
      if (k < 3) p[static_cast<size_t>(k)] = value;
    }
  soup.polygons.reserve(static_cast<size_t>(nf));
  for (long long f = 0; f < nf; ++f) {
    const long long at_byte = bytes.offset();
    const auto n = static_cast<long long>(bytes.number(4, true, true));
    if (n < 1 || n > bytes.remaining() / 4)
      throw FormatError(path + ": byte " + std::to_string(at_byte) + ": face " + std::to_string(f) +
                        " declares " + std::to_string(n) + " corners, which the " +
                        std::to_string(bytes.remaining()) + " bytes left cannot hold");
    std::vector<long long> polygon(static_cast<size_t>(n));
    for (auto& v : polygon) {
      v = static_cast<long long>(bytes.number(4, true, true));
      if (v < 0 || v >= nv)
        throw FormatError(path + ": byte " + std::to_string(bytes.offset() - 4) + ": face " +
                          std::to_string(f) + " refers to vertex " + std::to_string(v) +
                          ", but the file has " + std::to_string(nv) + " vertices");
    }
    const auto colours = static_cast<long long>(bytes.number(4, true, true));
    if (colours < 0 || colours > 4)
      throw FormatError(path + ": byte " + std::to_string(bytes.offset() - 4) + ": face " +
                        std::to_string(f) + " declares " + std::to_string(colours) +
                        " colour components (at most 4)");
    for (long long k = 0; k < colours; ++k) bytes.number(4, false, true);
    soup.polygons.push_back(std::move(polygon));
  }
  return soup;
}

}  // namespace

PolygonSoup read_off_binary(const std::string& path, std::string_view data, size_t offset,
                            int vertex_floats, const ReadLimits& limits) {
  if (data.size() < 12)
    throw FormatError(path +
                      ": truncated: binary OFF needs 12 bytes of counts after its "
                      "header line, the file has " +
                      std::to_string(data.size()));
  const auto available = static_cast<long long>(data.size());
  const OffCounts big = read_counts(path, data, true, vertex_floats);
  const OffCounts little = read_counts(path, data, false, vertex_floats);
  const bool big_fits = big.needed <= available;
  const bool little_fits = little.needed <= available;
  if (!big_fits && !little_fits)
    throw FormatError(path + ": truncated: the binary header declares " +
                      std::to_string(big.vertices) + " vertices and " + std::to_string(big.faces) +
                      " faces (big endian; " + std::to_string(little.vertices) + " and " +
                      std::to_string(little.faces) + " little endian), more than the " +
                      std::to_string(available) + " bytes after the header line can hold");
  for (const OffCounts* c : {&big, &little})
    if ((c == &big ? big_fits : little_fits) &&
        (c->vertices > limits.max_faces || c->faces > limits.max_faces))
      throw FormatError(path + ": the header declares " + std::to_string(c->vertices) +
                        " vertices and " + std::to_string(c->faces) +
                        " faces, more than the limit of " + std::to_string(limits.max_faces) +
                        limits.raise_hint());
  if (!big_fits) return read_data(path, data, offset, false, vertex_floats, limits.progress);
  try {
    return read_data(path, data, offset, true, vertex_floats, limits.progress);
  } catch (const FormatError&) {
    if (!little_fits) throw;
    const std::exception_ptr big_endian_error = std::current_exception();
    try {
      return read_data(path, data, offset, false, vertex_floats, limits.progress);
    } catch (const FormatError&) {
      std::rethrow_exception(big_endian_error);  // the specified order's message
    }
  }
}

}  // namespace gics::detail
