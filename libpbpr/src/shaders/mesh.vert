// Mesh magnification, one vertex per buffer pixel (vertex pulling, no
// vertex data) and a fixed index buffer of two triangles per 2 x 2 block:
// the geometry shader over a grid that the design sketches, done so that
// each pixel is shaded once (llvmpipe reuses indexed vertices) instead of
// once per triangle corner. Which triangles exist is decided per fragment
// (surface.frag, MESH) from the topology pass; an empty pixel's vertex sits
// on its own pixel ray, so a triangle that does not exist covers only its
// cell before it is discarded.
uniform sampler2D uPosition;
uniform sampler2D uNormal;
uniform sampler2D uE1;
uniform sampler2D uColor;
uniform mat4 uProjection;
uniform ivec2 uBufferSize;
uniform vec4 uPixelRay;  // eyeOnPixelRay (common.glsl)
uniform float uFallbackDepth;  // where empty pixels' vertices sit

out vec3 vEye;
out vec3 vNormal;
out vec3 vE1;
out vec3 vColor;
out float vCount;

void main() {
  ivec2 p = ivec2(gl_VertexID % uBufferSize.x, gl_VertexID / uBufferSize.x);
  vec4 colour = texelFetch(uColor, p, 0);
  vec4 pos = texelFetch(uPosition, p, 0);
  if (colour.a < 0.5) pos = vec4(eyeOnPixelRay(vec2(p) + 0.5, uFallbackDepth, vec2(uBufferSize), uPixelRay), 0.0);
  vEye = pos.xyz;
  vCount = pos.w;
  vNormal = texelFetch(uNormal, p, 0).xyz;
  vColor = colour.rgb;
  vE1 = texelFetch(uE1, p, 0).xyz;  // sign made canonical by the resolve
  gl_Position = uProjection * vec4(pos.xyz, 1.0);
}
