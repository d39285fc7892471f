// Moments pass (raster path): the points again, each adding its moments to
// the pixel it falls in when it lies within gamma of the visible depth.
layout(location = PBPR_ATTRIBUTE_POSITION) in vec3 aPosition;
layout(location = PBPR_ATTRIBUTE_COLOR) in vec3 aColor;
#if defined(FILE_NORMALS)
layout(location = PBPR_ATTRIBUTE_NORMAL) in vec3 aNormal;  // the file's (NormalMode::File)
#endif
uniform mat4 uView;
uniform mat4 uProjection;
uniform int uHasColor;
uniform vec3 uMaterial;  // linear
out vec3 vEye;
out vec3 vColor;
#if defined(FILE_NORMALS)
out vec3 vNormal;  // eye space, turned toward the eye
#endif
void main() {
  vec4 eye = uView * vec4(aPosition, 1.0);
  vEye = eye.xyz;
  // Colours add up in linear light: the mean of a pixel's points is the
  // colour their light mixes to.
  vColor = uHasColor != 0 ? srgbToLinear(aColor) : uMaterial;
  // Turned toward the eye: not every file orients its normals, and the
  // resolve orients the average toward the eye in any case.
#if defined(FILE_NORMALS)
  vec3 n = mat3(uView) * aNormal;
  vNormal = dot(n, eye.xyz) > 0.0 ? -n : n;
#endif
  gl_Position = uProjection * eye;
  gl_PointSize = 1.0;
}
