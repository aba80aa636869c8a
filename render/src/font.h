// SPDX-License-Identifier: MIT
// The overlay font: DejaVu Sans (Debian's fonts-dejavu-core, Bitstream Vera licence), embedded
// at build time as the shaders are, so PNGs look the same on every machine. Dear ImGui
// rasterizes it at each frame's pixel size; layout measures text with the same metrics.
#pragma once

#include <cstddef>
#include <span>

namespace gics {
extern const unsigned char kOverlayFont[];
extern const std::size_t kOverlayFont_size;
}  // namespace gics

namespace gics::render {

/// The embedded TrueType file.
inline std::span<const unsigned char> overlay_font() {
  return {kOverlayFont, kOverlayFont_size};
}

/// The code points the overlays use (Latin-1, Greek, dashes, super- and subscripts, arrows,
/// a few maths signs) as Dear ImGui's zero-terminated list of inclusive ranges.
const unsigned short* overlay_glyph_ranges();

}  // namespace gics::render
