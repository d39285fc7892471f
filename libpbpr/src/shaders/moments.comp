// Moments, compute path: each point within gamma of its pixel's visible
// depth adds count, q, q q^T and colour as 32-bit fixed point (q relative to
// the pixel's visible point, scaled by the bound L), so that the sums do not
// depend on the order the threads run in.
uniform float uGamma;
uniform vec2 uFootprintPerDepth;
uniform vec2 uFrameBufferSize;  // the whole image's buffer (a tile's is part of it)
uniform vec4 uPixelRay;  // eyeOnPixelRay (common.glsl)
uniform int uHasColor;
uniform vec3 uMaterial;  // linear

vec3 colourOf(uint i) {
  if (uHasColor == 0) return uMaterial;
  vec3 c;
  for (uint k = 0u; k < 3u; ++k) {
    uint byteIndex = 3u * i + k;
    uint word = colours[byteIndex >> 2u];
    c[k] = float((word >> ((byteIndex & 3u) * 8u)) & 0xffu) / 255.0;
  }
  return srgbToLinear(c);  // the sums are of linear light
}

void main() {
  uint i;
  if (!selectedPoint(i)) return;
  vec3 eye;
  int pixel;
  if (!projectPoint(i, eye, pixel)) return;
  float visible = uintBitsToFloat(depths[pixel]);
  if (-eye.z > visible + uGamma) return;
  ivec2 px = ivec2(pixel % uBufferSize.x, pixel / uBufferSize.x);
  vec3 ref = eyeOnPixelRay(vec2(px) + 0.5, visible, vec2(uBufferSize), uPixelRay);
  float bound = momentBound(visible, uGamma, uFootprintPerDepth, uFrameBufferSize);
  vec3 q = clamp((eye - ref) / bound, vec3(-1.0), vec3(1.0));
  float scale = exp2(float(fixedPointBits(2u * maxCount)));
  // Up to 12 bits for colour (at most the moments' bits, so no overflow):
  // linear values of dark sRGB colours need more than the 8 bits of RGB8.
  float colourScale = exp2(float(min(fixedPointBits(2u * maxCount), 12)));
  int base = pixel * kMomentsPerPixel;
  atomicAdd(moments[base + 0], 1);
  atomicAdd(moments[base + 1], int(round(q.x * scale)));
  atomicAdd(moments[base + 2], int(round(q.y * scale)));
  atomicAdd(moments[base + 3], int(round(q.z * scale)));
  atomicAdd(moments[base + 4], int(round(q.x * q.x * scale)));
  atomicAdd(moments[base + 5], int(round(q.y * q.y * scale)));
  atomicAdd(moments[base + 6], int(round(q.z * q.z * scale)));
  atomicAdd(moments[base + 7], int(round(q.x * q.y * scale)));
  atomicAdd(moments[base + 8], int(round(q.x * q.z * scale)));
  atomicAdd(moments[base + 9], int(round(q.y * q.z * scale)));
  // Without scan colour every pixel's mean is the material: no atomics.
  if (uHasColor != 0) {
    vec3 c = colourOf(i);
    atomicAdd(moments[base + 10], int(round(c.r * colourScale)));
    atomicAdd(moments[base + 11], int(round(c.g * colourScale)));
    atomicAdd(moments[base + 12], int(round(c.b * colourScale)));
  }
#if defined(FILE_NORMALS)  // NormalMode::File: the file's normals summed too
  {
    // Eye space, turned toward the eye (as moments.vert does); unit
    // components, so the moments' scale cannot overflow.
    vec3 n = mat3(uView) * vec3(normals[3u * i], normals[3u * i + 1u], normals[3u * i + 2u]);
    if (dot(n, eye) > 0.0) n = -n;
    n = clamp(n, vec3(-1.0), vec3(1.0));
    atomicAdd(moments[base + 13], int(round(n.x * scale)));
    atomicAdd(moments[base + 14], int(round(n.y * scale)));
    atomicAdd(moments[base + 15], int(round(n.z * scale)));
  }
#endif
}
