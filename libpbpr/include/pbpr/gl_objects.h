#pragma once
// How many OpenGL objects the library holds now: a leak check for long runs
// (pbpr-bench --soak). Every GL object the library makes goes through one
// wrapper of its GL layer, which counts it when it creates or adopts it and
// uncounts it when it deletes or releases it. Counting touches no context.

namespace pbpr {

/// Live GL objects of each kind, all contexts together.
struct GlObjectCounts {
  long textures = 0;
  long buffers = 0;
  long framebuffers = 0;
  long renderbuffers = 0;
  long programs = 0;
  long vertexArrays = 0;
  long queries = 0;

  long total() const {
    return textures + buffers + framebuffers + renderbuffers + programs + vertexArrays + queries;
  }
};

/// The objects the library's GL wrappers hold at this moment.
GlObjectCounts liveGlObjects();

}  // namespace pbpr
