// Expands the splat candidates of one buffer pixel (splat.vert) into
// screen-aligned discs (quads whose fragments outside the unit circle are
// discarded), pushed behind the mesh along their view rays: the pixel's
// splat by 0.3 gamma, the middle splat by 0.6 gamma (behind its four
// neighbours too).
layout(points) in;
layout(triangle_strip, max_vertices = 8) out;

in SplatCandidates {
  vec3 eye[2];
  vec3 normal[2];
  vec3 e1[2];
  vec3 color[2];
  float count[2];
  float emit[2];
} g[];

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
  const vec2 kCorners[4] = vec2[4](vec2(-1.0, -1.0), vec2(1.0, -1.0), vec2(-1.0, 1.0), vec2(1.0, 1.0));
  for (int kind = 0; kind < 2; ++kind) {
    if (g[0].emit[kind] < 0.5) continue;
    vec3 centre = g[0].eye[kind];
    float depth = -centre.z;
    float push = (kind == 1 ? 0.6 : 0.3) * uGamma;
    vec3 pushed = centre * ((depth + push) / depth);
    // A disc through the pixel's corners (radius 0.75 footprint at scale 1)
    // at the pushed depth.
    // A splat behind an occluder (emit 2) is twice as large: it reaches
    // under the occluder across the gap between the two meshes.
    float scale = g[0].emit[kind] > 1.5 ? 2.0 : 1.0;
    vec2 radius = 0.75 * scale * uSplatScale * uFootprintScale * (depth + push);
    for (int i = 0; i < 4; ++i) {
      vec3 eye = pushed + vec3(kCorners[i] * radius, 0.0);
      gl_Position = uProjection * vec4(eye, 1.0);
      vEye = centre + vec3(kCorners[i] * radius, 0.0);
      vNormal = g[0].normal[kind];
      vE1 = g[0].e1[kind];
      vColor = g[0].color[kind];
      vCount = g[0].count[kind];
      vDisc = kCorners[i];
      EmitVertex();
    }
    EndPrimitive();
  }
}
