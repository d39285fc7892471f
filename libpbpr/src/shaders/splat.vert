// Splats of the hybrid surface, two candidates per buffer pixel: the
// pixel's own splat, and the splat in the middle of the cell to its upper
// right, with the average of the cell's four corners. A
// candidate becomes a splat (the geometry shader expands it) when its pixel,
// or one of the cell's corners, is on an edge (|n.v| < tau) or on the
// silhouette (a neighbour empty or not on the same piece of surface).
uniform sampler2D uPosition;
uniform sampler2D uNormal;
uniform sampler2D uE1;
uniform sampler2D uColor;
uniform sampler2D uLinks;  // the topology pass: bit 0 valid, bit 4 needs a splat
uniform float uGamma;
uniform ivec2 uBufferSize;
uniform int uAllPixels;  // 1: every valid pixel gets its splat (a splats-only surface)

// Two splat candidates per pixel: [0] the pixel's own, [1] the one in the
// middle of the cell to its upper right.
out SplatCandidates {
  vec3 eye[2];
  vec3 normal[2];
  vec3 e1[2];
  vec3 color[2];
  float count[2];
  float emit[2];
} g;

int linksAt(ivec2 p) {
  if (any(lessThan(p, ivec2(0))) || any(greaterThanEqual(p, uBufferSize))) return 0;
  return int(texelFetch(uLinks, p, 0).r);
}
bool validAt(ivec2 p) { return (linksAt(p) & 1) != 0; }
bool needsSplat(ivec2 p) {
  int links = linksAt(p);
  return (links & 1) != 0 && (uAllPixels != 0 || (links & 16) != 0);
}
// Whether the cell with lower-left corner b has both its triangles
// (cellTriangleExists, common.glsl). A cell beyond the buffer counts as
// whole: it has no surface to cover.
bool cellWhole(ivec2 b) {
  if (any(lessThan(b, ivec2(0))) || any(greaterThanEqual(b, uBufferSize - 1))) return true;
  int here = linksAt(b), plusX = linksAt(b + ivec2(1, 0)), plusY = linksAt(b + ivec2(0, 1));
  return cellTriangleExists(0, here, plusX, plusY) && cellTriangleExists(1, here, plusX, plusY);
}
// The topology flags one corner of a cell without triangles (the one whose
// diagonal or side did not join), and that corner's splat and the cell's
// middle one, which sits with the nearer corners, can leave a slit along
// the cell's far side (a crease or a grazing floor meeting a nearer rim:
// a pin-hole). Every corner of such a cell gets its splat.
bool besideMissingCell(ivec2 p) {
  return !(cellWhole(p) && cellWhole(p - ivec2(1, 0)) && cellWhole(p - ivec2(0, 1)) &&
           cellWhole(p - ivec2(1, 1)));
}

void main() {
  ivec2 p = ivec2(gl_VertexID % uBufferSize.x, gl_VertexID / uBufferSize.x);
  for (int kind = 0; kind < 2; ++kind) {
    g.emit[kind] = 0.0;
    g.eye[kind] = vec3(0.0);
    g.normal[kind] = vec3(0.0, 0.0, 1.0);
    g.e1[kind] = vec3(1.0, 0.0, 0.0);
    g.color[kind] = vec3(0.0);
    g.count[kind] = 0.0;
  }
  if (needsSplat(p) || (validAt(p) && besideMissingCell(p))) {
    vec4 pos = texelFetch(uPosition, p, 0);
    g.eye[0] = pos.xyz;
    g.count[0] = pos.w;
    g.normal[0] = texelFetch(uNormal, p, 0).xyz;
    g.e1[0] = texelFetch(uE1, p, 0).xyz;
    g.color[0] = texelFetch(uColor, p, 0).rgb;
    g.emit[0] = (linksAt(p) & 32) != 0 ? 2.0 : 1.0;  // 2: behind an occluder (topology.frag)
  }
  if (uAllPixels != 0) return;
  const ivec2 kCell[4] = ivec2[4](ivec2(0, 0), ivec2(1, 0), ivec2(0, 1), ivec2(1, 1));
  bool anyEdge = g.emit[0] > 0.5;
  for (int i = 1; i < 4; ++i) anyEdge = anyEdge || needsSplat(p + kCell[i]);
  if (!anyEdge) return;
  // The average of the valid corners near the nearest one.
  float nearest = 1e30;
  for (int i = 0; i < 4; ++i) {
    if (validAt(p + kCell[i])) nearest = min(nearest, -texelFetch(uPosition, p + kCell[i], 0).z);
  }
  float w = 0.0;
  vec3 e1Reference = vec3(0.0);
  vec3 eye = vec3(0.0), normal = vec3(0.0), e1Sum = vec3(0.0), colour = vec3(0.0);
  float count = 0.0;
  for (int i = 0; i < 4; ++i) {
    ivec2 q = p + kCell[i];
    if (!validAt(q)) continue;
    vec4 pos = texelFetch(uPosition, q, 0);
    if (-pos.z - nearest > uGamma) continue;
    vec3 e1 = texelFetch(uE1, q, 0).xyz;
    if (w == 0.0) e1Reference = e1;
    eye += pos.xyz;
    normal += texelFetch(uNormal, q, 0).xyz;
    e1Sum += dot(e1, e1Reference) < 0.0 ? -e1 : e1;
    colour += texelFetch(uColor, q, 0).rgb;
    count += pos.w;
    w += 1.0;
  }
  if (w < 2.0) return;  // a lone corner has its own splat already
  g.eye[1] = eye / w;
  g.color[1] = colour / w;
  g.count[1] = count / w;
  g.normal[1] = length(normal) > 0.0 ? normalize(normal) : normalize(-g.eye[1]);
  g.e1[1] = length(e1Sum) > 0.0 ? normalize(e1Sum) : vec3(1.0, 0.0, 0.0);
  g.emit[1] = 1.0;
}
