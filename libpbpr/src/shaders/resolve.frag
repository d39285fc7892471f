// PCA resolve: one fragment per buffer pixel. Sums the moments of the k x k
// neighbourhood that lie within gamma in depth (each shifted from its own
// reference point to this pixel's), forms the covariance and solves the 3x3
// symmetric eigenproblem (cyclic Jacobi, fixed sweeps: deterministic).
#if defined(STORAGE_MOMENTS)
// The compute path's storage, read in place (no copy into textures).
layout(std430, binding = PBPR_STORAGE_DEPTHS) readonly buffer Depths { uint depths[]; };
layout(std430, binding = PBPR_STORAGE_MAX_COUNT) readonly buffer MaxCount { uint maxCount; };
layout(std430, binding = PBPR_STORAGE_MOMENTS) readonly buffer Moments { int moments[]; };
uniform vec2 uFootprintPerDepth;
uniform vec2 uFrameBufferSize;  // the whole image's buffer (a tile's is part of it)
uniform int uHasColor;
uniform vec3 uMaterial;
#else
uniform sampler2D uVisible;
uniform sampler2D uM0;
uniform sampler2D uM1;
uniform sampler2D uM2;
uniform sampler2D uM3;
#endif
uniform float uGamma;
uniform vec2 uBufferSize;
uniform vec4 uPixelRay;  // eyeOnPixelRay (common.glsl)
uniform int uRadius;      // (k - 1) / 2 of a fixed k; 0 with a target below
#if defined(ADAPTIVE)
// A program of its own, so that the fixed k's stays small and fast.
uniform float uTargetPoints;  // grow the neighbourhood per pixel to this many points
uniform int uMaxRadius;       // the largest ring the growth may reach
#endif
// The normals: the PCA's; with AVERAGE_NORMALS IBPR's estimate
// (differences of neighbouring centroids); with FILE_NORMALS the file's,
// averaged (moments.vert). Compile-time: a uniform branch costs a software
// rasterizer both of its sides.

const float kMinSupport = 3.0;  // points a cluster needs to be a surface

layout(location = PBPR_RESOLVED_POSITION) out vec4 outPosition;  // eye xyz, own cluster count
layout(location = PBPR_RESOLVED_NORMAL) out vec4 outNormal;    // unit normal toward the eye, surface variation
layout(location = PBPR_RESOLVED_E1) out vec4 outE1;        // principal direction, anisotropy
layout(location = PBPR_RESOLVED_COLOR) out vec4 outColor;     // mean colour, valid (1) or empty (0)
layout(location = PBPR_RESOLVED_EIGEN) out vec4 outEigen;     // eigenvalues ascending, points in the neighbourhood

float visibleAt(ivec2 p) {
  if (any(lessThan(p, ivec2(0))) || any(greaterThanEqual(p, ivec2(uBufferSize)))) return 0.0;
#if defined(STORAGE_MOMENTS)
  uint bits = depths[p.y * int(uBufferSize.x) + p.x];
  return bits == 0xffffffffu ? 0.0 : uintBitsToFloat(bits);
#else
  return texelFetch(uVisible, p, 0).r;
#endif
}

// The moments of pixel p (visible depth `visible`) in the raster path's
// layout: m0 (sum q, count), m1 (qx qx, qy qy, qz qz, qx qy),
// m2 (qx qz, qy qz, colour r, g), m3 (colour b, the file's normals' sum).
void momentsAt(ivec2 p, float visible, out vec4 m0, out vec4 m1, out vec4 m2, out vec4 m3) {
#if defined(STORAGE_MOMENTS)
  int base = (p.y * int(uBufferSize.x) + p.x) * PBPR_MOMENTS_PER_PIXEL;
  float n = float(moments[base]);
  float bound = momentBound(visible, uGamma, uFootprintPerDepth, uFrameBufferSize);
  float s1 = bound / exp2(float(fixedPointBits(2u * maxCount)));
  float s2 = bound * s1;
  float sc = 1.0 / exp2(float(min(fixedPointBits(2u * maxCount), 12)));  // as moments.comp
  vec3 colour = uHasColor != 0 ? vec3(moments[base + 10], moments[base + 11], moments[base + 12]) * sc : uMaterial * n;
  m0 = vec4(vec3(moments[base + 1], moments[base + 2], moments[base + 3]) * s1, n);
  m1 = vec4(vec4(moments[base + 4], moments[base + 5], moments[base + 6], moments[base + 7]) * s2);
  m2 = vec4(float(moments[base + 8]) * s2, float(moments[base + 9]) * s2, colour.r, colour.g);
#if defined(FILE_NORMALS)
  vec3 normalSum = vec3(moments[base + 13], moments[base + 14], moments[base + 15]) * (s1 / bound);
  m3 = vec4(colour.b, normalSum);
#else
  m3 = vec4(colour.b, 0.0, 0.0, 0.0);
#endif
#else
  m0 = texelFetch(uM0, p, 0);
  m1 = texelFetch(uM1, p, 0);
  m2 = texelFetch(uM2, p, 0);
  m3 = texelFetch(uM3, p, 0);
#endif
}

