// Topology of the resolved buffer, once per pixel, so that the mesh and
// splat stages read one value instead of re-deriving it for every vertex:
//   bit 0  the pixel holds a surface sample
//   bit 1  joined to the pixel at +x       (connectedPixels)
//   bit 2  joined to the pixel at +y
//   bit 3  joined to the pixel at +x+y
//   bit 4  needs a splat: an edge (|n.v| < tau) or a silhouette (a
//          4-neighbour empty or not joined)
uniform sampler2D uPosition;
uniform sampler2D uNormal;
uniform sampler2D uColor;
uniform float uGamma;
uniform float uTau;
uniform ivec2 uBufferSize;
layout(location = 0) out vec4 outLinks;

bool validAt(ivec2 p) {
  if (any(lessThan(p, ivec2(0))) || any(greaterThanEqual(p, uBufferSize))) return false;
  return texelFetch(uColor, p, 0).a > 0.5;
}

bool joined(ivec2 p, vec3 pos, vec3 n, ivec2 q) {
  return validAt(q) && connectedPixels(pos, n, texelFetch(uPosition, q, 0).xyz, texelFetch(uNormal, q, 0).xyz, uGamma);
}

void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  if (!validAt(p)) {
    outLinks = vec4(0.0);
    return;
  }
  vec3 pos = texelFetch(uPosition, p, 0).xyz;
  vec3 n = texelFetch(uNormal, p, 0).xyz;
  bool right = joined(p, pos, n, p + ivec2(1, 0));
  bool up = joined(p, pos, n, p + ivec2(0, 1));
  bool diagonal = joined(p, pos, n, p + ivec2(1, 1));
  bool left = joined(p, pos, n, p + ivec2(-1, 0));
  bool down = joined(p, pos, n, p + ivec2(0, -1));
  bool edge = abs(dot(n, normalize(-pos))) < uTau;
  bool splat = edge || !(right && up && left && down);
  int bits = 1 | (right ? 2 : 0) | (up ? 4 : 0) | (diagonal ? 8 : 0) | (splat ? 16 : 0);
  outLinks = vec4(float(bits), 0.0, 0.0, 0.0);
}
