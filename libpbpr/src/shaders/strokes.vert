// Stroke candidates. Anchored (default): each vertex is a point of the
// cloud, drawn in its seeded hash order; it becomes a stroke when it lies on
// pass one's visible surface and its hash passes the local density test
// (keep probability = wanted strokes / points in its buffer pixel), so the
// on-screen spacing stays near the requested one however near the camera
// is, and the kept set only grows or shrinks at its margin. PIXELS: each
// vertex is a buffer pixel on a spacing grid (the paper's placement), which
// moves with the screen.
//
// An anchored stroke's colour is its point's own colour lit by pass one's
// key light from the point's own normal, diffuse only (lighting.glsl): it
// does not change as the camera moves. A pixel stroke takes pass one's
// shaded image under it. Strokes that come and go as the view changes (at
// the density test's margin, behind pass one's surface, edge-on, at the
// detail threshold) fade in and out over a band instead of popping: `fade`
// scales their opacity.
#if !defined(PIXELS)
layout(location = PBPR_ATTRIBUTE_POSITION) in vec3 aPosition;
layout(location = PBPR_ATTRIBUTE_NORMAL) in vec3 aNormal;   // the point's own frame (PCA of its
layout(location = PBPR_ATTRIBUTE_E1) in vec3 aE1;       // k nearest neighbours, world space)
layout(location = PBPR_ATTRIBUTE_DENSITY) in float aDensity; // points per unit area around it
layout(location = PBPR_ATTRIBUTE_COLOR) in vec3 aColor;
uniform float uSpacing;                 // stroke spacing, world units (at the cloud's distance)
uniform float uReferenceDepth;          // the eye depth the strokes' sizes are set at
uniform float uMaxGrowth;               // the most a stroke grows as it comes nearer than that
uniform int uHasColor;                  // 0: the points have no colour, uMaterial instead
uniform vec3 uMaterial;
uniform vec4 uLighting;                 // pass one's: ambient, diffuse, specular, shininess
uniform vec4 uLight;                    // toward the light, eye space; w 1: key, 0: headlight
#endif

uniform mat4 uView;
uniform mat4 uProjection;        // the screen's
uniform mat4 uBufferProjection;  // the resolved buffer's (a tile's differs from the screen's)
uniform sampler2D uPosition;  // resolved buffer: eye xyz, own count
uniform sampler2D uNormal;    // normal, surface variation
uniform sampler2D uE1;        // e1, anisotropy
uniform sampler2D uEigen;     // eigenvalues, points in the neighbourhood
uniform sampler2D uColorImage;    // pass one's shaded image (screen; sRGB, read as linear)
uniform sampler2D uSurfaceDepth;  // pass one's depth (screen)
uniform ivec2 uBufferSize;
uniform ivec2 uBufferOrigin;     // PIXELS: this buffer in the whole image's (a tile's; else 0)
uniform ivec2 uFrameBufferSize;  // PIXELS: the whole image's buffer
uniform vec2 uScreenSize;
uniform float uDepthTolerance;
uniform float uWidth;        // as strokes.geom: world width at unit depth (uWidthPerDepth) or absolute
uniform int uWidthPerDepth;
uniform float uAspect;
uniform uint uSeed;
uniform uint uLayer;
uniform float uDetailThreshold;  // < 0: no detail test (the first layer)
uniform int uGridStep;           // PIXELS: candidates every this many buffer pixels

out Stroke {
  vec3 eye;
  vec3 normal;
  vec3 e1;
  vec3 color;  // sRGB-encoded
  float anisotropy;
  float emit;
  float fade;
  float size;  // the share of the layer's width drawn (near the eye, below 1)
  flat uint id;
} s;

uniform float uFadeBand;  // the share of each test's range strokes fade over (0: they pop)

// 0 below lo, 1 above hi, smooth between; a step at hi when the band is empty.
float ramp(float lo, float hi, float x) { return hi > lo ? smoothstep(lo, hi, x) : step(hi, x); }

ivec2 bufferPixelOf(vec4 clip) {
  vec2 ndc = clip.xy / clip.w;
  return clamp(ivec2((ndc * 0.5 + 0.5) * vec2(uBufferSize)), ivec2(0), uBufferSize - 1);
}

// Detail of pass one at buffer pixel p: how much normals and colours change
// across it (0 flat and even .. 1 busy).
float detailAt(ivec2 p) {
  vec3 n = texelFetch(uNormal, p, 0).xyz;
  float bend = 0.0;
  const ivec2 kAround[4] = ivec2[4](ivec2(2, 0), ivec2(-2, 0), ivec2(0, 2), ivec2(0, -2));
  for (int i = 0; i < 4; ++i) {
    ivec2 q = clamp(p + kAround[i], ivec2(0), uBufferSize - 1);
    vec3 m = texelFetch(uNormal, q, 0).xyz;
    bend = max(bend, length(m) > 0.0 ? 1.0 - dot(n, m) : 1.0);
  }
  return clamp(bend * 4.0 + 8.0 * texelFetch(uNormal, p, 0).w, 0.0, 1.0);
}