float countAt(ivec2 p) {
#if defined(STORAGE_MOMENTS)
  return float(moments[(p.y * int(uBufferSize.x) + p.x) * PBPR_MOMENTS_PER_PIXEL]);
#else
  return texelFetch(uM0, p, 0).w;
#endif
}

// One Jacobi rotation in the plane (p, q) that zeroes a[q][p]; a stays
// symmetric, so only rows and columns p and q change (Numerical Recipes'
// update, far cheaper than two matrix products).
void jacobiRotate(inout mat3 a, inout mat3 v, int p, int q) {
  float apq = a[q][p];
  if (abs(apq) <= 1e-20 * (abs(a[p][p]) + abs(a[q][q])) + 1e-30) return;
  float theta = (a[q][q] - a[p][p]) / (2.0 * apq);
  float t = (theta >= 0.0 ? 1.0 : -1.0) / (abs(theta) + sqrt(theta * theta + 1.0));
  float c = inversesqrt(t * t + 1.0);
  float s = t * c;
  int r = 3 - p - q;  // the third index
  float arp = a[p][r];
  float arq = a[q][r];
  a[p][p] -= t * apq;
  a[q][q] += t * apq;
  a[q][p] = 0.0;
  a[p][q] = 0.0;
  a[p][r] = c * arp - s * arq;
  a[r][p] = a[p][r];
  a[q][r] = s * arp + c * arq;
  a[r][q] = a[q][r];
  for (int k = 0; k < 3; ++k) {
    float vkp = v[p][k];
    float vkq = v[q][k];
    v[p][k] = c * vkp - s * vkq;
    v[q][k] = s * vkp + c * vkq;
  }
}

// Eigenvalues (ascending) and eigenvectors (columns) of a symmetric 3x3
// matrix: cyclic Jacobi, a fixed number of sweeps (deterministic; 3x3
// converges quadratically, five sweeps reach float precision).
void eigenSymmetric(mat3 a, out vec3 values, out mat3 vectors) {
  vectors = mat3(1.0);
  for (int sweep = 0; sweep < 5; ++sweep) {
    jacobiRotate(a, vectors, 0, 1);
    jacobiRotate(a, vectors, 0, 2);
    jacobiRotate(a, vectors, 1, 2);
  }
  values = vec3(a[0][0], a[1][1], a[2][2]);
  // Ascending order, vectors along.
  for (int i = 0; i < 2; ++i) {
    for (int k = 0; k < 2 - i; ++k) {
      if (values[k] > values[k + 1]) {
        float tv = values[k];
        values[k] = values[k + 1];
        values[k + 1] = tv;
        vec3 tc = vectors[k];
        vectors[k] = vectors[k + 1];
        vectors[k + 1] = tc;
      }
    }
  }
}

vec3 anyPerpendicular(vec3 n) {
  vec3 a = abs(n.y) < 0.9 ? vec3(0.0, 1.0, 0.0) : vec3(1.0, 0.0, 0.0);
  return normalize(cross(a, n));
}

