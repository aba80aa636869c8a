#version 330 core
// Screen-space ribbons: each segment (with its neighbours, lines_adjacency) becomes a quad of
// u_width pixels with mitred joins, since core-profile wide lines are not reliable.
layout(lines_adjacency) in;
layout(triangle_strip, max_vertices = 4) out;

uniform vec2 u_viewport;  // pixels of the cell
uniform float u_width;    // pixels (plus one for the anti-aliased rim)

in vec4 v_color[];
out vec4 g_color;
noperspective out float g_across;  // -1..1 across the ribbon

vec2 to_screen(vec4 clip) { return 0.5 * u_viewport * clip.xy / clip.w; }

void emit(vec4 clip, vec2 offset_pixels, vec4 color, float across) {
  g_color = color;
  g_across = across;
  gl_Position = clip + vec4(offset_pixels / (0.5 * u_viewport) * clip.w, 0.0, 0.0);
  EmitVertex();
}

void main() {
  vec4 c0 = gl_in[0].gl_Position, c1 = gl_in[1].gl_Position;
  vec4 c2 = gl_in[2].gl_Position, c3 = gl_in[3].gl_Position;
  if (c1.w <= 0.0 || c2.w <= 0.0) return;  // behind the eye
  vec2 p0 = to_screen(c0), p1 = to_screen(c1), p2 = to_screen(c2), p3 = to_screen(c3);
  vec2 dir = p2 - p1;
  if (dot(dir, dir) < 1e-12) return;
  dir = normalize(dir);
  vec2 normal = vec2(-dir.y, dir.x);
  // A point equal to its neighbour marks an open end: no join there.
  vec2 d0 = p1 - p0, d3 = p3 - p2;
  vec2 n1 = dot(d0, d0) > 1e-12 ? normalize(normalize(d0) + dir) : dir;
  vec2 n2 = dot(d3, d3) > 1e-12 ? normalize(dir + normalize(d3)) : dir;
  vec2 m1 = vec2(-n1.y, n1.x), m2 = vec2(-n2.y, n2.x);
  float half_width = 0.5 * u_width + 0.5;
  float l1 = half_width / max(dot(m1, normal), 0.5);  // mitre length, limited to 2x
  float l2 = half_width / max(dot(m2, normal), 0.5);
  emit(c1, m1 * l1, v_color[1], 1.0);
  emit(c1, -m1 * l1, v_color[1], -1.0);
  emit(c2, m2 * l2, v_color[2], 1.0);
  emit(c2, -m2 * l2, v_color[2], -1.0);
  EndPrimitive();
}
