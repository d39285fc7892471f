// Visibility pass (raster path): each point as a 1-pixel GL_POINT into the
// reduced buffer; the depth test keeps the nearest.
layout(location = PBPR_ATTRIBUTE_POSITION) in vec3 aPosition;
uniform mat4 uView;
uniform mat4 uProjection;
out float vDepth;
void main() {
  vec4 eye = uView * vec4(aPosition, 1.0);
  vDepth = -eye.z;
  gl_Position = uProjection * eye;
  gl_PointSize = 1.0;
}