// The pixel's own cluster centroid (eye space); false when it has no points.
bool centroidAt(ivec2 p, float referenceDepth, out vec3 result) {
  float d = visibleAt(p);
  if (d <= 0.0 || abs(d - referenceDepth) > uGamma) return false;
  vec4 m0, m1, m2, m3;
  momentsAt(p, d, m0, m1, m2, m3);
  if (m0.w <= 0.0) return false;
  result = eyeOnPixelRay(vec2(p) + 0.5, d, uBufferSize, uPixelRay) + m0.xyz / m0.w;
  return true;
}

// Sums the moments of the (2 radius + 1)^2 neighbourhood within gamma of
// `depth`, shifted to the reference point `refc` (a fixed k).
float gather(ivec2 c, float depth, vec3 refc, int radius, out vec3 s1, out mat3 s2, out vec3 colour,
             out vec3 normal) {
  float n = 0.0;
  s1 = vec3(0.0);
  s2 = mat3(0.0);
  colour = vec3(0.0);
  normal = vec3(0.0);
  for (int dy = -radius; dy <= radius; ++dy) {
    for (int dx = -radius; dx <= radius; ++dx) {
      ivec2 p = c + ivec2(dx, dy);
      float d = visibleAt(p);
      if (d <= 0.0 || abs(d - depth) > uGamma) continue;
      if (countAt(p) <= 0.0) continue;
      vec4 m0, m1, m2, m3;
      momentsAt(p, d, m0, m1, m2, m3);
      vec3 delta = eyeOnPixelRay(vec2(p) + 0.5, d, uBufferSize, uPixelRay) - refc;
      vec3 S1 = m0.xyz;
      mat3 S2 = mat3(m1.x, m1.w, m2.x, m1.w, m1.y, m2.y, m2.x, m2.y, m1.z);
      s1 += S1 + m0.w * delta;
      s2 += S2 + outerProduct(S1, delta) + outerProduct(delta, S1) + m0.w * outerProduct(delta, delta);
      n += m0.w;
      colour += vec3(m2.z, m2.w, m3.x);
#if defined(FILE_NORMALS)
      normal += m3.yzw;
#endif
    }
  }
  return n;
}

#if defined(ADAPTIVE)
// Adds the moments of ring r around c (the pixels at Chebyshev distance r;
// r = 0 is c itself) that lie within gamma of `depth`, shifted to the
// reference point `refc` and weighted by w. Returns the ring's points.
// With a plane (a unit normal and a point on it; plane.w > 0), a pixel
// joins when its visible point lies within gamma of that plane instead of
// within gamma in depth: a ring far from c on a slanted surface keeps all
// of that surface, not a strip at c's depth, and no other surface.
float addRing(ivec2 c, int r, float w, float depth, vec3 refc, vec4 plane, vec3 onPlane,
              inout float n, inout vec3 s1, inout mat3 s2, inout vec3 colour, inout vec3 normal) {
  float ringPoints = 0.0;
  for (int dy = -r; dy <= r; ++dy) {
    for (int dx = -r; dx <= r; ++dx) {
      if (max(abs(dx), abs(dy)) != r) continue;
      ivec2 p = c + ivec2(dx, dy);
      float d = visibleAt(p);
      if (d <= 0.0) continue;
      vec3 q = eyeOnPixelRay(vec2(p) + 0.5, d, uBufferSize, uPixelRay);
      if (plane.w > 0.0 ? abs(dot(q - onPlane, plane.xyz)) > uGamma : abs(d - depth) > uGamma)
        continue;
      if (countAt(p) <= 0.0) continue;
      vec4 m0, m1, m2, m3;
      momentsAt(p, d, m0, m1, m2, m3);
      vec3 delta = q - refc;
      vec3 S1 = m0.xyz;
      mat3 S2 = mat3(m1.x, m1.w, m2.x, m1.w, m1.y, m2.y, m2.x, m2.y, m1.z);
      s1 += w * (S1 + m0.w * delta);
      s2 += w * (S2 + outerProduct(S1, delta) + outerProduct(delta, S1) + m0.w * outerProduct(delta, delta));
      n += w * m0.w;
      colour += w * vec3(m2.z, m2.w, m3.x);
#if defined(FILE_NORMALS)
      normal += w * m3.yzw;
#endif
      ringPoints += m0.w;
    }
  }
  return ringPoints;
}

