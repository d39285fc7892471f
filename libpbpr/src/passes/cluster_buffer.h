#pragma once
// The reduced buffer of E-IBPR and what each step leaves in it.
//
//   visibility  R32F linear eye depth of the nearest point (0: empty), with
//               a depth attachment for the raster path's depth test
//   moments     4 x RGBA32F: sum q (3) + count, sum q q^T (6), sum colour (3)
//   resolved    5 targets: position + own count, normal + variation,
//               e1 + anisotropy, colour + valid, eigenvalues + points

#include <glm/glm.hpp>

#include "gl/objects.h"

namespace pbpr {

struct ClusterBuffer {
  ClusterBuffer(int w, int h);

  int width;
  int height;
  gl::Framebuffer visibility;
  gl::Framebuffer moments;
  gl::Framebuffer resolved;
  gl::Framebuffer links;     ///< R32F topology bits of each pixel (topology.frag)
  gl::VertexArray meshGrid;  ///< no attributes; its element buffer: 2 triangles per 2 x 2 block
  gl::Buffer meshIndices;
  GLsizei meshIndexCount = 0;
};

/// The screen-resolution targets of the surface pass: colour (RGBA8),
/// normal (RGBA16F), depth (R32F), e1 (RGBA16F), count (R32F) and depth.
struct ScreenTargets {
  ScreenTargets(int w, int h);
  /// Binds the targets and clears them for a surface: colour to the
  /// background, the AOVs to 0, depth to far; depth test on, no blending.
  void beginSurface(const glm::vec3& background);
  gl::Framebuffer surface;
};

/// What the point passes need about the frame.
struct AccumulationParams {
  glm::mat4 view{1.0f};
  glm::mat4 projection{1.0f};
  float gamma = 0.0f;
  glm::vec3 materialColor{0.8f};
};

}  // namespace pbpr
