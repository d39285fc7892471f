// Expands a splat candidate into a screen-aligned disc (a quad whose
// fragments outside the unit circle are discarded), pushed behind the mesh
// along its view ray: pixel splats by 0.3 gamma, middle splats by 0.6 gamma
// (behind their four neighbours too).
layout(points) in;
layout(triangle_strip, max_vertices = 4) out;

in vec3 gEye[];
in vec3 gNormal[];
in vec3 gE1[];
in vec3 gColor[];
in float gCount[];
in float gKind[];
in float gEmit[];

uniform mat4 uProjection;
uniform float uGamma;
uniform vec2 uFootprintScale;  // eye-space size of a buffer pixel per unit depth (x, y)
uniform float uSplatScale;

out vec3 vEye;
out vec3 vNormal;
out vec3 vE1;
out vec3 vColor;
out float vCount;
out vec2 vDisc;

void main() {
  if (gEmit[0] < 0.5) return;
  vec3 centre = gEye[0];
  float depth = -centre.z;
  float push = (gKind[0] > 0.5 ? 0.6 : 0.3) * uGamma;
  vec3 pushed = centre * ((depth + push) / depth);
  // A disc through the pixel's corners (radius 0.75 footprint) at the
  // pushed depth.
  vec2 radius = 0.75 * uSplatScale * uFootprintScale * (depth + push);
  const vec2 kCorners[4] = vec2[4](vec2(-1.0, -1.0), vec2(1.0, -1.0), vec2(-1.0, 1.0), vec2(1.0, 1.0));
  for (int i = 0; i < 4; ++i) {
    vec3 eye = pushed + vec3(kCorners[i] * radius, 0.0);
    gl_Position = uProjection * vec4(eye, 1.0);
    vEye = centre + vec3(kCorners[i] * radius, 0.0);
    vNormal = gNormal[0];
    vE1 = gE1[0];
    vColor = gColor[0];
    vCount = gCount[0];
    vDisc = kCorners[i];
    EmitVertex();
  }
  EndPrimitive();
}