// The neighbourhood the data asks for: the 3 x 3 block, then further rings
// around c until the fit holds uTargetPoints points (or ring uMaxRadius),
// the last ring weighted by the share of it that is needed, so the support
// grows smoothly. Where the
// points are dense (a scanner's lines) one ring suffices and detail stays
// sharp; where they are sparse (random samples) the fit reaches further.
// Depth within gamma keeps it on one surface either way.
float gatherAdaptive(ivec2 c, float depth, vec3 refc, out vec3 s1, out mat3 s2, out vec3 colour,
                     out vec3 normal) {
  // At least the 3 x 3 block: one pixel's points can lie on one scan line,
  // which fixes no plane.
  float n = gather(c, depth, refc, 1, s1, s2, colour, normal);
  if (n >= uTargetPoints || n < 3.0) return n;
  // The block's plane decides which pixels further out belong to it.
  vec3 mean = s1 / n;
  mat3 cov = s2 / n - outerProduct(mean, mean);
  float trace = cov[0][0] + cov[1][1] + cov[2][2];
  if (!(trace > 0.0) || isinf(trace)) return n;
  vec3 values;
  mat3 vectors;
  eigenSymmetric(cov / trace, values, vectors);
  if (!(values.y > 1e-5 * values.z)) return n;  // a line: no plane to grow along
  // A block much longer than wide (anisotropic scan lines) fixes its plane
  // poorly: then rings join by depth, as a fixed k does.
  vec4 plane = vec4(normalize(vectors[0]), values.y > 0.1 * values.z ? 1.0 : 0.0);
  vec3 onPlane = refc + mean;
  for (int r = 2; r <= uMaxRadius && n < uTargetPoints; ++r) {
    // The ring's points at weight 1 first, to learn how many it has.
    float n1 = 0.0;
    vec3 r1 = vec3(0.0);
    mat3 r2 = mat3(0.0);
    vec3 rc = vec3(0.0);
    vec3 rn = vec3(0.0);
    float ring = addRing(c, r, 1.0, depth, refc, plane, onPlane, n1, r1, r2, rc, rn);
    if (ring <= 0.0) continue;
    float w = clamp((uTargetPoints - n) / ring, 0.0, 1.0);
    n += w * n1;
    s1 += w * r1;
    s2 += w * r2;
    colour += w * rc;
#if defined(FILE_NORMALS)
    normal += w * rn;
#endif
  }
  return n;
}

#endif

// The neighbourhood of a pixel: the adaptive one, or a fixed k of at least
// 2 minRadius + 1.
float gatherAround(ivec2 c, float depth, vec3 refc, int minRadius, out vec3 s1, out mat3 s2,
                   out vec3 colour, out vec3 normal) {
#if defined(ADAPTIVE)
  return gatherAdaptive(c, depth, refc, s1, s2, colour, normal);
#else
  return gather(c, depth, refc, max(uRadius, minRadius), s1, s2, colour, normal);
#endif
}

void writeEmpty() {
  outPosition = vec4(0.0);
  outNormal = vec4(0.0);
  outE1 = vec4(0.0);
  outColor = vec4(0.0);
  outEigen = vec4(0.0);
}

// The nearest visible depth beyond `beyond` among the 8 neighbours, when
// at least 5 of them have points (0 otherwise): a hole inside a surface,
// not its silhouette.
float surroundingDepth(ivec2 c, float beyond) {
  int valid = 0;
  float nearest = 1e30;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      if (dx == 0 && dy == 0) continue;
      float d = visibleAt(c + ivec2(dx, dy));
      if (d > 0.0) {
        ++valid;
        if (d > beyond) nearest = min(nearest, d);
      }
    }
  }
  return valid >= 5 && nearest < 1e30 ? nearest : 0.0;
}

