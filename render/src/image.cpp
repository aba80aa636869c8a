// SPDX-License-Identifier: MIT
#include "gics/render/image.h"

#include "gics/core/support/atomic_file.h"
#include "gics/core/support/error.h"

#include <stb/stb_image.h>
#include <stb/stb_image_write.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <string>

namespace gics::render {
namespace {

void append_bytes(void* context, void* data, int size) {
  auto* out = static_cast<std::string*>(context);
  out->append(static_cast<const char*>(data), static_cast<std::size_t>(size));
}

}  // namespace

void write_png(const Image& image, const std::filesystem::path& path) {
  GICS_CHECK(image.width > 0 && image.height > 0 &&
                 image.rgba.size() == 4u * static_cast<std::size_t>(image.width) * image.height,
             "write_png: image size and pixel data disagree");
  std::string bytes;
  if (stbi_write_png_to_func(append_bytes, &bytes, image.width, image.height, 4, image.rgba.data(),
                             image.width * 4) == 0)
    throw IoError(path.string() + ": PNG encoding failed");
  write_file_atomically(path, [&](std::ostream& out) {
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  });
}

Image read_png(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path.string() + ": cannot open");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  int w = 0, h = 0, channels = 0;
  stbi_uc* data = stbi_load_from_memory(reinterpret_cast<const stbi_uc*>(bytes.data()),
                                        static_cast<int>(bytes.size()), &w, &h, &channels, 4);
  if (data == nullptr)
    throw FormatError(path.string() + ": not a readable PNG (" + stbi_failure_reason() + ")");
  Image image{w, h, std::vector<std::uint8_t>(data, data + 4 * static_cast<std::size_t>(w) * h)};
  stbi_image_free(data);
  return image;
}

Image downsample(const Image& image, int factor) {
  if (factor <= 1) return image;
  Image out{image.width / factor, image.height / factor, {}};
  out.rgba.resize(4 * static_cast<std::size_t>(out.width) * out.height);
  const float n = static_cast<float>(factor * factor);
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) {
      float sum[4] = {0, 0, 0, 0};
      for (int dy = 0; dy < factor; ++dy) {
        for (int dx = 0; dx < factor; ++dx) {
          const std::uint8_t* p = image.pixel(x * factor + dx, y * factor + dy);
          const float a = p[3] / 255.0f;
          for (int c = 0; c < 3; ++c) sum[c] += p[c] * a;
          sum[3] += p[3];
        }
      }
      std::uint8_t* q = out.pixel(x, y);
      const float alpha = sum[3] / n;
      for (int c = 0; c < 3; ++c)
        q[c] = static_cast<std::uint8_t>(
            alpha > 0.0f ? std::clamp(sum[c] / n * 255.0f / alpha + 0.5f, 0.0f, 255.0f) : 0.0f);
      q[3] = static_cast<std::uint8_t>(std::clamp(alpha + 0.5f, 0.0f, 255.0f));
    }
  }
  return out;
}

}  // namespace gics::render
