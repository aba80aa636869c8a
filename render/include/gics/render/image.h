// SPDX-License-Identifier: MIT
// 8-bit RGBA images (top row first) and PNG files through stb.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

namespace gics::render {

struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgba;  ///< width·height·4 bytes, rows top to bottom

  std::uint8_t* pixel(int x, int y) {
    return rgba.data() + 4 * (static_cast<std::size_t>(y) * width + x);
  }
  const std::uint8_t* pixel(int x, int y) const {
    return rgba.data() + 4 * (static_cast<std::size_t>(y) * width + x);
  }
};

/// Writes a PNG atomically (temporary file, then rename). Throws IoError.
void write_png(const Image& image, const std::filesystem::path& path);
/// Reads a PNG as RGBA. Throws IoError (missing) or FormatError (not a PNG).
Image read_png(const std::filesystem::path& path);
/// Averages factor×factor blocks (premultiplied alpha, so transparent edges stay clean).
Image downsample(const Image& image, int factor);

}  // namespace gics::render