// The depths of a nearer surface that pixel c (visible depth dc) is seen
// through: x the farthest, y the nearest of the points it is enclosed by,
// 0 where there is none. A random sampling leaves buffer pixels without a
// point of the front surface (about e^-m of them at a mean of m points a
// pixel: up to 40% where a surface faces the eye at s near 1, in runs of
// a few pixels), and there the depth test lets the surface behind win. Such
// a pixel is enclosed by the nearer surface (a point nearer than
// dc - gamma) on every side: each of the 8 rays from c along the axes and
// the diagonals meets it within kGapReach pixels. Where the far surface
// shows past a silhouette, or through a slit or an opening more than
// kGapReach pixels long in any of those directions, some ray meets none,
// and the pixel stays.
const int kGapReach = 4;
vec2 depthSeenThrough(ivec2 c, float dc) {
  const ivec2 kRays[8] = ivec2[8](ivec2(1, 0), ivec2(-1, 0), ivec2(0, 1), ivec2(0, -1), ivec2(1, 1),
                                  ivec2(-1, -1), ivec2(1, -1), ivec2(-1, 1));
  vec2 range = vec2(0.0, 1e30);
  for (int r = 0; r < 8; ++r) {
    float met = 0.0;
    for (int step = 1; step <= kGapReach && met == 0.0; ++step) {
      float d = visibleAt(c + step * kRays[r]);
      if (d > 0.0 && d < dc - uGamma) met = d;
    }
    if (met == 0.0) return vec2(0.0);
    range = vec2(max(range.x, met), min(range.y, met));
  }
  return range;
}

// The PCA of the neighbourhood's covariance (its trace `trace`): the
// eigenvalues, and where the points spread in two directions (a surface)
// the normal (least spread) and e1 (most spread).
void pcaFrame(mat3 cov, float trace, inout vec3 values, inout vec3 normal, inout vec3 e1) {
  if (trace > 0.0 && !isnan(trace) && !isinf(trace)) {
    mat3 vectors;
    eigenSymmetric(cov / trace, values, vectors);  // scale-free: trace 1
    values = max(values, vec3(0.0));
    if (values.y > 1e-5 * values.z) {  // a spread in two directions: a surface
      normal = normalize(vectors[0]);
      e1 = normalize(vectors[2]);
    }
    values *= trace;
  }
}

#if defined(AVERAGE_NORMALS)
// IBPR's estimate: central differences of neighbouring centroids.
void averageNormal(ivec2 c, float dc, vec3 position, vec3 toEye, inout vec3 normal,
                   inout vec3 e1) {
  vec3 l, r, u, d;
  bool hasL = centroidAt(c + ivec2(-1, 0), dc, l);
  bool hasR = centroidAt(c + ivec2(1, 0), dc, r);
  bool hasD = centroidAt(c + ivec2(0, -1), dc, d);
  bool hasU = centroidAt(c + ivec2(0, 1), dc, u);
  vec3 dx = (hasR ? r : position) - (hasL ? l : position);
  vec3 dy = (hasU ? u : position) - (hasD ? d : position);
  vec3 cr = cross(dx, dy);
  // In a tiny cloud (1e-9 across) the product's squared length falls out of
  // float's normal range: the same direction from the unit differences.
  if (dot(cr, cr) < 1e-30 && dot(dx, dx) > 0.0 && dot(dy, dy) > 0.0)
    cr = cross(normalize(dx), normalize(dy));
  if ((hasL || hasR) && (hasU || hasD) && length(cr) > 0.0) {
    normal = normalize(cr);
    e1 = normalize(dx);
  } else {
    normal = toEye;
  }
}
#endif

#if defined(FILE_NORMALS)
// The file's normals averaged over the neighbourhood the PCA fitted (their
// sum `fileNormal`, 0 without any); e1 stays the PCA's, made perpendicular
// to them.
void useFileNormal(vec3 fileNormal, inout vec3 normal, inout vec3 e1) {
  if (dot(fileNormal, fileNormal) > 0.0) {
    normal = normalize(fileNormal);
    vec3 t = e1 - dot(e1, normal) * normal;
    e1 = dot(t, t) > 1e-12 ? normalize(t) : anyPerpendicular(normal);
  }
}
#endif

