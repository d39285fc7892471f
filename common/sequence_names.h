#pragma once
// The file names of a rendered sequence's frames, shared by pbpr-batch
// turntable and path and by the Python module's Renderer.render_path, so
// that a folder of frames from either reads the same: frame_0000.png,
// depth_0000.tiff, ...

#include <cstdio>
#include <string>

namespace pbpr::app {

/// PREFIX_NNNN.EXT: `frame` with at least four digits; `ext` with its dot.
inline std::string sequenceFileName(const char* prefix, int frame, const char* ext) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s_%04d%s", prefix, frame, ext);
  return buf;
}

/// A colour frame's name: frame_0000.png.
inline std::string sequenceFrameName(int frame) {
  return sequenceFileName("frame", frame, ".png");
}

}  // namespace pbpr::app
