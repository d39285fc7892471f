// Supersampling's reduction: each output pixel from the FACTOR x FACTOR
// samples of the target that was drawn FACTOR times larger (a program per
// factor: the loops unroll, and every sample is read without a branch).
//   colour      the box (area) filter in linear light: the sRGB texture
//               decodes on fetch, the sRGB output target encodes on write
//   depth, count  the nearest sample's: one sample, not an average, which
//               across a silhouette would be a depth no surface has
//   normal, e1  the average of the samples on the surface, renormalised
//               (background samples hold 0; e1 is a direction, +e1 and -e1
//               alike: signs aligned to the first sample on the surface)
// COLOR_ONLY: the colour alone (the painted canvas).
uniform sampler2D uColor;
layout(location = PBPR_SCREEN_COLOR) out vec4 outColor;
#if !defined(COLOR_ONLY)
uniform sampler2D uNormal;
uniform sampler2D uDepth;
uniform sampler2D uE1;
uniform sampler2D uCount;
layout(location = PBPR_SCREEN_NORMAL) out vec4 outNormal;
layout(location = PBPR_SCREEN_DEPTH) out vec4 outDepth;
layout(location = PBPR_SCREEN_E1) out vec4 outE1;
layout(location = PBPR_SCREEN_COUNT) out vec4 outCount;
#endif

void main() {
  ivec2 base = ivec2(gl_FragCoord.xy) * FACTOR;
  vec4 colour = vec4(0.0);
#if !defined(COLOR_ONLY)
  vec3 normal = vec3(0.0);
  vec3 e1 = vec3(0.0);
  vec3 e1Reference = vec3(0.0);
  float nearest = 0.0;
  float count = 0.0;
#endif
  for (int y = 0; y < FACTOR; ++y) {
    for (int x = 0; x < FACTOR; ++x) {
      ivec2 p = base + ivec2(x, y);
      colour += texelFetch(uColor, p, 0);
#if !defined(COLOR_ONLY)
      float depth = texelFetch(uDepth, p, 0).r;  // 0: background
      normal += texelFetch(uNormal, p, 0).xyz;
      vec3 e = texelFetch(uE1, p, 0).xyz;
      e1Reference = dot(e1Reference, e1Reference) > 0.0 ? e1Reference : e;
      e1 += dot(e, e1Reference) < 0.0 ? -e : e;
      bool nearer = depth > 0.0 && (nearest <= 0.0 || depth < nearest);
      float c = texelFetch(uCount, p, 0).r;
      nearest = nearer ? depth : nearest;
      count = nearer ? c : count;
#endif
    }
  }
  outColor = colour / float(FACTOR * FACTOR);
#if !defined(COLOR_ONLY)
  float onSurface = nearest > 0.0 ? 1.0 : 0.0;
  outNormal = dot(normal, normal) > 0.0 ? vec4(normalize(normal), 1.0) : vec4(0.0);
  outDepth = vec4(nearest, 0.0, 0.0, onSurface);
  outE1 = vec4(dot(e1, e1) > 0.0 ? normalize(e1) : vec3(0.0), onSurface);
  outCount = vec4(count, 0.0, 0.0, onSurface);
#endif
}
