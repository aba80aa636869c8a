// SPDX-License-Identifier: MIT
// Colormaps for scalar fields: viridis, magma, coolwarm, turbo and grey, as 256-entry tables
// (resources/colormaps, from matplotlib) embedded at build time. The shaders sample the same
// tables, so colormap_color() is what the GPU draws.
#pragma once

#include <array>
#include <string_view>
#include <vector>

namespace gics::render {

enum class Colormap { viridis, magma, coolwarm, turbo, grey };

using Rgb = std::array<float, 3>;
using Rgba = std::array<float, 4>;

/// All colormaps, in table-row order.
inline constexpr std::array<Colormap, 5> kColormaps = {
    Colormap::viridis, Colormap::magma, Colormap::coolwarm, Colormap::turbo, Colormap::grey};

/// "viridis", "magma", "coolwarm", "turbo", "grey".
std::string_view colormap_name(Colormap map);
/// Parses a colormap name ("gray" accepted too); throws InvalidArgument listing the names.
Colormap parse_colormap(std::string_view name);

/// The 256 RGB entries in [0, 1] of a colormap.
const std::vector<Rgb>& colormap_table(Colormap map);
/// The colour at t in [0, 1] (clamped), linearly interpolated between entries placed at
/// i / 255 — the GPU's texel-centre lookup.
Rgb colormap_color(Colormap map, float t);

}  // namespace gics::render
