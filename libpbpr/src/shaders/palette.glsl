// A palette taken from an exemplar image (pbpr/palette.h): a stroke's
// colour, in linear light, pulled toward the palette colour nearest it in
// CIELAB, by uPaletteStrength (0: unchanged, 1: the palette colour).
// With uPaletteKeepValue the palette's colours are first brought to the
// stroke's luminance (CIE Y, so L*), and the nearest of those taken: the
// scan's light and shade stay, and a stroke goes to the hue nearest its own
// at its lightness (a dark red to the palette's red, not to its darkest
// colour).

#define PBPR_MAX_PALETTE 32
uniform int uPaletteSize;  // 0: no palette
uniform float uPaletteStrength;
uniform int uPaletteKeepValue;
uniform vec3 uPalette[PBPR_MAX_PALETTE];     // linear RGB
uniform vec3 uPaletteLab[PBPR_MAX_PALETTE];  // the same in CIELAB (D65)

float paletteLabF(float t) {
  const float d = 6.0 / 29.0;
  return t > d * d * d ? pow(t, 1.0 / 3.0) : t / (3.0 * d * d) + 4.0 / 29.0;
}

// The formulas of palette.cpp's labFromLinear.
vec3 labFromLinear(vec3 c) {
  vec3 xyz = vec3(dot(c, vec3(0.4124564, 0.3575761, 0.1804375)),
                  dot(c, vec3(0.2126729, 0.7151522, 0.0721750)),
                  dot(c, vec3(0.0193339, 0.1191920, 0.9503041)));
  vec3 f = vec3(paletteLabF(xyz.x / 0.95047), paletteLabF(xyz.y), paletteLabF(xyz.z / 1.08883));
  return vec3(116.0 * f.y - 16.0, 500.0 * (f.x - f.y), 200.0 * (f.y - f.z));
}

float luminance(vec3 c) { return dot(c, vec3(0.2126729, 0.7151522, 0.0721750)); }

// `target` with the luminance y: scaled, and where that leaves the gamut
// mixed toward the grey of that luminance until its largest channel is 1.
vec3 withLuminance(vec3 target, float y) {
  float ty = luminance(target);
  vec3 scaled = ty > 1e-6 ? target * (y / ty) : vec3(y);
  float top = max(scaled.r, max(scaled.g, scaled.b));
  if (top <= 1.0) return scaled;
  return mix(vec3(y), scaled, (1.0 - y) / max(top - y, 1e-6));
}

vec3 towardPalette(vec3 linearColour) {
  vec3 lab = labFromLinear(linearColour);
  float y = luminance(linearColour);
  vec3 target = uPalette[0];
  float best = 1e30;
  for (int i = 0; i < uPaletteSize; ++i) {
    vec3 candidate = uPalette[i];
    vec3 candidateLab = uPaletteLab[i];
    if (uPaletteKeepValue != 0) {
      candidate = withLuminance(candidate, y);
      candidateLab = labFromLinear(candidate);
    }
    vec3 d = lab - candidateLab;
    float d2 = dot(d, d);
    if (d2 < best) {
      best = d2;
      target = candidate;
    }
  }
  return mix(linearColour, target, uPaletteStrength);
}
