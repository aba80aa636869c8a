#version 330 core
// Per triangle: the face normal (flat shading), barycentric corners (picking) and the distance in
// pixels from each fragment to the three edges (anti-aliased wireframe).
layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;

uniform vec2 u_viewport;     // pixels of the cell
uniform float u_wire_width;  // pixels

in VertexData {
  vec3 view_pos;
  vec3 view_normal;
  float scalar;
} v_in[];

out FragmentData {
  vec3 view_pos;
  vec3 view_normal;
  float scalar;
  vec3 barycentric;
  noperspective vec3 edge_pixels;
  flat vec3 face_normal;
  flat float wire_strength;  // 1, fading to 0.25 where triangles are a few wire widths across
} g_out;

void main() {
  vec2 p[3];
  for (int i = 0; i < 3; ++i) p[i] = 0.5 * u_viewport * gl_in[i].gl_Position.xy / gl_in[i].gl_Position.w;
  float area = abs((p[1].x - p[0].x) * (p[2].y - p[0].y) - (p[2].x - p[0].x) * (p[1].y - p[0].y));
  vec3 heights = vec3(area / max(length(p[2] - p[1]), 1e-9), area / max(length(p[2] - p[0]), 1e-9),
                      area / max(length(p[1] - p[0]), 1e-9));
  vec3 n = cross(v_in[1].view_pos - v_in[0].view_pos, v_in[2].view_pos - v_in[0].view_pos);
  // A dense mesh seen small would turn solid wire colour: its lines fade instead.
  float smallest = min(heights.x, min(heights.y, heights.z));
  float strength = mix(0.25, 1.0, smoothstep(2.0 * u_wire_width, 8.0 * u_wire_width, smallest));
  for (int i = 0; i < 3; ++i) {
    g_out.view_pos = v_in[i].view_pos;
    g_out.view_normal = v_in[i].view_normal;
    g_out.scalar = v_in[i].scalar;
    g_out.barycentric = vec3(i == 0, i == 1, i == 2);
    g_out.edge_pixels = vec3(i == 0, i == 1, i == 2) * heights;
    g_out.face_normal = n;
    g_out.wire_strength = strength;
    gl_PrimitiveID = gl_PrimitiveIDIn;
    gl_Position = gl_in[i].gl_Position;
    EmitVertex();
  }
  EndPrimitive();
}
