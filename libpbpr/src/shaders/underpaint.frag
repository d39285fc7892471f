// Pass one's image under the strokes (the style's `underpaint`, or more
// where the anchors lie too far apart on screen to cover strokes of the
// coarse layer's capped width, strokes.cpp): blended over the canvas at
// uUnderpaint's opacity, on pass one's surface only.
uniform sampler2D uColorImage;    // pass one's shaded image (sRGB texture: read linear)
uniform sampler2D uSurfaceDepth;  // pass one's depth; 0: no surface
uniform float uUnderpaint;
layout(location = 0) out vec4 outColor;
void main() {
  ivec2 p = ivec2(gl_FragCoord.xy);
  if (texelFetch(uSurfaceDepth, p, 0).r <= 0.0) discard;
  outColor = vec4(texelFetch(uColorImage, p, 0).rgb, uUnderpaint);
}
