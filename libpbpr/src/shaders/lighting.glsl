// Pass one's lighting, shared by the surface and the strokes.
// uLighting: ambient, diffuse, specular, shininess. light: xyz the unit
// direction toward the light in eye space, w 1 for a key light fixed in
// the world, 0 for a headlight (the light at the eye: xyz unused).

// Share of the diffuse weight a surface facing away from the key light
// gets from the opposite side, so the far side of an orbit is not black.
const float kFillShare = 0.3;
// The key light wraps a little past the terminator (n.l = -kWrap), which
// keeps the lit side about as bright as under a headlight.
const float kWrap = 0.3;

vec3 toLight(vec4 light, vec3 toEye) { return light.w > 0.5 ? light.xyz : toEye; }

// Ambient plus diffuse: view-independent under a key light (what the
// strokes take their colour from).
float diffuseShade(vec4 lighting, vec4 light, vec3 n, vec3 toEye) {
  float ndotl = dot(n, toLight(light, toEye));
  float diffuse = light.w > 0.5
                      ? max((ndotl + kWrap) / (1.0 + kWrap), 0.0) + kFillShare * max(-ndotl, 0.0)
                      : max(ndotl, 0.0);
  return lighting.x + lighting.y * diffuse;
}

// Blinn-Phong highlight of the key (or head) light.
float specularShade(vec4 lighting, vec4 light, vec3 n, vec3 toEye) {
  vec3 l = toLight(light, toEye);
  if (dot(n, l) <= 0.0) return 0.0;
  vec3 h = normalize(l + toEye);
  return lighting.z * pow(max(dot(n, h), 0.0), lighting.w);
}
