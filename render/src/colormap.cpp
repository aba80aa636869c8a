// SPDX-License-Identifier: MIT
#include "gics/render/colormap.h"

#include "embedded_file.h"
#include "gics/core/support/error.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <sstream>
#include <string>

namespace gics::render {
namespace {

std::vector<Rgb> parse_table(Colormap map) {
  const std::string file = std::string(colormap_name(map)) + ".csv";
  const EmbeddedFile* embedded = find_embedded(kColormapFiles, kColormapFiles_count, file);
  GICS_CHECK(embedded != nullptr, "colormap table " + file + " is not embedded");
  std::vector<Rgb> table;
  std::istringstream lines(embedded->text);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.empty() || line[0] == '#') continue;
    Rgb rgb{};
    char* p = line.data();
    for (float& c : rgb) {
      char* end = nullptr;
      c = std::strtof(p, &end);
      GICS_CHECK(end != p, "malformed colormap row in " + file);
      p = (*end == ',') ? end + 1 : end;
    }
    table.push_back(rgb);
  }
  GICS_CHECK(table.size() == 256, file + " must have 256 rows");
  return table;
}

}  // namespace

std::string_view colormap_name(Colormap map) {
  switch (map) {
    case Colormap::viridis:
      return "viridis";
    case Colormap::magma:
      return "magma";
    case Colormap::coolwarm:
      return "coolwarm";
    case Colormap::turbo:
      return "turbo";
    case Colormap::grey:
      return "grey";
  }
  return "viridis";
}

Colormap parse_colormap(std::string_view name) {
  for (Colormap map : kColormaps)
    if (name == colormap_name(map)) return map;
  if (name == "gray") return Colormap::grey;
  throw InvalidArgument("unknown colormap '" + std::string(name) +
                        "' (expected viridis, magma, coolwarm, turbo or grey)");
}

const std::vector<Rgb>& colormap_table(Colormap map) {
  static std::once_flag once;
  static std::vector<std::vector<Rgb>> tables;
  std::call_once(once, [] {
    for (Colormap m : kColormaps) tables.push_back(parse_table(m));
  });
  return tables[static_cast<std::size_t>(map)];
}

Rgb colormap_color(Colormap map, float t) {
  const auto& table = colormap_table(map);
  const float x = std::clamp(std::isnan(t) ? 0.0f : t, 0.0f, 1.0f) * 255.0f;
  const auto i = static_cast<std::size_t>(std::min(std::floor(x), 254.0f));
  const float w = x - static_cast<float>(i);
  Rgb out{};
  for (int c = 0; c < 3; ++c) out[c] = (1.0f - w) * table[i][c] + w * table[i + 1][c];
  return out;
}

}  // namespace gics::render
