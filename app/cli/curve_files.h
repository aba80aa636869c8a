// SPDX-License-Identifier: MIT
// Crest-line folders on disk. `gics crest-lines --out DIR` writes one polyline file a curve,
// DIR/crest_NNN.poly, in the `poly:FILE` source syntax (one "FACE B0 B1" point a line, with
// '#' comment lines giving the type, strength and length), so any curve can be read back as a
// source; DIR/crest_lines.obj (an 'l' polyline a curve, for viewers) and DIR/crest_lines.json
// (an index: file, type, strength, length, points, closed per curve). `gics path` writes its
// .poly files with write_poly_points() too.
#pragma once

#include "gics/core/applications/crest_lines.h"
#include "gics/core/mesh/mesh.h"

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

namespace gics::cli {

/// Writes `points` in the poly:FILE syntax: a comment line naming the columns, then one
/// "FACE B0 B1" line a point (17 significant digits, so that parse_source reads them back).
void write_poly_points(std::ostream& out, const std::vector<SurfacePoint>& points);

/// Writes the folder (created if missing; each file atomically). Stale crest_*.poly files
/// from an earlier run are removed first, so the folder always holds exactly `lines`.
void write_crest_folder(const std::filesystem::path& dir, const CrestLines& lines);

/// Named polylines read back for matching.
struct CurveSet {
  std::vector<std::string> names;  ///< file names without the folder
  std::vector<SurfacePolyline> curves;
};

/// A folder (every *.poly in it, by name) or a single .poly file, validated on `mesh`. Throws
/// IoError when nothing can be read, InvalidArgument (file:line) on a bad point.
CurveSet read_curves(const std::filesystem::path& path, const Mesh& mesh);

}  // namespace gics::cli
