// Shared by the stroke stages: hashing (the same function as the C++ side's
// anchor order, painterly/strokes.cpp) and the outputs of the vertex stage.

// lowbias32 (Chris Wellons): a well-mixed 32-bit integer hash.
uint hash32(uint x) {
  x ^= x >> 16u;
  x *= 0x7feb352du;
  x ^= x >> 15u;
  x *= 0x846ca68bu;
  x ^= x >> 16u;
  return x;
}
uint strokeHash(uint id, uint seed, uint layer) { return hash32(id ^ hash32(seed * 0x9e3779b9u + layer * 0x85ebca6bu)); }
float unitRandom(uint h) { return float(h >> 8u) / 16777216.0; }  // [0, 1)

vec3 rgbToHsv(vec3 c) {
  vec4 k = vec4(0.0, -1.0 / 3.0, 2.0 / 3.0, -1.0);
  vec4 p = mix(vec4(c.bg, k.wz), vec4(c.gb, k.xy), step(c.b, c.g));
  vec4 q = mix(vec4(p.xyw, c.r), vec4(c.r, p.yzx), step(p.x, c.r));
  float d = q.x - min(q.w, q.y);
  return vec3(abs(q.z + (q.w - q.y) / (6.0 * d + 1e-10)), d / (q.x + 1e-10), q.x);
}
vec3 hsvToRgb(vec3 c) {
  vec3 p = abs(fract(c.xxx + vec3(0.0, 2.0 / 3.0, 1.0 / 3.0)) * 6.0 - 3.0);
  return c.z * mix(vec3(1.0), clamp(p - 1.0, 0.0, 1.0), c.y);
}
