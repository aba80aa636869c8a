// SPDX-License-Identifier: MIT
#include "font.h"

#include "gics/core/support/error.h"
#include "gics/render/layout.h"

#include <stb_truetype.h>

#include <cstdint>
#include <string_view>

namespace gics::render {
namespace {

struct FontInfo {
  stbtt_fontinfo info{};
  FontInfo() {
    const auto bytes = overlay_font();
    if (stbtt_InitFont(&info, bytes.data(), stbtt_GetFontOffsetForIndex(bytes.data(), 0)) == 0)
      throw InternalError("the embedded overlay font is not a TrueType file");
  }
};

const FontInfo& font_info() {
  static const FontInfo f;
  return f;
}

// The next code point of UTF-8 text (U+FFFD for a malformed sequence), advancing `i`.
char32_t next_code_point(std::string_view s, std::size_t& i) {
  const auto byte = [&](std::size_t k) { return static_cast<std::uint8_t>(s[k]); };
  const std::uint8_t b = byte(i);
  int extra = 0;
  char32_t c = b;
  if (b >= 0xF0) {
    extra = 3;
    c = b & 0x07u;
  } else if (b >= 0xE0) {
    extra = 2;
    c = b & 0x0Fu;
  } else if (b >= 0xC0) {
    extra = 1;
    c = b & 0x1Fu;
  } else if (b >= 0x80) {
    ++i;
    return 0xFFFD;
  }
  ++i;
  for (int k = 0; k < extra; ++k) {
    if (i >= s.size() || (byte(i) & 0xC0u) != 0x80u) return 0xFFFD;
    c = (c << 6) | (byte(i) & 0x3Fu);
    ++i;
  }
  return c;
}

}  // namespace

const unsigned short* overlay_glyph_ranges() {
  static const unsigned short ranges[] = {
      0x0020, 0x00FF,  // Basic Latin, Latin-1 (·, ×, ², ³)
      0x0391, 0x03C9,  // Greek
      0x2013, 0x2014,  // dashes
      0x2022, 0x2022,  // bullet
      0x2026, 0x2026,  // ellipsis
      0x2070, 0x2089,  // superscripts and subscripts
      0x2190, 0x2193,  // arrows
      0x2212, 0x2212,  // minus sign
      0x221E, 0x221E,  // infinity
      0x2248, 0x2248,  // almost equal
      0x2264, 0x2265,  // less/greater or equal
      0,
  };
  return ranges;
}

float text_width(std::string_view text, float font_pixels) {
  const stbtt_fontinfo& f = font_info().info;
  const float scale = stbtt_ScaleForPixelHeight(&f, font_pixels);
  float width = 0.0f;
  for (std::size_t i = 0; i < text.size();) {
    const char32_t c = next_code_point(text, i);
    int advance = 0, bearing = 0;
    stbtt_GetCodepointHMetrics(&f, static_cast<int>(c), &advance, &bearing);
    width += static_cast<float>(advance) * scale;
  }
  return width;
}

}  // namespace gics::render
