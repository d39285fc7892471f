#include "passes/downsample_pass.h"

#include <pbpr/error.h>

#include <string>

#include "gl/check.h"
#include "gl/state.h"

namespace pbpr {

namespace {
void checkSizes(int fromW, int fromH, int factor, int toW, int toH) {
  if (factor < 1 || fromW != toW * factor || fromH != toH * factor) {
    throw Error("downsample: " + std::to_string(fromW) + " x " + std::to_string(fromH) +
                " is not " + std::to_string(factor) + " x " + std::to_string(toW) + " x " +
                std::to_string(toH));
  }
}

// The reduction draws every output pixel once, without depth or blending;
// sRGB writes on, so that the linear average is encoded.
void beginReduction(const gl::Framebuffer& to) {
  to.bind();
  gl::PipelineState state;
  state.srgbWrites = true;
  gl::apply(state);
}
}  // namespace

DownsamplePass::DownsamplePass()
    : screen_({{GL_VERTEX_SHADER, "fullscreen.vert"}, {GL_FRAGMENT_SHADER, "downsample.frag"}}),
      color_({{GL_VERTEX_SHADER, "fullscreen.vert"},
              {GL_FRAGMENT_SHADER, "downsample.frag", {{"COLOR_ONLY", "1"}}}}) {}

void DownsamplePass::screen(const ScreenTargets& from, int factor, ScreenTargets& to) const {
  checkSizes(from.width(), from.height(), factor, to.width(), to.height());
  beginReduction(to.surface);
  screen_.use();
  const struct {
    const char* uniform;
    ScreenTarget target;
  } samplers[] = {{"uColor", ScreenTarget::Color},
                  {"uNormal", ScreenTarget::Normal},
                  {"uDepth", ScreenTarget::Depth},
                  {"uE1", ScreenTarget::E1},
                  {"uCount", ScreenTarget::Count}};
  for (unsigned i = 0; i < 5; ++i) {
    gl::bindTexture(i, from[samplers[i].target]);
    screen_.set(samplers[i].uniform, static_cast<int>(i));
  }
  screen_.set("uFactor", factor);
  gl::bind(empty_);
  gl::drawArrays(GL_TRIANGLES, 0, 3);
  gl::unbindVertexArray();
  gl::apply(gl::PipelineState{});
  PBPR_GL_CHECK("reducing the supersampled screen");
}

void DownsamplePass::color(const gl::Framebuffer& from, int factor, gl::Framebuffer& to) const {
  checkSizes(from.width(), from.height(), factor, to.width(), to.height());
  beginReduction(to);
  color_.use();
  gl::bindTexture(0, from.color(0));
  color_.set("uColor", 0);
  color_.set("uFactor", factor);
  gl::bind(empty_);
  gl::drawArrays(GL_TRIANGLES, 0, 3);
  gl::unbindVertexArray();
  gl::apply(gl::PipelineState{});
  PBPR_GL_CHECK("reducing the supersampled canvas");
}

}  // namespace pbpr
