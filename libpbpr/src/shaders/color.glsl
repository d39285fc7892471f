// The sRGB transfer functions (IEC 61966-2-1), as image/srgb.h has them in
// C++. Shading and blending happen in linear light: colours that arrive
// sRGB-encoded (the points' RGB8) are decoded where they enter, and values
// that must stay perceptual (the strokes' HSV jitter) are encoded first.
// Textures and targets of format GL_SRGB8_ALPHA8 convert in the sampler and
// on writes themselves.
// Past 1 the curve goes on (a shade above 1 brightens as it did encoded).
vec3 srgbToLinear(vec3 c) {
  c = max(c, 0.0);
  return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), greaterThan(c, vec3(0.04045)));
}

// The decode as a cubic (within 0.5% of it from 0.3 to 1, 4% low at
// 0.18, about a level of 8-bit colour): three multiply-adds instead of a
// pow, for a shading factor evaluated per fragment rather than a colour.
float srgbToLinearFast(float c) {
  return c * (c * (c * 0.305306011 + 0.682171111) + 0.012522878);
}

vec3 linearToSrgb(vec3 c) {
  c = clamp(c, 0.0, 1.0);
  return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, greaterThan(c, vec3(0.0031308)));
}
