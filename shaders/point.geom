#version 330 core
// A screen-aligned square sprite of u_size pixels around each point.
layout(points) in;
layout(triangle_strip, max_vertices = 4) out;

uniform vec2 u_viewport;
uniform float u_size;  // pixels

in vec4 v_color[];
out vec4 g_color;
out vec2 g_corner;  // -1..1 over the sprite

void main() {
  vec4 c = gl_in[0].gl_Position;
  if (c.w <= 0.0) return;
  vec2 half_extent = vec2(0.5 * u_size + 1.0) / (0.5 * u_viewport) * c.w;
  for (int i = 0; i < 4; ++i) {
    vec2 corner = vec2(i % 2 == 0 ? -1.0 : 1.0, i < 2 ? -1.0 : 1.0);
    g_color = v_color[0];
    g_corner = corner;
    gl_Position = c + vec4(corner * half_extent, 0.0, 0.0);
    EmitVertex();
  }
  EndPrimitive();
}
