// Shared helpers of the E-IBPR shaders (prepended by ShaderSource when a
// stage lists it). Eye space throughout: the camera at the origin, looking
// down -Z; "depth" is the positive distance along the view axis.

// Eye-space point on the ray through buffer pixel `pixel` (centre) at `depth`.
// uProjScale = (P[0][0], P[1][1]) of the projection, uBufferSize in pixels.
vec3 eyeOnPixelRay(vec2 pixelCentre, float depth, vec2 bufferSize, vec2 projScale) {
  vec2 ndc = pixelCentre / bufferSize * 2.0 - 1.0;
  return vec3(ndc.x * depth / projScale.x, ndc.y * depth / projScale.y, -depth);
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
