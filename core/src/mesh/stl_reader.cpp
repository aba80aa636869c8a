// SPDX-License-Identifier: MIT
// STL goes through OpenMesh's reader; since it accepts truncated files silently and reads a
// malformed number as 0, the size a binary layout implies and an ASCII file's keywords and
// coordinates are checked here first. OpenMesh's own log never reaches stderr: it is captured
// while reading and folded into the one message we throw.
#include "gics/core/support/error.h"
#include "readers.h"
#include "soup_importer.h"
#include "support/text_lines.h"

#include <OpenMesh/Core/IO/IOManager.hh>
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <mutex>
#include <sstream>

namespace gics::detail {
namespace {

/// OpenMesh's omerr/omout/omlog, pointed once per process at a buffer that each read through
/// OpenMesh takes under a lock. Their stream buffers are swapped rather than their targets
/// disconnected: OpenMesh's multiplexer never deletes a disconnected target (a leak).
class OpenMeshLog {
 public:
  static OpenMeshLog& instance() {
    static OpenMeshLog log;
    return log;
  }
  std::mutex& mutex() { return mutex_; }
  /// The first line logged since the last call, without its newline; the buffer is cleared.
  std::string take_first_line() {
    std::string text = buffer_.str();
    buffer_.str({});
    const size_t end = text.find('\n');
    if (end != std::string::npos) text.resize(end);
    return text.substr(0, 200);
  }

 private:
  OpenMeshLog() {
    for (int i = 0; i < 3; ++i) saved_[i] = streams()[i]->rdbuf(&buffer_);
  }
  ~OpenMeshLog() {
    for (int i = 0; i < 3; ++i) streams()[i]->rdbuf(saved_[i]);
  }
  static std::array<std::ostream*, 3> streams() { return {&omerr(), &omout(), &omlog()}; }

