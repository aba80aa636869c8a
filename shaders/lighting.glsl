// Two-sided headlight shading: the light sits at the eye, back faces are lit like front faces.
vec3 shade(vec3 base, vec3 normal, vec3 view_pos) {
  vec3 n = normalize(normal);
  vec3 v = normalize(-view_pos);
  if (dot(n, v) < 0.0) n = -n;
  float diffuse = max(dot(n, v), 0.0);
  float specular = pow(max(dot(reflect(-v, n), v), 0.0), 48.0);
  return base * (0.25 + 0.75 * diffuse) + vec3(0.12 * specular);
}
