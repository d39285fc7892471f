// Moments pass (raster path): the points again, each adding its moments to
// the pixel it falls in when it lies within gamma of the visible depth.
layout(location = PBPR_ATTRIBUTE_POSITION) in vec3 aPosition;
layout(location = PBPR_ATTRIBUTE_COLOR) in vec3 aColor;
uniform mat4 uView;
uniform mat4 uProjection;
uniform int uHasColor;
uniform vec3 uMaterial;  // linear
out vec3 vEye;
out vec3 vColor;
void main() {
  vec4 eye = uView * vec4(aPosition, 1.0);
  vEye = eye.xyz;
  // Colours add up in linear light: the mean of a pixel's points is the
  // colour their light mixes to.
  vColor = uHasColor != 0 ? srgbToLinear(aColor) : uMaterial;
  gl_Position = uProjection * eye;
  gl_PointSize = 1.0;
}
