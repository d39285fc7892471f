// A stroke's fragment: the brush's alpha times the opacity, hidden where
// pass one's surface is nearer by more than the tolerance.
in vec2 vBrushUv;
in vec4 vColor;
in float vDepth;
in float vTolerance;
uniform sampler2D uBrush;         // R8 alpha atlas cell, at the layer's mipmap level
uniform sampler2D uSurfaceDepth;  // pass one's depth (screen)
uniform float uOpacity;
layout(location = 0) out vec4 outColor;
void main() {
  float surface = texelFetch(uSurfaceDepth, ivec2(gl_FragCoord.xy), 0).r;
  if (surface > 0.0 && vDepth > surface + vTolerance) discard;
  // The brush's level is the layer's (strokes.cpp: brushLevel).
  float alpha = texture(uBrush, vBrushUv).r * uOpacity * vColor.a;
  if (alpha <= 0.002) discard;
  outColor = vec4(vColor.rgb, alpha);
}
