// SPDX-License-Identifier: MIT
#include "curve_files.h"

#include "gics/core/support/array_io.h"
#include "gics/core/support/atomic_file.h"
#include "gics/core/support/error.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <system_error>
#include <variant>

namespace gics::cli {
namespace {

/// crest_007.poly: zero-padded to the digits of the count, so names sort in curve order.
std::string curve_name(std::size_t i, std::size_t count) {
  const int width = std::max<int>(3, static_cast<int>(std::to_string(count).size()));
  char name[48];
  std::snprintf(name, sizeof name, "crest_%0*zu.poly", width, i);
  return name;
}

std::string bary_text(double x) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", x);
  return text;
}

}  // namespace

void write_poly_points(std::ostream& out, const std::vector<SurfacePoint>& points) {
  out << "# one surface point a line: FACE B0 B1 (B2 = 1 - B0 - B1)\n";
  for (const SurfacePoint& p : points)
    out << p.face << ' ' << bary_text(p.bary[0]) << ' ' << bary_text(p.bary[1]) << '\n';
}

void write_crest_folder(const std::filesystem::path& dir, const CrestLines& lines) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (!std::filesystem::is_directory(dir))
    throw IoError(dir.string() + ": cannot create the output folder");
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.starts_with("crest_") && entry.path().extension() == ".poly")
      std::filesystem::remove(entry.path(), ec);
  }
  nlohmann::json index = nlohmann::json::array();
  for (std::size_t i = 0; i < lines.lines.size(); ++i) {
    const CrestLine& l = lines.lines[i];
    write_file_atomically(dir / curve_name(i, lines.lines.size()), [&](std::ostream& out) {
      out << "# gics crest line " << i << ": " << to_string(l.type) << ", strength "
          << format_value(l.strength) << ", length " << format_value(l.length) << ", "
          << l.points.size() << " points" << (l.closed ? ", closed" : "") << '\n';
      write_poly_points(out, l.points);
    });
    index.push_back({{"file", curve_name(i, lines.lines.size())},
                     {"type", std::string(to_string(l.type))},
                     {"strength", l.strength},
                     {"length", l.length},
                     {"points", l.points.size()},
                     {"closed", l.closed}});
  }
  write_file_atomically(dir / "crest_lines.json",
                        [&](std::ostream& out) { out << index.dump(1) << '\n'; });
  write_file_atomically(dir / "crest_lines.obj", [&](std::ostream& out) {
    out << "# gics crest lines: one 'l' polyline a curve, in the order of crest_lines.json\n";
    std::size_t base = 1;
    for (std::size_t i = 0; i < lines.lines.size(); ++i) {
      const CrestLine& l = lines.lines[i];
      out << "o crest_" << i << '_' << to_string(l.type) << '\n';
      for (const auto& p : l.positions)
        out << "v " << format_value(p.x()) << ' ' << format_value(p.y()) << ' '
            << format_value(p.z()) << '\n';
      out << 'l';
      for (std::size_t k = 0; k < l.positions.size(); ++k) out << ' ' << base + k;
      out << '\n';
      base += l.positions.size();
    }
  });
}

CurveSet read_curves(const std::filesystem::path& path, const Mesh& mesh) {
  std::vector<std::filesystem::path> files;
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    for (const auto& entry : std::filesystem::directory_iterator(path))
      if (entry.path().extension() == ".poly") files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    if (files.empty()) throw IoError(path.string() + ": no .poly curve files in the folder");
  } else {
    files.push_back(path);
  }
  CurveSet set;
  for (const auto& file : files) {
    const Source s = parse_source("poly:" + file.string(), mesh);
    set.names.push_back(file.filename().string());
    set.curves.push_back(std::get<SurfacePolyline>(s.elements.front()));
  }
  return set;
}

}  // namespace gics::cli
