// Mesh magnification: two triangles per 2 x 2 block of buffer pixels, with
// no vertex data. Each vertex fetches its triangle's three corners and
// decides the triangle's fate the same way its two siblings do: three
// valid, connected corners give a triangle, anything else
// a zero-area one that rasterizes nothing.
// "Valid" joins corners on one piece of surface (connectedPixels). (A vertex-pulling replacement
// for the geometry shader over a grid: same result, and llvmpipe runs
// vertex shaders far faster than geometry shaders.)
uniform sampler2D uPosition;
uniform sampler2D uNormal;
uniform sampler2D uE1;
uniform sampler2D uColor;
uniform mat4 uProjection;
uniform float uGamma;
uniform ivec2 uBufferSize;

out vec3 vEye;
out vec3 vNormal;
out vec3 vE1;
out vec3 vColor;
out float vCount;

const ivec2 kCorner[6] = ivec2[6](ivec2(0, 0), ivec2(1, 0), ivec2(1, 1), ivec2(0, 0), ivec2(1, 1), ivec2(0, 1));

void main() {
  int cell = gl_VertexID / 6;
  int k = gl_VertexID - cell * 6;
  int first = (k / 3) * 3;
  int cellsPerRow = uBufferSize.x - 1;
  ivec2 base = ivec2(cell - (cell / cellsPerRow) * cellsPerRow, cell / cellsPerRow);

  bool ok = true;
  vec3 cp[3];
  vec3 cn[3];
  for (int i = 0; i < 3; ++i) {
    ivec2 p = base + kCorner[first + i];
    if (texelFetch(uColor, p, 0).a < 0.5) ok = false;
    cp[i] = texelFetch(uPosition, p, 0).xyz;
    cn[i] = texelFetch(uNormal, p, 0).xyz;
  }
  ok = ok && connectedPixels(cp[0], cn[0], cp[1], cn[1], uGamma) && connectedPixels(cp[1], cn[1], cp[2], cn[2], uGamma) &&
       connectedPixels(cp[0], cn[0], cp[2], cn[2], uGamma);
  if (!ok) {
    gl_Position = vec4(0.0, 0.0, 0.0, 1.0);  // the same for all three: no area
    vEye = vec3(0.0);
    vNormal = vec3(0.0, 0.0, 1.0);
    vE1 = vec3(1.0, 0.0, 0.0);
    vColor = vec3(0.0);
    vCount = 0.0;
    return;
  }
  ivec2 p = base + kCorner[k];
  vec4 pos = texelFetch(uPosition, p, 0);
  vEye = pos.xyz;
  vCount = pos.w;
  vNormal = texelFetch(uNormal, p, 0).xyz;
  vColor = texelFetch(uColor, p, 0).rgb;
  // e1 has no sign: align it with the triangle's first corner so that the
  // interpolation does not cancel it.
  vec3 e1 = texelFetch(uE1, p, 0).xyz;
  vec3 reference = texelFetch(uE1, base + kCorner[first], 0).xyz;
  vE1 = dot(e1, reference) < 0.0 ? -e1 : e1;
  gl_Position = uProjection * vec4(pos.xyz, 1.0);
}
