// A stroke's fragment: the brush's alpha times the opacity, hidden where
// pass one's surface is nearer by more than the tolerance.
in vec2 vBrushUv;
in vec4 vColor;
in float vDepth;
in float vTolerance;
uniform sampler2D uBrush;         // R8 alpha atlas cell
uniform sampler2D uSurfaceDepth;  // pass one's depth (screen)
uniform float uOpacity;
uniform vec2 uBrushTexels;        // the atlas's size in texels
layout(location = 0) out vec4 outColor;
void main() {
  float surface = texelFetch(uSurfaceDepth, ivec2(gl_FragCoord.xy), 0).r;
  if (surface > 0.0 && vDepth > surface + vTolerance) discard;
  // The brush's mipmap level from the stroke's less minified axis: a
  // stroke seen edge-on is minified far more across than along, and the
  // usual level (from the more minified axis) would blur it into a faint
  // smear that lets the canvas through.
  vec2 texels = uBrushTexels;
  vec2 dx = dFdx(vBrushUv) * texels, dy = dFdy(vBrushUv) * texels;
  float lod = max(0.5 * log2(max(min(dot(dx, dx), dot(dy, dy)), 1e-8)), 0.0);
  float alpha = textureLod(uBrush, vBrushUv, lod).r * uOpacity * vColor.a;
  if (alpha <= 0.002) discard;
  outColor = vec4(vColor.rgb, alpha);
}