  std::mutex mutex_;
  std::stringbuf buffer_;
  std::array<std::streambuf*, 3> saved_{};
};

// OpenMesh's ASCII STL reader reads numbers, not keywords: a misspelt "vertx", a loop of four
// vertices or a facet without its loop were accepted with vertices dropped or invented, and
// "vertex 0 NaN 0" read as 0. So the grammar is checked here first, line by line:
//   solid [name] { facet normal x y z / outer loop / 3 × vertex x y z / endloop / endfacet }
//   endsolid [name]    (and further solids after it)
// with three finite coordinates per vertex (normals are not used, any three numbers pass).
// Returns the number of facets.
long long check_ascii_stl(const std::string& path, const std::string& text,
                          const ReadLimits& limits) {
  enum class Expect { solid, facet_or_end, outer_loop, vertex, endloop, endfacet };
  static const char* const kExpected[] = {
      "'solid'", "'facet' or 'endsolid'", "'outer loop'", "'vertex'", "'endloop'", "'endfacet'"};
  TextLines lines(text, &limits.progress);
  Expect expect = Expect::solid;
  int vertices = 0;
  long long facets = 0;
  const auto coordinates = [&](const std::vector<std::string_view>& t) {
    if (t.size() != 4)
      throw FormatError(at(path, lines.line()) +
                        "malformed: a vertex needs three coordinates, got " +
                        std::to_string(t.size() - 1));
    for (size_t k = 1; k < 4; ++k) {
      double value = 0.0;
      if (!parse_double(t[k], value) || !std::isfinite(value))
        throw FormatError(at(path, lines.line()) + "vertex coordinate '" +
                          std::string(t[k].substr(0, 40)) + "' is not a finite number");
    }
  };
  while (lines.next()) {
    const auto& t = lines.tokens();
    const std::string_view k = t[0];
    if (expect == Expect::solid && k == "solid") {
      expect = Expect::facet_or_end;
    } else if (expect == Expect::facet_or_end && k == "endsolid") {
      expect = Expect::solid;
    } else if (expect == Expect::facet_or_end && k == "facet" && t.size() >= 2 &&
               t[1] == "normal") {
      if (t.size() != 5)
        throw FormatError(at(path, lines.line()) + "malformed: 'facet normal' needs three numbers");
      if (++facets > limits.max_faces)
        throw FormatError(at(path, lines.line()) + "more than " + std::to_string(limits.max_faces) +
                          " facets, the limit" + limits.raise_hint());
      expect = Expect::outer_loop;
    } else if (expect == Expect::outer_loop && k == "outer" && t.size() == 2 && t[1] == "loop") {
      expect = Expect::vertex;
      vertices = 0;
    } else if ((expect == Expect::vertex || expect == Expect::endloop) && k == "vertex") {
      if (expect == Expect::endloop)
        throw FormatError(at(path, lines.line()) + "a facet with more than 3 vertices");
      coordinates(t);
      if (++vertices == 3) expect = Expect::endloop;
    } else if (expect == Expect::endloop && k == "endloop" && t.size() == 1) {
      expect = Expect::endfacet;
    } else if (expect == Expect::endfacet && k == "endfacet" && t.size() == 1) {
      expect = Expect::facet_or_end;
    } else {
      throw FormatError(at(path, lines.line()) + "malformed ASCII STL: expected " +
                        kExpected[static_cast<int>(expect)] + ", found '" +
                        std::string(k.substr(0, 40)) + "'");
    }
  }
  if (expect != Expect::solid)
    throw FormatError(path + ": truncated: the file ends before its 'endsolid'");
  return facets;
}

}  // namespace

PolygonSoup read_with_openmesh(const std::string& path) {
  OpenMeshLog& log = OpenMeshLog::instance();
  const std::lock_guard<std::mutex> lock(log.mutex());
  log.take_first_line();  // whatever OpenMesh logged outside a read
  PolygonSoup soup;
  SoupImporter importer(soup);
  OpenMesh::IO::Options options;
  const bool read = OpenMesh::IO::IOManager().read(path, importer, options);
  const std::string said = log.take_first_line();
  if (!read)
    throw FormatError(path + ": malformed" + (said.empty() ? "" : " (OpenMesh: " + said + ")"));
  if (importer.used_unsupported_calls())
    throw FormatError(path + ": the file describes halfedges, not faces; convert it to OFF or PLY");
  return soup;
}

PolygonSoup read_stl(const std::string& path, const std::string& text, const ReadLimits& limits) {
  // Binary STL: 80-byte header, uint32 triangle count, 50 bytes per triangle.
  std::uint32_t count = 0;
  if (text.size() >= 84) std::memcpy(&count, text.data() + 80, sizeof(count));
  const unsigned long long binary_size = 84ULL + 50ULL * count;
  const bool looks_ascii = text.rfind("solid", 0) == 0;
  if (looks_ascii && !(text.size() >= 84 && text.size() == binary_size)) {
    const size_t tail = text.size() > 512 ? text.size() - 512 : 0;
    if (text.find("endsolid", tail) == std::string::npos)
      throw FormatError(path + ": truncated: ASCII STL without a closing 'endsolid'");
    check_ascii_stl(path, text, limits);
    return read_with_openmesh(path);
  }
  if (text.size() < 84)
    throw FormatError(path + ": truncated: " + std::to_string(text.size()) +
                      " bytes is shorter than a binary STL header (84 bytes)");
  if (text.size() < binary_size)
    throw FormatError(path + ": truncated: the binary STL header declares " +
                      std::to_string(count) + " triangles (" + std::to_string(binary_size) +
                      " bytes), but the file has " + std::to_string(text.size()) + " bytes");
  if (count > limits.max_faces)
    throw FormatError(path + ": the binary STL header declares " + std::to_string(count) +
                      " triangles, more than the limit of " + std::to_string(limits.max_faces) +
                      limits.raise_hint());
  return read_with_openmesh(path);
}

}  // namespace gics::detail
