// The plain splatting baseline: every point as a round point sprite whose
// size covers `uRadius` world units, shaded with the normal of the buffer
// pixel it falls in (PCA of pass one) and its own colour.
layout(location = PBPR_ATTRIBUTE_POSITION) in vec3 aPosition;
layout(location = PBPR_ATTRIBUTE_COLOR) in vec3 aColor;
uniform mat4 uView;
uniform mat4 uProjection;
uniform mat4 uBufferProjection;  // the resolved buffer's (a tile's differs from the screen's)
uniform int uHasColor;
uniform vec3 uMaterial;       // linear
uniform float uRadius;        // world units
uniform float uViewportHeight;
uniform float uPixelScale;    // target pixels per output pixel (ssaa): size limits in output pixels
uniform sampler2D uNormal;    // resolved buffer
uniform sampler2D uE1;
uniform ivec2 uBufferSize;

out vec3 vEye;
out vec3 vNormal;
out vec3 vE1;
out vec3 vColor;
out float vCount;

void main() {
  vec4 eye = uView * vec4(aPosition, 1.0);
  vec4 clip = uProjection * eye;
  gl_Position = clip;
  vEye = eye.xyz;
  vColor = uHasColor != 0 ? srgbToLinear(aColor) : uMaterial;  // linear light
  vCount = 1.0;
  float depth = max(-eye.z, 1e-30);
  gl_PointSize = clamp(2.0 * uRadius * uProjection[1][1] * 0.5 * uViewportHeight / depth,
                       uPixelScale, 64.0 * uPixelScale);
  vec4 bufferClip = uBufferProjection * eye;
  vec2 ndc = bufferClip.xy / max(bufferClip.w, 1e-30);
  ivec2 pixel = clamp(ivec2((ndc * 0.5 + 0.5) * vec2(uBufferSize)), ivec2(0), uBufferSize - 1);
  vec3 n = texelFetch(uNormal, pixel, 0).xyz;
  vNormal = length(n) > 0.0 ? n : normalize(-eye.xyz);
  vE1 = texelFetch(uE1, pixel, 0).xyz;
}