// Where a filled hole sits. It has no points of its own: the
// neighbourhood's mean `position` leans toward the side that has them (5 of
// 8 neighbours, or one surface's rows at a step), and a vertex or splat
// there leaves the pixel's own square bare (a pin-hole). It sits where its
// own ray (`ray`, at depth 1) meets the fitted plane instead, within gamma
// of the mean's depth (at the mean's depth where the ray grazes the plane).
vec3 onOwnRay(vec3 ray, vec3 position, vec3 normal) {
  float depthOfMean = -position.z;
  float facing = dot(normal, ray);
  float t = abs(facing) > 0.25 * length(ray) ? dot(normal, position) / facing : depthOfMean;
  return ray * clamp(t, depthOfMean - uGamma, depthOfMean + uGamma);
}

void main() {
  ivec2 c = ivec2(gl_FragCoord.xy);
  float dc = visibleAt(c);
  bool own = dc > 0.0;
  vec3 refc = eyeOnPixelRay(vec2(c) + 0.5, dc, uBufferSize, uPixelRay);
  vec3 s1;
  mat3 s2;
  vec3 colour;
  vec3 fileNormal;  // the sum of the file's normals (FILE_NORMALS), else 0
  // A pixel seen through a gap in a nearer surface is a hole of that one.
  vec2 through = own ? depthSeenThrough(c, dc) : vec2(0.0);
  if (through.x > 0.0) own = false;
  float n = own ? gatherAround(c, dc, refc, 0, s1, s2, colour, fileNormal) : 0.0;
  // Fewer than 3 points around the visible one: a stray point (a scanner
  // outlier in front of the surface, or noise in empty space), not a
  // surface. Treat the pixel as a hole, which the neighbourhood may fill.
  // The nearest neighbour's depth may itself be a stray point, which
  // gathers no support: then the next depth beyond it (up to three
  // surfaces), so that one outlier in front does not empty the pixels
  // around it (a pin-hole). A hole seen through is filled from the nearer
  // surface (at the nearest of its enclosing points' depths, then at the
  // farthest) or left empty, never from the surface behind it.
  if (n < kMinSupport) {
    own = false;
    float beyond = 0.0;
    for (int attempt = 0; attempt < 3 && n < kMinSupport; ++attempt) {
      if (through.x > 0.0) {
        dc = attempt == 0 ? through.y : attempt == 1 ? through.x : 0.0;
      } else {
        dc = surroundingDepth(c, beyond);
      }
      if (dc <= 0.0) break;
      refc = eyeOnPixelRay(vec2(c) + 0.5, dc, uBufferSize, uPixelRay);
      n = gatherAround(c, dc, refc, 1, s1, s2, colour, fileNormal);
      beyond = dc + uGamma;
    }
    if (n < kMinSupport) {
      writeEmpty();
      return;
    }
  }
  vec3 mean = s1 / n;
  mat3 cov = s2 / n - outerProduct(mean, mean);
  float trace = cov[0][0] + cov[1][1] + cov[2][2];

  vec3 ownCentroid;
  bool centred = own && centroidAt(c, dc, ownCentroid);
  vec3 position = centred ? ownCentroid : refc + mean;
  vec3 toEye = normalize(-position);

  vec3 values = vec3(0.0);
  vec3 normal = toEye;
  vec3 e1 = anyPerpendicular(toEye);
  pcaFrame(cov, trace, values, normal, e1);
#if defined(AVERAGE_NORMALS)
  averageNormal(c, dc, position, toEye, normal, e1);
#endif
#if defined(FILE_NORMALS)
  useFileNormal(fileNormal, normal, e1);
#endif
  if (dot(normal, toEye) < 0.0) normal = -normal;
  if (!centred) position = onOwnRay(refc / dc, position, normal);
  // e1 has no sign: a canonical one (toward +x, then +y on the eye's
  // screen axes) lets neighbours interpolate without cancelling.
  if (e1.x < 0.0 || (e1.x == 0.0 && e1.y < 0.0)) e1 = -e1;
  float sum = values.x + values.y + values.z;
  outPosition = vec4(position, own ? countAt(c) : 0.0);
  outNormal = vec4(normal, sum > 0.0 ? values.x / sum : 0.0);
  outE1 = vec4(e1, values.z > 0.0 ? (values.z - values.y) / values.z : 0.0);
  outColor = vec4(colour / n, 1.0);
  outEigen = vec4(values, n);
}
