// Splats of the hybrid surface, one candidate per buffer pixel and kind:
// kind 0, the pixel's own splat; kind 1, the splat in the middle of the cell
// to its upper right, with the average of the cell's four corners. A
// candidate becomes a splat (the geometry shader expands it) when its pixel,
// or one of the cell's corners, is on an edge (|n.v| < tau) or on the
// silhouette (a neighbour empty or not on the same piece of surface).
uniform sampler2D uPosition;
uniform sampler2D uNormal;
uniform sampler2D uE1;
uniform sampler2D uColor;
uniform float uGamma;
uniform float uTau;
uniform ivec2 uBufferSize;
uniform int uAllPixels;  // 1: every valid pixel gets its splat (a splats-only surface)

out vec3 gEye;
out vec3 gNormal;
out vec3 gE1;
out vec3 gColor;
out float gCount;
out float gKind;
out float gEmit;

bool validAt(ivec2 p) {
  if (any(lessThan(p, ivec2(0))) || any(greaterThanEqual(p, uBufferSize))) return false;
  return texelFetch(uColor, p, 0).a > 0.5;
}

bool needsSplat(ivec2 p) {
  if (!validAt(p)) return false;
  if (uAllPixels != 0) return true;
  vec3 pos = texelFetch(uPosition, p, 0).xyz;
  vec3 n = texelFetch(uNormal, p, 0).xyz;
  if (abs(dot(n, normalize(-pos))) < uTau) return true;
  const ivec2 kNeighbours[4] = ivec2[4](ivec2(1, 0), ivec2(-1, 0), ivec2(0, 1), ivec2(0, -1));
  for (int i = 0; i < 4; ++i) {
    ivec2 q = p + kNeighbours[i];
    if (!validAt(q)) return true;
    if (!connectedPixels(pos, n, texelFetch(uPosition, q, 0).xyz, texelFetch(uNormal, q, 0).xyz, uGamma)) return true;
  }
  return false;
}

void main() {
  int pixels = uBufferSize.x * uBufferSize.y;
  int kind = gl_VertexID / pixels;
  int index = gl_VertexID - kind * pixels;
  ivec2 p = ivec2(index - (index / uBufferSize.x) * uBufferSize.x, index / uBufferSize.x);
  gKind = float(kind);
  gEmit = 0.0;
  gEye = vec3(0.0);
  gNormal = vec3(0.0, 0.0, 1.0);
  gE1 = vec3(1.0, 0.0, 0.0);
  gColor = vec3(0.0);
  gCount = 0.0;
  if (kind == 0) {
    if (!needsSplat(p)) return;
    vec4 pos = texelFetch(uPosition, p, 0);
    gEye = pos.xyz;
    gCount = pos.w;
    gNormal = texelFetch(uNormal, p, 0).xyz;
    gE1 = texelFetch(uE1, p, 0).xyz;
    gColor = texelFetch(uColor, p, 0).rgb;
    gEmit = 1.0;
    return;
  }
  const ivec2 kCell[4] = ivec2[4](ivec2(0, 0), ivec2(1, 0), ivec2(0, 1), ivec2(1, 1));
  bool anyEdge = false;
  for (int i = 0; i < 4; ++i) anyEdge = anyEdge || needsSplat(p + kCell[i]);
  if (!anyEdge || uAllPixels != 0) return;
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
  gEye = eye / w;
  gColor = colour / w;
  gCount = count / w;
  gNormal = length(normal) > 0.0 ? normalize(normal) : normalize(-gEye);
  gE1 = length(e1Sum) > 0.0 ? normalize(e1Sum) : vec3(1.0, 0.0, 0.0);
  gEmit = 1.0;
}