// The screen pixel of a clip-space position.
ivec2 screenPixelOf(vec4 clip) {
  vec2 screen = (clip.xy / clip.w * 0.5 + 0.5) * uScreenSize;
  return clamp(ivec2(screen), ivec2(0), ivec2(uScreenSize) - 1);
}

// The eye depth at which the ray through the centre of screen pixel q meets
// the plane through `eye` with normal n (both eye space); <= 0 where it
// misses the plane in front of the eye.
float planeDepthAt(ivec2 q, vec3 eye, vec3 n) {
  vec2 ndc = (vec2(q) + 0.5) / uScreenSize * 2.0 - 1.0;
  vec3 ray = vec3((ndc.x + uProjection[2][0]) / uProjection[0][0],
                  (ndc.y + uProjection[2][1]) / uProjection[1][1], -1.0);
  float along = dot(n, ray);
  return abs(along) > 1e-12 ? dot(n, eye) / along : -1.0;
}

// How far the stroke's plane lies behind pass one's surface at the screen
// pixel of `at` (a point of the plane), compared at the pixel's centre, as
// the stroke's fragments are: a point's own depth differs from its pixel
// centre's by the surface's slope, many tolerances on a surface seen at a
// grazing angle. A large value where that pixel has no surface.
float behindAt(vec3 at, vec3 eye, vec3 n) {
  ivec2 q = screenPixelOf(uProjection * vec4(at, 1.0));
  float surface = texelFetch(uSurfaceDepth, q, 0).r;
  float depth = planeDepthAt(q, eye, n);
  return surface > 0.0 && depth > 0.0 ? depth - surface : 1e30;
}

// The stroke's world width and length before the jitter (strokes.geom).
vec2 strokeExtent(vec3 eye, float size) {
  float width = uWidth * size * (uWidthPerDepth != 0 ? -eye.z : 1.0);
  return vec2(width, width * uAspect);
}

// A candidate at `eye` (screen pixel sp, buffer pixel p; normal n and
// principal direction e1 in eye space) is drawn where its centre lies on
// pass one's surface and some of it lies on the visible surface: its
// centre or one of four points halfway to the ends of its axes within the
// depth tolerance. A stroke whose centre a nearer surface hides but whose
// side reaches past that surface's outline paints the visible part
// (strokes.frag hides the rest), so the surface beside an occluder is as
// covered as anywhere; one hidden all over is not drawn. `fade` takes the
// ramp at the tolerance's margin, at the least hidden point, and the
// detail's.
bool onVisibleSurface(vec3 eye, vec3 n, vec3 e1, vec2 extent, ivec2 sp, ivec2 p,
                      inout float fade) {
  if (texelFetch(uSurfaceDepth, sp, 0).r <= 0.0) return false;
  float behind = behindAt(eye, eye, n);
  // The footprint matters only where the centre is not wholly visible (the
  // fade's ramp starts there): elsewhere its least is the same fade of 1.
  if (behind > (1.0 - uFadeBand) * uDepthTolerance) {
    vec3 along = e1 - dot(e1, n) * n;
    along = length(along) > 1e-6 ? normalize(along) : vec3(0.0);
    vec3 across = cross(n, along);
    vec2 reach = 0.25 * extent;  // halfway to the ends of the axes
    behind = min(behind, behindAt(eye + along * reach.y, eye, n));
    behind = min(behind, behindAt(eye - along * reach.y, eye, n));
    behind = min(behind, behindAt(eye + across * reach.x, eye, n));
    behind = min(behind, behindAt(eye - across * reach.x, eye, n));
  }
  if (behind > uDepthTolerance) return false;
  fade *= 1.0 - ramp((1.0 - uFadeBand) * uDepthTolerance, uDepthTolerance, behind);
  if (uDetailThreshold >= 0.0) {
    float band = 0.5 * uFadeBand * max(uDetailThreshold, 0.05);
    float detail = detailAt(p);
    if (detail < uDetailThreshold - band) return false;
    fade *= ramp(uDetailThreshold - band, uDetailThreshold + band, detail);
  }
  return true;
}

// The stroke's colour, sRGB-encoded for the geometry stage, where its
// jitter is perceptual: pass one's colour at the screen pixel sp (PIXELS),
// or the point's own, shaded.
vec3 strokeColour(ivec2 sp, vec3 normal, vec3 toEye) {
#if defined(PIXELS)
  return linearToSrgb(texelFetch(uColorImage, sp, 0).rgb);
#else
  // Pass one's surface.frag multiplies the decoded colour by the decoded
  // shade; encoded, that is the encoded colour times the shade as
  // diffuseShade gives it (exactly so for a pure power law, within a level
  // for sRGB's), without a decode and an encode per candidate.
#if defined(NORMAL_COLOR)  // the world normal's colour, 0.5 + 0.5 n (as pass one)
  vec3 worldNormal = transpose(mat3(uView)) * normal;  // the view is rigid
  vec3 albedo = length(worldNormal) > 0.0 ? 0.5 + 0.5 * normalize(worldNormal)
                                          : uHasColor != 0 ? aColor : uMaterial;
#else
  vec3 albedo = uHasColor != 0 ? aColor : uMaterial;
#endif
  vec3 lit = length(normal) > 0.0 ? normalize(normal) : toEye;
  return clamp(albedo * max(diffuseShade(uLighting, uLight, lit, toEye), 0.0), 0.0, 1.0);
#endif
}

