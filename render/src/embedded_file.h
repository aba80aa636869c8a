// SPDX-License-Identifier: MIT
// A text file embedded at build time by cmake/GicsEmbedFiles.cmake (shaders, colormap tables).
#pragma once

#include <cstddef>
#include <string_view>

namespace gics {

struct EmbeddedFile {
  const char* name;  ///< file name without directories
  const char* text;
};

extern const EmbeddedFile kShaderFiles[];
extern const std::size_t kShaderFiles_count;
extern const EmbeddedFile kColormapFiles[];
extern const std::size_t kColormapFiles_count;

/// The embedded file called `name` in [files, files + count), or nullptr.
inline const EmbeddedFile* find_embedded(const EmbeddedFile* files, std::size_t count,
                                         std::string_view name) {
  for (std::size_t i = 0; i < count; ++i)
    if (name == files[i].name) return &files[i];
  return nullptr;
}

}  // namespace gics
