// Accumulates, relative to the pixel's reference point (the visible surface
// point on the pixel's ray), never in absolute coordinates: float sums of
// squares of absolute positions would cancel catastrophically.
in vec3 vEye;
in vec3 vColor;
#if defined(FILE_NORMALS)
in vec3 vNormal;
#endif
uniform sampler2D uVisible;  // R32F linear depth
uniform float uGamma;
uniform vec2 uBufferSize;
uniform vec4 uPixelRay;  // eyeOnPixelRay (common.glsl)
layout(location = PBPR_MOMENTS_0) out vec4 outM0;  // sum q.xyz, count
layout(location = PBPR_MOMENTS_1) out vec4 outM1;  // sum qx qx, qy qy, qz qz, qx qy
layout(location = PBPR_MOMENTS_2) out vec4 outM2;  // sum qx qz, qy qz, colour r, colour g
layout(location = PBPR_MOMENTS_3) out vec4 outM3;  // sum colour b, sum normal (the file's)
void main() {
  float visible = texelFetch(uVisible, ivec2(gl_FragCoord.xy), 0).r;
  float depth = -vEye.z;
  if (visible <= 0.0 || depth > visible + uGamma) discard;
  vec3 ref = eyeOnPixelRay(gl_FragCoord.xy, visible, uBufferSize, uPixelRay);
  vec3 q = vEye - ref;
  outM0 = vec4(q, 1.0);
  outM1 = vec4(q.x * q.x, q.y * q.y, q.z * q.z, q.x * q.y);
  outM2 = vec4(q.x * q.z, q.y * q.z, vColor.r, vColor.g);
#if defined(FILE_NORMALS)
  outM3 = vec4(vColor.b, vNormal);
#else
  outM3 = vec4(vColor.b, 0.0, 0.0, 0.0);
#endif
}
