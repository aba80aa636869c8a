#version 330 core
// Picking pass: the face id (exact for any 32-bit index) and the barycentric coordinates of the
// surface point under the pixel; the second target's alpha marks covered pixels.
in FragmentData {
  vec3 view_pos;
  vec3 view_normal;
  float scalar;
  vec3 barycentric;
  noperspective vec3 edge_pixels;
  flat vec3 face_normal;
  flat float wire_strength;
} f_in;

layout(location = 0) out uint o_face;
layout(location = 1) out vec4 o_barycentric;

void main() {
  o_face = uint(gl_PrimitiveID);
  o_barycentric = vec4(f_in.barycentric, 1.0);
}
