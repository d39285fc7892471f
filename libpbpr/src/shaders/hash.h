// The strokes' hashes, one text for GLSL and C++: the stroke stages include
// it (before stroke_common.glsl) and painterly/strokes.cpp includes it with
// `uint` as std::uint32_t, so the painting order the CPU sorts and the
// jitter the GPU draws come from the same function.
#ifndef PBPR_SHADER_HASH_H
#define PBPR_SHADER_HASH_H

// lowbias32 (Chris Wellons): a well-mixed 32-bit integer hash.
uint hash32(uint x) {
  x ^= x >> 16u;
  x *= 0x7feb352du;
  x ^= x >> 15u;
  x *= 0x846ca68bu;
  x ^= x >> 16u;
  return x;
}
uint strokeHash(uint id, uint seed, uint layer) {
  return hash32(id ^ hash32(seed * 0x9e3779b9u + layer * 0x85ebca6bu));
}

#endif
