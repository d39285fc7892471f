// Topology of the resolved buffer, once per pixel, so that the mesh and
// splat stages read one value instead of re-deriving it for every vertex:
//   bit 0  the pixel holds a surface sample (not on a small island)
//   bit 1  joined to the pixel at +x       (connectedPixels)
//   bit 2  joined to the pixel at +y
//   bit 3  joined to the pixel at +x+y
//   bit 4  needs a splat: an edge (|n.v| < tau), a silhouette (a
//          4-neighbour empty or not joined) or a cell without triangles
//          (its diagonal to +x+y not joined); splat.vert gives the other
//          corners of a cell missing a triangle their splats too
//   bit 5  a larger splat: behind an occluder (a 4-neighbour holds a
//          nearer surface it is not joined to: the splat reaches under the
//          occluder) or beside a one-pixel gap, and not on the outer
//          silhouette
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

// A small island is not surface: a piece of the buffer at most kIsland
// pixels across with empty pixels all round, such as a small cluster of
// stray points far from the object resolves to. The first empty ring
// around p (Chebyshev radius r <= kIsland) encloses p's whole 8-connected
// piece, so the bounds of the valid pixels inside it decide, the same way
// for every pixel of the piece: an island goes whole or stays whole. An
// object's pixels find no empty ring within kIsland, or one around more
// than kIsland pixels, and are left as they were. In a buffer no larger on
// its smaller side than an island and its ring (a tiny image, or a sparse
// cloud's 2 x 2 buffer) the framed object is one itself: then no piece is
// removed (uRemoveIslands 0).
const int kIsland = PBPR_TOPOLOGY_ISLAND;
uniform int uRemoveIslands;

bool ringEmpty(ivec2 p, int r) {
  for (int i = -r; i <= r; ++i) {
    if (validAt(p + ivec2(i, -r)) || validAt(p + ivec2(i, r))) return false;
    if (validAt(p + ivec2(-r, i)) || validAt(p + ivec2(r, i))) return false;
  }
  return true;
}

bool onSmallIsland(ivec2 p) {
  for (int r = 1; r <= kIsland; ++r) {
    if (!ringEmpty(p, r)) continue;
    ivec2 lo = ivec2(r), hi = ivec2(-r);
    for (int dy = 1 - r; dy < r; ++dy) {
      for (int dx = 1 - r; dx < r; ++dx) {
        if (!validAt(p + ivec2(dx, dy))) continue;
        lo = min(lo, ivec2(dx, dy));
        hi = max(hi, ivec2(dx, dy));
      }
    }
    return all(lessThan(hi - lo, ivec2(kIsland)));
  }
  return false;
}

void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  if (!validAt(p) || (uRemoveIslands != 0 && onSmallIsland(p))) {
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
  // A cell whose diagonal does not join (a tilted or bent patch) has no
  // triangles even when its sides all join: its splats cover it instead.
  bool splat = edge || !(right && up && left && down && diagonal);
  // Behind an occluder: the gap between the two surfaces' meshes is a
  // buffer pixel or more wide, which the occluded side's splat fills
  // (under the occluder: where that one is drawn it hides the splat).
  // Not on the outer silhouette (an empty neighbour), where a larger
  // splat would stick out; but an empty neighbour with surface beyond it
  // is a one-pixel gap (a scan's shadow, too few points), which the
  // larger splats of its sides close.
  bool behind = false, outer = false, gap = false;
  const ivec2 kSides[4] = ivec2[4](ivec2(1, 0), ivec2(-1, 0), ivec2(0, 1), ivec2(0, -1));
  bool sideJoined[4] = bool[4](right, left, up, down);
  for (int i = 0; i < 4; ++i) {
    ivec2 q = p + kSides[i];
    if (!validAt(q)) {
      if (validAt(q + kSides[i])) gap = true;
      else outer = true;
      continue;
    }
    if (sideJoined[i]) continue;
    behind = behind || -texelFetch(uPosition, q, 0).z < -pos.z - uGamma;
  }
  bool larger = (behind || gap) && !outer;
  int bits = 1 | (right ? 2 : 0) | (up ? 4 : 0) | (diagonal ? 8 : 0) | (splat ? 16 : 0) |
             (larger ? 32 : 0);
  outLinks = vec4(float(bits), 0.0, 0.0, 0.0);
}
