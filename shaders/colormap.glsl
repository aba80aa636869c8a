// Colormap lookup shared by every pass. u_colormaps holds one 256-texel row per colormap (the
// tables of resources/colormaps, linear filtering); t in [0, 1] maps to texel centres so the GPU
// interpolates exactly as gics::render::colormap_color does on the CPU.
uniform sampler2D u_colormaps;
uniform float u_colormap_row;  // (row + 0.5) / rows

vec3 colormap(float t) {
  float u = (clamp(t, 0.0, 1.0) * 255.0 + 0.5) / 256.0;
  return texture(u_colormaps, vec2(u, u_colormap_row)).rgb;
}
