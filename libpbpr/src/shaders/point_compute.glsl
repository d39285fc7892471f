// Shared by the compute point passes: the points (the vertex buffers bound
// as storage buffers), the per-pixel storage of the buffer, and the
// projection of a point to its buffer pixel, matching what GL_POINTS of
// size 1 rasterize to.
layout(local_size_x = 256) in;

layout(std430, binding = PBPR_STORAGE_POSITIONS) readonly buffer Positions { float positions[]; };
layout(std430, binding = PBPR_STORAGE_COLORS) readonly buffer Colours { uint colours[]; };  // RGB8 packed, 3 bytes a point
layout(std430, binding = PBPR_STORAGE_DEPTHS) buffer Depths { uint depths[]; };             // float bits of eye depth; ~0u empty
layout(std430, binding = PBPR_STORAGE_COUNTS) buffer Counts { uint counts[]; };             // every point per pixel (a bound)
layout(std430, binding = PBPR_STORAGE_MAX_COUNT) buffer MaxCount { uint maxCount; };
layout(std430, binding = PBPR_STORAGE_MOMENTS) buffer Moments { int moments[]; };            // PBPR_MOMENTS_PER_PIXEL a pixel
layout(std430, binding = PBPR_STORAGE_NORMALS) readonly buffer Normals { float normals[]; };  // the file's, 3 floats a point
// The selected points of the bound span: uRangeCount (start, running
// total) pairs, then for each work group the range of its first invocation
// (and one entry past the last group).
layout(std430, binding = PBPR_STORAGE_RANGES) readonly buffer Ranges { uint ranges[]; };
layout(std430, binding = PBPR_STORAGE_COVERED) buffer Covered { uint coveredPixels; };       // pixels reached (the guard)

uniform mat4 uView;
uniform mat4 uProjection;
uniform ivec2 uBufferSize;
uniform uint uThreadBase;   // first invocation of this dispatch (dispatches split at the limit)
uniform uint uThreadCount;  // selected points in the bound span
uniform uint uRangeCount;

const uint kEmpty = 0xffffffffu;
const int kMomentsPerPixel = PBPR_MOMENTS_PER_PIXEL;

// The point (index into the bound span) this invocation handles; false
// past the end. The range is found by binary search over the running
// totals, among the ranges this invocation's work group spans.
bool selectedPoint(out uint i) {
  uint t = uThreadBase + gl_GlobalInvocationID.x;
  if (t >= uThreadCount) return false;
  uint group = t / gl_WorkGroupSize.x;
  uint lo = ranges[2u * uRangeCount + group];
  uint hi = ranges[2u * uRangeCount + group + 1u];
  while (lo < hi) {
    uint mid = (lo + hi + 1u) >> 1u;
    if (ranges[2u * mid + 1u] <= t) lo = mid; else hi = mid - 1u;
  }
  i = ranges[2u * lo] + (t - ranges[2u * lo + 1u]);
  return true;
}

// Eye position and pixel index of point i; false when it is clipped.
bool projectPoint(uint i, out vec3 eye, out int pixel) {
  vec3 p = vec3(positions[3u * i], positions[3u * i + 1u], positions[3u * i + 2u]);
  eye = (uView * vec4(p, 1.0)).xyz;
  vec4 clip = uProjection * vec4(eye, 1.0);
  if (clip.w <= 0.0) return false;
  vec3 ndc = clip.xyz / clip.w;
  if (any(lessThan(ndc, vec3(-1.0))) || any(greaterThan(ndc, vec3(1.0)))) return false;
  ivec2 px = ivec2(floor((ndc.xy * 0.5 + 0.5) * vec2(uBufferSize)));
  px = clamp(px, ivec2(0), uBufferSize - 1);
  pixel = px.y * uBufferSize.x + px.x;
  return true;
}

