// Points pass: each point drawn as one GL_POINTS sprite of a fixed pixel size.
layout(location = PBPR_ATTRIBUTE_POSITION) in vec3 aPosition;
layout(location = PBPR_ATTRIBUTE_COLOR) in vec3 aColor;  // normalised RGB8; unused when !uHasColor

uniform mat4 uView;
uniform mat4 uProjection;
uniform float uPointSize;     // pixels
uniform vec3 uMaterial;       // colour when the cloud has none
uniform int uHasColor;
uniform vec2 uDepthRange;     // eye-space depth of the nearest and farthest point of the bounds

out vec3 vColor;

void main() {
  vec4 eye = uView * vec4(aPosition, 1.0);
  gl_Position = uProjection * eye;
  gl_PointSize = uPointSize;
  // A depth cue stands in for shading until normals exist: nearer is brighter.
  float t = clamp((-eye.z - uDepthRange.x) / max(uDepthRange.y - uDepthRange.x, 1e-12), 0.0, 1.0);
  vec3 base = uHasColor != 0 ? aColor : uMaterial;
  vColor = base * mix(1.0, 0.45, t);
}
