#include "passes/cluster_buffer.h"

namespace pbpr {

ClusterBuffer::ClusterBuffer(int w, int h)
    : width(w),
      height(h),
      visibility(w, h, {GL_R32F}, true),
      moments(w, h, {GL_RGBA32F, GL_RGBA32F, GL_RGBA32F, GL_RGBA32F}, false),
      resolved(w, h, {GL_RGBA32F, GL_RGBA32F, GL_RGBA32F, GL_RGBA32F, GL_RGBA32F}, false) {}

ScreenTargets::ScreenTargets(int w, int h)
    : surface(w, h, {GL_RGBA8, GL_RGBA16F, GL_R32F, GL_RGBA16F, GL_R32F}, true) {}

}  // namespace pbpr
