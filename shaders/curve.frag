#version 330 core
uniform float u_width;  // pixels
in vec4 g_color;
noperspective in float g_across;
layout(location = 0) out vec4 o_color;

void main() {
  float half_width = 0.5 * u_width;
  float pixels = abs(g_across) * (half_width + 0.5);
  float coverage = 1.0 - smoothstep(half_width - 0.5, half_width + 0.5, pixels);
  if (coverage <= 0.0) discard;
  o_color = vec4(g_color.rgb, g_color.a * coverage);
}
