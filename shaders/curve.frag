#version 330 core
uniform float u_width;    // pixels, the dark edges included
uniform float u_outline;  // pixels of dark edge on each side (0: none), so curves read on any map
in vec4 g_color;
noperspective in float g_across;
layout(location = 0) out vec4 o_color;

void main() {
  float half_width = 0.5 * u_width;
  float pixels = abs(g_across) * (half_width + 0.5);
  float coverage = 1.0 - smoothstep(half_width - 0.5, half_width + 0.5, pixels);
  if (coverage <= 0.0) discard;
  float edge = u_outline > 0.0 ? smoothstep(half_width - u_outline - 0.5, half_width - u_outline + 0.5, pixels) : 0.0;
  o_color = vec4(mix(g_color.rgb, vec3(0.05), edge), g_color.a * coverage);
}
