#version 330 core
// Surface colour: base colour or a scalar through a colormap, isolines, wireframe, two-sided light.
#include "colormap.glsl"
#include "isoline.glsl"
#include "lighting.glsl"

uniform bool u_use_scalar;
uniform bool u_scalar_colors;  // false: the scalar only carries isolines
uniform vec2 u_range;  // scalar at the colormap's ends
uniform vec3 u_base_color;
uniform float u_opacity;  // < 1: the shape drawn see-through over what is behind it
uniform vec3 u_iso_color;
uniform bool u_flat;
uniform bool u_wireframe;
uniform float u_wire_width;  // pixels
uniform vec3 u_wire_color;

in FragmentData {
  vec3 view_pos;
  vec3 view_normal;
  float scalar;
  vec3 barycentric;
  noperspective vec3 edge_pixels;
  flat vec3 face_normal;
  flat float wire_strength;
} f_in;

layout(location = 0) out vec4 o_color;

void main() {
  vec3 base = u_base_color;
  // Unreached vertices carry +inf (or NaN); they keep the base colour.
  bool finite = !isinf(f_in.scalar) && !isnan(f_in.scalar);
  if (u_use_scalar && u_scalar_colors && finite) {
    float span = u_range.y - u_range.x;
    base = colormap(span != 0.0 ? (f_in.scalar - u_range.x) / span : 0.0);
  }
  vec3 color = shade(base, u_flat ? f_in.face_normal : f_in.view_normal, f_in.view_pos);
  if (u_use_scalar && finite && u_iso_mode != 0) {
    color = mix(color, u_iso_color, isoline_coverage(f_in.scalar));
  }
  if (u_wireframe) {
    float d = min(f_in.edge_pixels.x, min(f_in.edge_pixels.y, f_in.edge_pixels.z));
    float half_width = 0.5 * u_wire_width;
    color = mix(color, u_wire_color,
                f_in.wire_strength * (1.0 - smoothstep(half_width - 0.5, half_width + 0.5, d)));
  }
  o_color = vec4(color, u_opacity);
}
