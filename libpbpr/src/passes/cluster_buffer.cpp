#include "passes/cluster_buffer.h"

#include "gl/state.h"

namespace pbpr {

NearestDepth::NearestDepth(int w, int h) : target(w, h, {GL_R32F}, true) {}

MomentSums::MomentSums(int w, int h)
    : targets(w, h, {GL_RGBA32F, GL_RGBA32F, GL_RGBA32F, GL_RGBA32F}, false) {}

ResolvedBuffer::ResolvedBuffer(int w, int h)
    : targets(w, h, {GL_RGBA32F, GL_RGBA32F, GL_RGBA32F, GL_RGBA32F, GL_RGBA32F}, false) {}

LinkTarget::LinkTarget(int w, int h) : target(w, h, {GL_R32F}, false) {}

ClusterBuffer::ClusterBuffer(int w, int h)
    : width(w), height(h), depth(w, h), moments(w, h), resolved(w, h), links(w, h) {}

ScreenTargets::ScreenTargets(int w, int h, bool withDepth)
    : surface(w, h, {GL_SRGB8_ALPHA8, GL_RGBA16F, GL_R32F, GL_RGBA16F, GL_R32F}, withDepth) {}

void ScreenTargets::beginSurface(const glm::vec4& background) {
  surface.bind();
  gl::PipelineState state;
  state.depthTest = true;
  state.srgbWrites = true;  // the clear too: the background is linear
  gl::apply(state);
  gl::clearColor(static_cast<int>(ScreenTarget::Color), background);
  for (ScreenTarget t :
       {ScreenTarget::Normal, ScreenTarget::Depth, ScreenTarget::E1, ScreenTarget::Count})
    gl::clearColor(static_cast<int>(t), glm::vec4(0.0f));
  gl::clearDepth();
}

}  // namespace pbpr
