// SPDX-License-Identifier: MIT
#include "gics/core/support/error.h"
#include "readers.h"
#include "support/text_lines.h"

#include <algorithm>

namespace gics::detail {
namespace {

/// Float32 per binary vertex record of an OFF keyword: 3, +2 for ST, +4 for C, +3 for N.
int binary_vertex_floats(std::string_view keyword) {
  int floats = 3;
  if (keyword.find("ST") != std::string_view::npos) floats += 2;
  if (keyword.find('C') != std::string_view::npos) floats += 4;
  if (keyword.find('N') != std::string_view::npos) floats += 3;
  return floats;
}

}  // namespace

PolygonSoup read_off(const std::string& path, const std::string& text, const ReadLimits& limits) {
  TextLines lines(text, &limits.progress);
  if (!lines.next()) throw FormatError(path + ": empty file (expected an OFF header)");
  const std::string_view keyword = lines.tokens()[0];
  if (keyword.size() < 3 || keyword.substr(keyword.size() - 3) != "OFF")
    throw FormatError(at(path, lines.line()) + "not an OFF file: expected 'OFF', found '" +
                      std::string(keyword.substr(0, 40)) + "'");
  if (keyword.find('4') != std::string_view::npos || keyword.find('n') != std::string_view::npos)
    throw FormatError(at(path, lines.line()) + "'" + std::string(keyword) +
                      "' (not 3-dimensional) is not supported");
  std::vector<std::string_view> counts(lines.tokens().begin() + 1, lines.tokens().end());
  if (!counts.empty() && counts[0] == "BINARY") {
    // The binary data starts after the keyword line.
    const size_t binary = text.find('\n', static_cast<size_t>(counts[0].data() - text.data()));
    const size_t offset = binary == std::string::npos ? text.size() : binary + 1;
    return read_off_binary(path, std::string_view(text).substr(offset), offset,
                           binary_vertex_floats(keyword), limits);
  }
  if (counts.empty()) {
    if (!lines.next())
      throw FormatError(at(path, lines.line()) + "truncated: no vertex and face counts");
    counts = lines.tokens();
  }
  long long nv = 0;
  long long nf = 0;
  if (counts.size() < 2 || !parse_integer(counts[0], nv) || !parse_integer(counts[1], nf) ||
      nv < 0 || nf < 0 || nv > (1LL << 31) || nf > (1LL << 31))
    throw FormatError(at(path, lines.line()) +
                      "malformed OFF header: expected '#vertices #faces #edges'");
  if (nv > limits.max_faces || nf > limits.max_faces)
    throw FormatError(at(path, lines.line()) + "the header declares " + std::to_string(nv) +
                      " vertices and " + std::to_string(nf) + " faces, more than the limit of " +
                      std::to_string(limits.max_faces) + limits.raise_hint());

  PolygonSoup soup;
  // Reserve no more than the text can hold: a vertex line takes at least 6 bytes ("0 0 0\n"),
  // a face line 4 ("1 0\n"); a larger count is reported as truncated once the text ends.
  const auto bytes = static_cast<long long>(text.size());
  soup.points.reserve(static_cast<size_t>(std::min(nv, bytes / 6 + 1)));
  soup.polygons.reserve(static_cast<size_t>(std::min(nf, bytes / 4 + 1)));
  const auto truncated = [&]() {
    return FormatError(path + ": truncated: the header declares " + std::to_string(nv) +
                       " vertices and " + std::to_string(nf) + " faces, but the file ends after " +
                       std::to_string(soup.points.size()) + " vertices and " +
                       std::to_string(soup.polygons.size()) + " faces (line " +
                       std::to_string(lines.line()) + ")");
  };
  for (long long i = 0; i < nv; ++i) {
    if (!lines.next()) throw truncated();
    const auto& t = lines.tokens();
    std::array<double, 3> p{};
    for (int k = 0; k < 3; ++k) {
      if (k >= static_cast<int>(t.size()))
        throw FormatError(at(path, lines.line()) + "vertex " + std::to_string(i) + " has " +
                          std::to_string(t.size()) + " coordinates, expected 3");
      if (!parse_double(t[k], p[k]))
        throw FormatError(at(path, lines.line()) + "vertex " + std::to_string(i) + ": '" +
                          std::string(t[k].substr(0, 40)) + "' is not a number");
    }
    soup.points.push_back(p);
  }
  for (long long f = 0; f < nf; ++f) {
    if (!lines.next()) throw truncated();
    const auto& t = lines.tokens();
    long long n = 0;
    if (!parse_integer(t[0], n) || n < 1)
      throw FormatError(at(path, lines.line()) + "face " + std::to_string(f) +
                        ": expected the number of corners, found '" +
                        std::string(t[0].substr(0, 40)) + "'");
    if (n > static_cast<long long>(t.size()) - 1)  // not n + 1: n may be 2^63 - 1
      throw FormatError(at(path, lines.line()) + "face " + std::to_string(f) + " declares " +
                        std::to_string(n) + " corners but lists " + std::to_string(t.size() - 1));
    std::vector<long long> polygon(static_cast<size_t>(n));
    for (long long k = 0; k < n; ++k) {
      if (!parse_integer(t[k + 1], polygon[k]))
        throw FormatError(at(path, lines.line()) + "face " + std::to_string(f) + ": '" +
                          std::string(t[k + 1].substr(0, 40)) + "' is not a vertex index");
      if (polygon[k] < 0 || polygon[k] >= nv)
        throw FormatError(at(path, lines.line()) + "face " + std::to_string(f) +
                          " refers to vertex " + std::to_string(polygon[k]) +
                          ", but the file has " + std::to_string(nv) + " vertices (valid ids 0.." +
                          std::to_string(nv - 1) + ")");
    }
    soup.polygons.push_back(std::move(polygon));
  }
  return soup;
}

}  // namespace gics::detail
