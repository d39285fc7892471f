#include "passes/downsample_pass.h"

#include <pbpr/error.h>

#include <string>
#include <utility>
#include <vector>

#include "gl/check.h"
#include "gl/state.h"

namespace pbpr {

namespace {
void checkSizes(int fromW, int fromH, int factor, int toW, int toH) {
  if ((factor != 2 && factor != 4) || fromW != toW * factor || fromH != toH * factor) {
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

DownsamplePass::DownsamplePass() = default;

void declareScreenReductions(FrameGraph& graph, const DownsamplePass& downsample, int factor,
                             const FrameResources& res) {
  if (factor == 1) return;
  graph.pass(
      "downsample", [&](Builder& b) { b.read(res.screen).write(res.outputColor); },
      [&downsample, factor, res](const Resources& r) {
        downsample.color(r.get(res.screen).surface, factor, r.get(res.outputColor));
      });
  graph.pass(
      "reduce-aovs", [&](Builder& b) { b.read(res.screen).write(res.outputAovs); },
      [&downsample, factor, res](const Resources& r) {
        downsample.screen(r.get(res.screen), factor, r.get(res.outputAovs));
      },
      true);
}

const gl::Program& DownsamplePass::program(int factor, bool colorOnly) const {
  std::unique_ptr<gl::Program>& p = programs_[factor == 4 ? 1 : 0][colorOnly ? 1 : 0];
  if (!p) {
    std::vector<std::pair<std::string, std::string>> defines{{"FACTOR", std::to_string(factor)}};
    if (colorOnly) defines.emplace_back("COLOR_ONLY", "1");
    p = std::make_unique<gl::Program>(std::vector<gl::ShaderSource>{
        {GL_VERTEX_SHADER, "fullscreen.vert"}, {GL_FRAGMENT_SHADER, "downsample.frag", defines}});
  }
  return *p;
}

void DownsamplePass::screen(const ScreenTargets& from, int factor, ScreenTargets& to) const {
  checkSizes(from.width(), from.height(), factor, to.width(), to.height());
  beginReduction(to.surface);
  const gl::Program& program = this->program(factor, false);
  program.use();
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
    program.set(samplers[i].uniform, static_cast<int>(i));
  }
  gl::bind(empty_);
  gl::drawArrays(GL_TRIANGLES, 0, 3);
  gl::unbindVertexArray();
  gl::apply(gl::PipelineState{});
  PBPR_GL_CHECK("reducing the supersampled screen");
}

void DownsamplePass::color(const gl::Framebuffer& from, int factor, gl::Framebuffer& to) const {
  checkSizes(from.width(), from.height(), factor, to.width(), to.height());
  beginReduction(to);
  const gl::Program& program = this->program(factor, true);
  program.use();
  gl::bindTexture(0, from.color(0));
  program.set("uColor", 0);
  gl::bind(empty_);
  gl::drawArrays(GL_TRIANGLES, 0, 3);
  gl::unbindVertexArray();
  gl::apply(gl::PipelineState{});
  PBPR_GL_CHECK("reducing the supersampled canvas");
}

}  // namespace pbpr
