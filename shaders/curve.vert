#version 330 core
// Curves: polyline points in the shape's frame with a colour each.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec4 a_color;

uniform mat4 u_model_view;
uniform mat4 u_projection;
uniform float u_depth_bias;  // view-space pull towards the eye, so curves on the surface stay visible

out vec4 v_color;

void main() {
  vec4 view = u_model_view * vec4(a_position, 1.0);
  view.xyz += normalize(-view.xyz) * u_depth_bias;
  v_color = a_color;
  gl_Position = u_projection * view;
}
