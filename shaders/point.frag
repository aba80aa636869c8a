#version 330 core
// A marker that shows on every colormap: a disc of its colour inside a dark ring inside a white
// halo, anti-aliased. Whatever the surface's colour, one of the two rings contrasts with it.
uniform float u_size;   // diameter in pixels, rings included (each ring 14% of it)
uniform float u_scale;  // pixel scale: the rings are at least a pixel of it wide
in vec4 g_color;
in vec2 g_corner;
layout(location = 0) out vec4 o_color;

void main() {
  float radius_pixels = 0.5 * u_size + 1.0;
  float r = length(g_corner) * radius_pixels;  // pixels from the centre
  float outer = 0.5 * u_size;
  float coverage = 1.0 - smoothstep(outer - 0.5, outer + 0.5, r);
  if (coverage <= 0.0) discard;
  float halo = max(u_scale, 0.14 * u_size);
  float ring = max(u_scale, 0.14 * u_size);
  float inner = outer - halo - ring;
  vec3 c = mix(g_color.rgb, vec3(0.04), smoothstep(inner - 0.5, inner + 0.5, r));
  c = mix(c, vec3(1.0), smoothstep(outer - halo - 0.5, outer - halo + 0.5, r));
  o_color = vec4(c, g_color.a * coverage);
}
