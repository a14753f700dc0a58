// Shared colour ramp (included into points.vert by the embedder): blue -> cyan -> green ->
// yellow -> red over t in [0, 1]. Five linear stops, so tests can predict the exact colour.
vec3 mapstationRamp(float t) {
  t = clamp(t, 0.0, 1.0);
  const vec3 c0 = vec3(0.0, 0.0, 1.0);
  const vec3 c1 = vec3(0.0, 1.0, 1.0);
  const vec3 c2 = vec3(0.0, 1.0, 0.0);
  const vec3 c3 = vec3(1.0, 1.0, 0.0);
  const vec3 c4 = vec3(1.0, 0.0, 0.0);
  float s = t * 4.0;
  if (s < 1.0) return mix(c0, c1, s);
  if (s < 2.0) return mix(c1, c2, s - 1.0);
  if (s < 3.0) return mix(c2, c3, s - 2.0);
  return mix(c3, c4, s - 3.0);
}
