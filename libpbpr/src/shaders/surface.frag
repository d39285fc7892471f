// Shading of pass one's surface (mesh, splats, point sprites) and its AOVs:
// Blinn-Phong (lighting.glsl: a key light fixed in the world, or a
// headlight) times the surface colour, in linear light: vColor is linear
// (the mean of the points' decoded colours, or the decoded material), and
// the colour target (GL_SRGB8_ALPHA8, sRGB writes on) encodes what is
// written here.
in vec3 vEye;
in vec3 vNormal;
in vec3 vE1;
in vec3 vColor;
in float vCount;
#if defined(SPLAT)
in vec2 vDisc;
#endif

uniform vec4 uLighting;  // ambient, diffuse, specular, shininess
uniform vec4 uLight;     // toward the light (eye space), 1: key, 0: headlight
#if defined(NORMAL_COLOR)  // coloured by the normal, 0.5 + 0.5 n in world space (--color normal)
uniform mat4 uEyeToWorld;  // the inverse view: its rotation turns eye-space normals to the world's
#endif
#if defined(MESH)
uniform sampler2D uLinks;
uniform ivec2 uBufferSize;
#endif

layout(location = PBPR_SCREEN_COLOR) out vec4 outColor;
layout(location = PBPR_SCREEN_NORMAL) out vec4 outNormal;  // eye-space unit normal, 1
layout(location = PBPR_SCREEN_DEPTH) out vec4 outDepth;   // linear eye depth
layout(location = PBPR_SCREEN_E1) out vec4 outE1;      // principal direction, 1
layout(location = PBPR_SCREEN_COUNT) out vec4 outCount;   // cluster count

void main() {
#if defined(MESH)
  // Triangles 2c and 2c + 1 of cell c (cellTriangleExists, common.glsl).
  int cell = gl_PrimitiveID / 2;
  int cellsPerRow = uBufferSize.x - 1;
  ivec2 base = ivec2(cell % cellsPerRow, cell / cellsPerRow);
  int which = gl_PrimitiveID & 1;
  int here = int(texelFetch(uLinks, base, 0).r);
  int plusX = which == 0 ? int(texelFetch(uLinks, base + ivec2(1, 0), 0).r) : 0;
  int plusY = which == 1 ? int(texelFetch(uLinks, base + ivec2(0, 1), 0).r) : 0;
  if (!cellTriangleExists(which, here, plusX, plusY)) discard;
#endif
#if defined(SPLAT)
  if (dot(vDisc, vDisc) > 1.0) discard;
#elif defined(POINT_SPRITE)
  vec2 d = gl_PointCoord * 2.0 - 1.0;
  if (dot(d, d) > 1.0) discard;
#endif
  vec3 v = normalize(-vEye);
#if defined(FLAT_NORMAL)
  vec3 n = normalize(cross(dFdx(vEye), dFdy(vEye)));
#else
  vec3 n = length(vNormal) > 0.0 ? normalize(vNormal) : v;
#endif
  if (dot(n, v) < 0.0) n = -n;  // interpolation may tip a grazing normal over
  // The shade (lighting.glsl: ambient + diffuse) is a perceptual darkening:
  // its weights are set for sRGB-encoded colours, and as a linear factor
  // they would wash pass one out (the bunny's relief, the spread of its
  // grey levels, halved). Decoded, it darkens the linear colour as much as
  // the weights darken an encoded one, while colours mix in linear light
  // (the points' means, the specular light, the supersampling's
  // reduction, the strokes).
  float shade = srgbToLinearFast(max(diffuseShade(uLighting, uLight, n, v), 0.0));
  float spec = specularShade(uLighting, uLight, n, v);
  // The normal's colour is sRGB-encoded like the points' own, so an
  // unlit surface shows 0.5 + 0.5 n in the image.
#if defined(NORMAL_COLOR)
  vec3 albedo = srgbToLinear(0.5 + 0.5 * normalize(mat3(uEyeToWorld) * n));
#else
  vec3 albedo = vColor;
#endif
  outColor = vec4(clamp(albedo * shade + vec3(spec), 0.0, 1.0), 1.0);
  outNormal = vec4(n, 1.0);
  outDepth = vec4(-vEye.z, 0.0, 0.0, 1.0);
  vec3 e1 = length(vE1) > 0.0 ? normalize(vE1 - dot(vE1, n) * n + 1e-12 * n) : vec3(0.0);
  outE1 = vec4(e1, 1.0);
  outCount = vec4(vCount, 0.0, 0.0, 1.0);
}
