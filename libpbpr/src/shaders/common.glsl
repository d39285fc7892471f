// Shared helpers of the E-IBPR shaders (prepended by ShaderSource when a
// stage lists it). Eye space throughout: the camera at the origin, looking
// down -Z; "depth" is the positive distance along the view axis.

// Eye-space point on the ray through buffer pixel `pixel` (centre) at `depth`.
// uPixelRay = (P[0][0], P[1][1], P[2][0], P[2][1]) of the projection (the
// last two 0 but for a tile's off-centre frustum), uBufferSize in pixels.
vec3 eyeOnPixelRay(vec2 pixelCentre, float depth, vec2 bufferSize, vec4 pixelRay) {
  vec2 ndc = pixelCentre / bufferSize * 2.0 - 1.0;
  return vec3((ndc + pixelRay.zw) * depth / pixelRay.xy, -depth);
}

// Whether two neighbouring buffer pixels (centroid p, normal n, eye space)
// lie on one piece of surface: each within gamma of the other's tangent
// plane, normals within 60 degrees, and no more than 6 gamma apart in depth.
// A plain depth difference would cut tilted surfaces, where neighbours
// legitimately differ by more than gamma; the plane test keeps them joined
// and still parts a silhouette from the surface behind it.
bool connectedPixels(vec3 pa, vec3 na, vec3 pb, vec3 nb, float gamma) {
  vec3 d = pb - pa;
  if (abs(d.z) > 6.0 * gamma) return false;
  if (dot(na, nb) < 0.5) return false;
  return abs(dot(na, d)) < gamma && abs(dot(nb, d)) < gamma;
}

// Whether triangle `which` of the mesh cell whose lower-left buffer pixel
// has topology bits `here` exists (topology.frag; `plusX`, `plusY`: the
// bits of the pixels at +x and +y): triangle 0 is (0,0) (1,0) (1,1),
// triangle 1 is (0,0) (1,1) (0,1), each there when its corners join
// pairwise. The mesh draws by it (surface.frag), the splats cover the cells
// it leaves open (splat.vert).
bool cellTriangleExists(int which, int here, int plusX, int plusY) {
  return which == 0 ? (here & 2) != 0 && (plusX & 4) != 0 && (here & 8) != 0
                    : (here & 8) != 0 && (plusY & 2) != 0 && (here & 4) != 0;
}

// The compute path's fixed point (point_compute.glsl, resolve.frag).
// The fixed-point scale: every sum of quantities in [-1, 1] over at most
// maxCount points stays below 2^30, so 32-bit atomics cannot overflow.
int fixedPointBits(uint maxPoints) {
  int bits = 30 - int(ceil(log2(float(max(maxPoints, 1u)) + 0.5)));
  return clamp(bits, 0, 20);
}

// The bound L on |q| per component for a pixel whose visible depth is
// `visible`: half a footprint at the far end of the gamma slab, plus the
// ray's lateral drift over gamma, plus gamma in depth. `bufferSize` is the
// whole image's buffer (a tile's rays drift as far as the whole frame's).
float momentBound(float visible, float gamma, vec2 footprintPerDepth, vec2 bufferSize) {
  float footprint = max(footprintPerDepth.x, footprintPerDepth.y) * (visible + gamma);
  float drift = gamma * (1.0 + max(footprintPerDepth.x * bufferSize.x, footprintPerDepth.y * bufferSize.y));
  return footprint + drift + gamma;
}
