#include "passes/cluster_buffer.h"

#include "gl/state.h"

namespace pbpr {

NearestDepth::NearestDepth(int w, int h) : target(w, h, {GL_R32F}, true) {}

MomentSums::MomentSums(int w, int h)
    : targets(w, h, {GL_RGBA32F, GL_RGBA32F, GL_RGBA32F, GL_RGBA32F}, false) {}

ResolvedBuffer::ResolvedBuffer(int w, int h)
    : targets(w, h, {GL_RGBA32F, GL_RGBA32F, GL_RGBA32F, GL_RGBA32F, GL_RGBA32F}, false) {}

LinkTarget::LinkTarget(int w, int h) : target(w, h, {GL_R32F}, false) {}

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

template <>
std::unique_ptr<ScreenTargets> makeTarget(const TargetDesc& d) {
  return std::make_unique<ScreenTargets>(d.size.x, d.size.y, d.depth);
}

namespace {
void addBuffer(const gl::Buffer& b, std::vector<gl::ObjectName>& out) {
  if (b.id() != 0) out.push_back({gl::ObjectKind::Buffer, b.id()});
}
}  // namespace

void listGlNames(const NearestDepth& r, std::vector<gl::ObjectName>& out) {
  listGlNames(r.target, out);
  for (const gl::Buffer* b : {&r.words, &r.counts, &r.maxCount}) addBuffer(*b, out);
}
void listGlNames(const MomentSums& r, std::vector<gl::ObjectName>& out) {
  listGlNames(r.targets, out);
  addBuffer(r.sums, out);
}
void listGlNames(const ResolvedBuffer& r, std::vector<gl::ObjectName>& out) {
  listGlNames(r.targets, out);
}
void listGlNames(const LinkTarget& r, std::vector<gl::ObjectName>& out) {
  listGlNames(r.target, out);
}
void listGlNames(const ScreenTargets& r, std::vector<gl::ObjectName>& out) {
  listGlNames(r.surface, out);
}

}  // namespace pbpr
