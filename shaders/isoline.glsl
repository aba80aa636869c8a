// Anti-aliased isolines of a scalar in the fragment shader. Lines sit at multiples of
// u_iso_period (mode 1) or at the explicit u_iso_levels (mode 2); their width is in pixels.
const int kMaxIsoLevels = 128;
uniform int u_iso_mode;  // 0 none, 1 period, 2 levels
uniform float u_iso_period;
uniform float u_iso_levels[kMaxIsoLevels];
uniform int u_iso_count;
uniform float u_iso_width;  // pixels

// Coverage in [0, 1] of the isoline nearest to the scalar s at this fragment.
float isoline_coverage(float s) {
  float ds = max(fwidth(s), 1e-20);
  float pixels = 1e30;
  if (u_iso_mode == 1 && u_iso_period > 0.0) {
    float f = s / u_iso_period;
    pixels = abs(f - round(f)) * u_iso_period / ds;
  } else if (u_iso_mode == 2) {
    for (int i = 0; i < u_iso_count; ++i) pixels = min(pixels, abs(s - u_iso_levels[i]) / ds);
  }
  float half_width = 0.5 * u_iso_width;
  return 1.0 - smoothstep(half_width - 0.5, half_width + 0.5, pixels);
}
