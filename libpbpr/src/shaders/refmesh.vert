// A reference triangle mesh (e.g. Stanford's reconstruction) drawn into the
// same targets as pass one's surface, for comparisons: smooth, with the
// vertices' normals interpolated, or flat (FLAT_NORMAL in surface.frag: the
// face normal from the derivatives of the eye position).
layout(location = PBPR_ATTRIBUTE_POSITION) in vec3 aPosition;
layout(location = PBPR_ATTRIBUTE_NORMAL) in vec3 aNormal;  // not read when drawn flat
uniform mat4 uView;
uniform mat4 uProjection;
uniform vec3 uMaterial;
out vec3 vEye;
out vec3 vNormal;
out vec3 vE1;
out vec3 vColor;
out float vCount;
void main() {
  vec4 eye = uView * vec4(aPosition, 1.0);
  vEye = eye.xyz;
  vNormal = mat3(uView) * aNormal;  // the view is rigid
  vE1 = vec3(0.0);
  vColor = uMaterial;
  vCount = 0.0;
  gl_Position = uProjection * eye;
}
