// Expands a stroke into a textured billboard in 3D: centred on the
// surface, in the tangent plane spanned by e1 (the stroke's length) and
// n x e1 (its width), with the seeded jitter of its id: size, angle in the
// plane, colour in HSV; then, when a palette is set, the colour pulled
// toward it (palette.glsl).
layout(points) in;
layout(triangle_strip, max_vertices = 4) out;

in Stroke {
  vec3 eye;
  vec3 normal;
  vec3 e1;
  vec3 color;  // sRGB-encoded
  float anisotropy;
  float emit;
  float fade;
  float size;  // the share of the layer's width drawn
  flat uint id;
} s[];

uniform mat4 uProjection;
uniform float uWidth;           // world width at unit depth (uWidthPerDepth) or absolute
uniform int uWidthPerDepth;     // 1: uWidth x depth (sizes given in pixels)
uniform float uAspect;
uniform int uAnisotropic;
uniform float uSizeJitter;
uniform float uAngleJitter;     // radians
uniform vec3 uHsvJitter;
uniform uint uSeed;
uniform uint uLayer;
uniform vec4 uBrushRect;        // the painted part of the brush: uv min, max
uniform float uDepthTolerance;

out vec2 vBrushUv;
out vec4 vColor;
out float vDepth;
out float vTolerance;  // how far behind pass one's surface a fragment may lie

void main() {
  if (s[0].emit < 0.5) return;
  uint id = s[0].id;
  float r0 = unitRandom(strokeHash(id, uSeed + 1u, uLayer));
  float r1 = unitRandom(strokeHash(id, uSeed + 2u, uLayer));
  float r2 = unitRandom(strokeHash(id, uSeed + 3u, uLayer));
  float r3 = unitRandom(strokeHash(id, uSeed + 4u, uLayer));
  float r4 = unitRandom(strokeHash(id, uSeed + 5u, uLayer));

  vec3 centre = s[0].eye;
  vec3 n = normalize(s[0].normal);
  vec3 e1 = s[0].e1 - dot(s[0].e1, n) * n;
  e1 = length(e1) > 1e-6 ? normalize(e1) : normalize(cross(n, abs(n.y) < 0.9 ? vec3(0, 1, 0) : vec3(1, 0, 0)));
  vec3 e2 = cross(n, e1);
  float angle = (r1 * 2.0 - 1.0) * uAngleJitter;
  vec3 along = cos(angle) * e1 + sin(angle) * e2;
  vec3 across = cross(n, along);

  float width = uWidth * s[0].size * (uWidthPerDepth != 0 ? -centre.z : 1.0) * (1.0 + uSizeJitter * (r0 * 2.0 - 1.0));
  float length = width * uAspect * (uAnisotropic != 0 ? clamp(s[0].anisotropy, 1.0, 3.0) : 1.0);

  // The jitter is perceptual: on the sRGB-encoded colour, then decoded
  // for the blending (in linear light).
  vec3 hsv = rgbToHsv(s[0].color);
  hsv.x = fract(hsv.x + uHsvJitter.x * (r2 * 2.0 - 1.0) + 1.0);
  hsv.y = clamp(hsv.y * (1.0 + uHsvJitter.y * (r3 * 2.0 - 1.0)), 0.0, 1.0);
  hsv.z = clamp(hsv.z * (1.0 + uHsvJitter.z * (r4 * 2.0 - 1.0)), 0.0, 1.0);
  vec4 colour = vec4(srgbToLinear(hsvToRgb(hsv)), s[0].fade);
  if (uPaletteSize > 0) colour.rgb = towardPalette(colour.rgb);

  const vec2 kCorners[4] = vec2[4](vec2(-1.0, -1.0), vec2(1.0, -1.0), vec2(-1.0, 1.0), vec2(1.0, 1.0));
  for (int i = 0; i < 4; ++i) {
    vec3 eye = centre + along * (0.5 * length * kCorners[i].x) + across * (0.5 * width * kCorners[i].y);
    gl_Position = uProjection * vec4(eye, 1.0);
    vBrushUv = mix(uBrushRect.xy, uBrushRect.zw, kCorners[i] * 0.5 + 0.5);
    // A flat stroke on a curved surface dips below it toward its ends: let
    // it, by up to half its length, so strokes stay whole; surfaces nearer
    // than that (an ear in front of a head) still hide it.
    vTolerance = uDepthTolerance + 0.5 * length;
    vColor = colour;
    vDepth = -eye.z;
    EmitVertex();
  }
  EndPrimitive();
}
