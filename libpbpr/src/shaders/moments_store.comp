// Turns the compute path's storage into the textures the raster path
// leaves (visible depth and four float moment targets), so that the PCA
// resolve reads one format whichever path ran.
layout(r32f, binding = 0) writeonly uniform image2D uVisibleOut;
layout(rgba32f, binding = 1) writeonly uniform image2D uM0Out;
layout(rgba32f, binding = 2) writeonly uniform image2D uM1Out;
layout(rgba32f, binding = 3) writeonly uniform image2D uM2Out;
layout(rgba32f, binding = 4) writeonly uniform image2D uM3Out;
uniform float uGamma;
uniform vec2 uFootprintPerDepth;

void main() {
  uint pixel = gl_GlobalInvocationID.x;
  if (pixel >= uint(uBufferSize.x * uBufferSize.y)) return;
  ivec2 px = ivec2(int(pixel) % uBufferSize.x, int(pixel) / uBufferSize.x);
  uint bits = depths[pixel];
  float visible = bits == kEmpty ? 0.0 : uintBitsToFloat(bits);
  imageStore(uVisibleOut, px, vec4(visible, 0.0, 0.0, 0.0));
  int base = int(pixel) * kMomentsPerPixel;
  if (visible <= 0.0 || moments[base] == 0) {
    imageStore(uM0Out, px, vec4(0.0));
    imageStore(uM1Out, px, vec4(0.0));
    imageStore(uM2Out, px, vec4(0.0));
    imageStore(uM3Out, px, vec4(0.0));
    return;
  }
  float bound = momentBound(visible, uGamma, uFootprintPerDepth, vec2(uBufferSize));
  float s1 = bound / exp2(float(fixedPointBits(2u * maxCount)));
  float s2 = bound * s1;
  float sc = 1.0 / exp2(float(min(fixedPointBits(2u * maxCount), 8)));
  float n = float(moments[base]);
  vec3 q = vec3(moments[base + 1], moments[base + 2], moments[base + 3]) * s1;
  imageStore(uM0Out, px, vec4(q, n));
  imageStore(uM1Out, px, vec4(float(moments[base + 4]) * s2, float(moments[base + 5]) * s2, float(moments[base + 6]) * s2,
                              float(moments[base + 7]) * s2));
  imageStore(uM2Out, px, vec4(float(moments[base + 8]) * s2, float(moments[base + 9]) * s2, float(moments[base + 10]) * sc,
                              float(moments[base + 11]) * sc));
  imageStore(uM3Out, px, vec4(float(moments[base + 12]) * sc, 0.0, 0.0, 0.0));
}
