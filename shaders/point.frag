#version 330 core
// A disc with a dark rim, anti-aliased.
uniform float u_size;  // pixels
in vec4 g_color;
in vec2 g_corner;
layout(location = 0) out vec4 o_color;

void main() {
  float radius_pixels = 0.5 * u_size + 1.0;
  float r = length(g_corner) * radius_pixels;  // pixels from the centre
  float outer = 0.5 * u_size;
  float coverage = 1.0 - smoothstep(outer - 0.5, outer + 0.5, r);
  if (coverage <= 0.0) discard;
  float rim = smoothstep(outer - 2.5, outer - 1.5, r);
  o_color = vec4(mix(g_color.rgb, vec3(0.05), rim), g_color.a * coverage);
}