#if !defined(PIXELS)
// The share of its layer's width a stroke at `eye` is drawn with. Near the
// eye a stroke grows at most uMaxGrowth times its width at the reference
// depth: nearer, it is drawn smaller and more strokes are kept (the spacing
// shrinks with the width), down to what the anchors cover.
float nearSize(vec3 eye) {
  float growth = uReferenceDepth / max(-eye.z, 1e-30);
  if (growth <= uMaxGrowth) return 1.0;
  float covered = min(1.0, 1.0 / (uSpacing * sqrt(max(aDensity, 1e-30))));
  return max(uMaxGrowth / growth, covered);
}
#endif

void main() {
  s.emit = 0.0;
  s.eye = vec3(0.0);
  s.normal = vec3(0.0, 0.0, 1.0);
  s.e1 = vec3(1.0, 0.0, 0.0);
  s.color = vec3(0.0);
  s.anisotropy = 1.0;
  s.fade = 1.0;
  s.size = 1.0;
  s.id = 0u;
  float fade = 1.0;
#if defined(PIXELS)
  // The grid and the ids are the whole image's: a tile draws the
  // candidates that fall in its buffer, with the ids (so the jitter and the
  // painting order) they have in the whole image.
  int cols = (uFrameBufferSize.x + uGridStep - 1) / uGridStep;
  ivec2 q = ivec2(gl_VertexID % cols, gl_VertexID / cols) * uGridStep;
  if (q.y >= uFrameBufferSize.y) return;
  ivec2 p = q - uBufferOrigin;
  if (any(lessThan(p, ivec2(0))) || any(greaterThanEqual(p, uBufferSize))) return;
  vec4 pos = texelFetch(uPosition, p, 0);
  if (texelFetch(uEigen, p, 0).w <= 0.0) return;
  vec3 eye = pos.xyz;
  uint id = uint(q.y * uFrameBufferSize.x + q.x);
  vec4 clip = uProjection * vec4(eye, 1.0);
#else
  vec3 eye = (uView * vec4(aPosition, 1.0)).xyz;
  vec4 clip = uProjection * vec4(eye, 1.0);
  if (clip.w <= 0.0 || any(greaterThan(abs(clip.xyz), vec3(clip.w)))) return;
  ivec2 p = bufferPixelOf(uBufferProjection * vec4(eye, 1.0));
  uint id = uint(gl_VertexID);
  if (texelFetch(uEigen, p, 0).w <= 0.0) return;
  // The keep probability that leaves one stroke per spacing^2 of surface,
  // from the point's own density and a spacing set at the cloud's distance:
  // the kept set stays the same as the camera turns around the object, and
  // grows or shrinks at its margin as it moves in or out, where strokes
  // fade (the range widened so that the strokes' mean cover stays one per
  // spacing^2).
  float size = nearSize(eye);
  float spacing = uSpacing * size;
  float keep = 1.0 / (spacing * spacing * max(aDensity, 1e-30)) / (1.0 - 0.5 * uFadeBand);
  float r = unitRandom(strokeHash(id, uSeed, uLayer));
  if (r >= keep) return;
  fade = 1.0 - ramp((1.0 - uFadeBand) * keep, keep, r);
#endif
#if defined(PIXELS)
  vec3 normal = texelFetch(uNormal, p, 0).xyz;
  vec3 e1 = texelFetch(uE1, p, 0).xyz;
  float size = 1.0;
#else
  // The point's own frame: it turns with the object, not with the view.
  vec3 normal = mat3(uView) * aNormal;
  normal = dot(normal, -eye) < 0.0 ? -normal : normal;
  vec3 e1 = mat3(uView) * aE1;
#endif
  // Without a normal, the plane the visibility test takes faces the eye.
  vec3 plane = length(normal) > 0.0 ? normalize(normal) : normalize(-eye);
  ivec2 sp = screenPixelOf(clip);
  if (!onVisibleSurface(eye, plane, e1, strokeExtent(eye, size), sp, p, fade)) return;

  s.eye = eye;
  s.normal = normal;
  s.e1 = e1;
  vec3 toEye = normalize(-eye);
  // Edge-on strokes fade as they turn away.
  float facing = length(s.normal) > 0.0 ? abs(dot(normalize(s.normal), toEye)) : 1.0;
  fade *= ramp(0.0, 0.25 * uFadeBand, facing);  // opaque from |n.v| = 0.15 at the default
  if (fade <= 0.0) return;
  vec4 eig = texelFetch(uEigen, p, 0);
  s.anisotropy = eig.y > 0.0 ? sqrt(eig.z / eig.y) : 1.0;
  s.color = strokeColour(sp, s.normal, toEye);
  s.fade = fade;
#if !defined(PIXELS)
  s.size = size;
#endif
  s.id = id;
  s.emit = 1.0;
}
