#version 330 core
// Surface pass (and picking pass): positions in the shape's frame, per-vertex normal and scalar.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in float a_scalar;

uniform mat4 u_model_view;
uniform mat4 u_projection;

out VertexData {
  vec3 view_pos;
  vec3 view_normal;
  float scalar;
} v_out;

void main() {
  vec4 view = u_model_view * vec4(a_position, 1.0);
  v_out.view_pos = view.xyz;
  v_out.view_normal = mat3(u_model_view) * a_normal;
  v_out.scalar = a_scalar;
  gl_Position = u_projection * view;
}
