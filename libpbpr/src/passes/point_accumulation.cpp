#include "passes/point_accumulation.h"
#include "gl/state.h"

#include <pbpr/error.h>

#include <algorithm>
#include <string>

#include "gl/check.h"

namespace pbpr {

RasterPointAccumulation::RasterPointAccumulation()
    : visibility_({{GL_VERTEX_SHADER, "visibility.vert"}, {GL_FRAGMENT_SHADER, "visibility.frag"}}),
      moments_({{GL_VERTEX_SHADER, "moments.vert"},
                {GL_FRAGMENT_SHADER, "moments.frag", {}, 330, {"common.glsl"}}}) {}

void RasterPointAccumulation::run(const GpuPointCloud& cloud, const PointSelection& selection,
                            const AccumulationParams& params, ClusterBuffer& buffer,
                            const PassMark& mark) {
  // 1. Visibility: nearest linear depth per buffer pixel.
  buffer.visibility.bind();
  gl::clearColor(0, glm::vec4(0.0f));
  gl::clearDepth();
  gl::PipelineState nearest;
  nearest.depthTest = true;
  gl::apply(nearest);
  visibility_.use();
  visibility_.set("uView", params.view);
  visibility_.set("uProjection", params.projection);
  cloud.bind();
  covered_.begin();
  gl::drawPointRanges(selection.first, selection.count);
  covered_.end();
  PBPR_GL_CHECK("the visibility pass");
  mark("visibility");

  // 2. Moments: additive float blending of every point within gamma.
  buffer.moments.bind();
  for (int i = 0; i < 4; ++i) gl::clearColor(i, glm::vec4(0.0f));
  gl::PipelineState sums;
  sums.blend = gl::Blend::Additive;
  gl::apply(sums);
  moments_.use();
  moments_.set("uView", params.view);
  moments_.set("uProjection", params.projection);
  moments_.set("uHasColor", cloud.hasColor() ? 1 : 0);
  moments_.set("uMaterial", params.materialColor);
  moments_.set("uGamma", params.gamma);
  moments_.set("uBufferSize", glm::vec2(buffer.width, buffer.height));
  moments_.set("uProjScale", glm::vec2(params.projection[0][0], params.projection[1][1]));
  gl::bindTexture(0, buffer.visibility.color(0));
  moments_.set("uVisible", 0);
  cloud.bind();
  gl::drawPointRanges(selection.first, selection.count);
  gl::apply(gl::PipelineState{});
  gl::unbindVertexArray();
  PBPR_GL_CHECK("the moments pass");
  mark("moments");
}

namespace {
gl::ShaderSource computeStage(const char* file) {
  return {GL_COMPUTE_SHADER, file, {}, 430, {"common.glsl", "point_compute.glsl"}};
}
constexpr int kMomentsPerPixel = 13;
constexpr std::uint32_t kGroup = 256;  // local_size_x of point_compute.glsl
constexpr std::size_t kPositionBytes = 12;

std::string bytesText(std::int64_t b) {
  return std::to_string(b) + " bytes (" + std::to_string(b >> 20) + " MiB)";
}
}  // namespace

ComputePointAccumulation::ComputePointAccumulation()
    : limits_(gl::queryLimits(true)),
      visibility_({computeStage("visibility.comp")}),
      moments_({computeStage("moments.comp")}) {
  const std::int64_t unit = 4 * limits_.storageOffsetAlignment;  // points a window starts on
  if (limits_.maxStorageBlockBytes < unit * static_cast<std::int64_t>(kPositionBytes)) {
    throw Error("the compute point path cannot bind points: GL_MAX_SHADER_STORAGE_BLOCK_SIZE is " +
                bytesText(limits_.maxStorageBlockBytes) + " (use --point-path raster)");
  }
}

void ComputePointAccumulation::resize(int pixels) {
  if (pixels == pixels_) return;
  const std::int64_t momentBytes = static_cast<std::int64_t>(pixels) * 4 * kMomentsPerPixel;
  if (momentBytes > limits_.maxStorageBlockBytes) {
    throw Error("the compute point path needs " + bytesText(momentBytes) + " of moments for " +
                std::to_string(pixels) + " buffer pixels; GL_MAX_SHADER_STORAGE_BLOCK_SIZE is " +
                bytesText(limits_.maxStorageBlockBytes) +
                " (raise -s, render smaller, or use --point-path raster)");
  }
  depths_.setData(GL_SHADER_STORAGE_BUFFER, nullptr, static_cast<std::size_t>(pixels) * 4,
                  GL_DYNAMIC_COPY);
  counts_.setData(GL_SHADER_STORAGE_BUFFER, nullptr, static_cast<std::size_t>(pixels) * 4,
                  GL_DYNAMIC_COPY);
  maxCount_.setData(GL_SHADER_STORAGE_BUFFER, nullptr, 4, GL_DYNAMIC_COPY);
  covered_.setData(GL_SHADER_STORAGE_BUFFER, nullptr, 4, GL_DYNAMIC_COPY);
  momentSums_.setData(GL_SHADER_STORAGE_BUFFER, nullptr, static_cast<std::size_t>(momentBytes),
                      GL_DYNAMIC_COPY);
  pixels_ = pixels;
}

std::vector<ComputePointAccumulation::Window> ComputePointAccumulation::windowsFor(
    const GpuPointCloud& cloud, const PointSelection& selection) const {
  // A window is as many points as one storage block holds, starting on a
  // point whose position and colour offsets both meet the offset alignment
  // (12 and 3 bytes a point: a multiple of 4 x alignment points does).
  const auto n = static_cast<std::size_t>(cloud.count());
  const auto unit = static_cast<std::size_t>(4 * limits_.storageOffsetAlignment);
  std::size_t span = static_cast<std::size_t>(limits_.maxStorageBlockBytes) / kPositionBytes;
  if (span < n) span = span / unit * unit;
  span = std::max<std::size_t>(span, unit);
  std::vector<Window> windows;
  std::size_t r = 0;
  std::uint32_t done = 0;  // points of range r already placed
  for (std::size_t base = 0; base < n && r < selection.first.size(); base += span) {
    Window w;
    w.base = base;
    w.count = std::min(span, n - base);
    const std::size_t end = base + w.count;
    while (r < selection.first.size()) {
      const std::size_t start = static_cast<std::size_t>(selection.first[r]) + done;
      const std::size_t stop = static_cast<std::size_t>(selection.first[r]) + selection.count[r];
      if (start >= end) break;
      const std::size_t take = std::min(stop, end) - start;
      w.table.push_back(static_cast<std::uint32_t>(start - base));
      w.table.push_back(static_cast<std::uint32_t>(w.threads));
      w.threads += take;
      if (start + take == stop) {
        ++r;
        done = 0;
      } else {
        done += static_cast<std::uint32_t>(take);
      }
    }
    if (w.threads == 0) continue;
    // Then, per work group, the range of its first invocation (and one past
    // the last group): an invocation searches only the ranges its group
    // spans, mostly one, instead of all of them.
    w.ranges = static_cast<std::uint32_t>(w.table.size() / 2);
    const std::uint64_t groups = (w.threads + kGroup - 1) / kGroup;
    std::uint32_t j = 0;
    for (std::uint64_t g = 0; g <= groups; ++g) {
      const std::uint64_t t = std::min<std::uint64_t>(g * kGroup, w.threads - 1);
      while (j + 1 < w.ranges && w.table[2 * (j + 1) + 1] <= t) ++j;
      w.table.push_back(j);
    }
    windows.push_back(std::move(w));
  }
  return windows;
}

void ComputePointAccumulation::bindWindow(const GpuPointCloud& cloud, const Window& w,
                                    std::size_t index) {
  gl::bindStorageRange(0, cloud.positions(), w.base * kPositionBytes, w.count * kPositionBytes);
  if (cloud.hasColor()) {
    const std::size_t offset = w.base * 3;
    const std::size_t bytes = std::min((w.count * 3 + 3) / 4 * 4, cloud.colors().size() - offset);
    gl::bindStorageRange(1, cloud.colors(), offset, bytes);
  } else {
    gl::bindStorageRange(1, cloud.positions(), 0, 16);  // unread; GL wants something bound
  }
  gl::bindStorage(6, tables_[index]);
}

void ComputePointAccumulation::run(const GpuPointCloud& cloud, const PointSelection& selection,
                             const AccumulationParams& params, ClusterBuffer& buffer,
                             const PassMark& mark) {
  const int pixels = buffer.width * buffer.height;
  resize(pixels);
  gl::clearStorage(depths_, 0xffffffffu);
  for (const gl::Buffer* b : {&counts_, &maxCount_, &momentSums_, &covered_})
    gl::clearStorage(*b, 0);
  gl::bindStorage(2, depths_);
  gl::bindStorage(3, counts_);
  gl::bindStorage(4, maxCount_);
  gl::bindStorage(5, momentSums_);
  gl::bindStorage(7, covered_);

  const std::vector<Window> windows = windowsFor(cloud, selection);
  if (tables_.size() < windows.size()) tables_.resize(windows.size());
  for (std::size_t k = 0; k < windows.size(); ++k) {
    tables_[k].setData(GL_SHADER_STORAGE_BUFFER, windows[k].table.data(),
                       windows[k].table.size() * 4, GL_STREAM_DRAW);
  }

  const glm::ivec2 size(buffer.width, buffer.height);
  const glm::vec2 footprint(2.0f / (params.projection[0][0] * static_cast<float>(buffer.width)),
                            2.0f / (params.projection[1][1] * static_cast<float>(buffer.height)));
  submissions_ = 0;
  auto runOver = [&](const gl::Program& p) {
    for (std::size_t k = 0; k < windows.size(); ++k) {
      bindWindow(cloud, windows[k], k);
      p.set("uRangeCount", windows[k].ranges);
      p.set("uThreadCount", static_cast<std::uint32_t>(windows[k].threads));
      submissions_ += gl::dispatch1D(p, "uThreadBase", windows[k].threads, kGroup, limits_);
    }
    gl::storageBarrier();
  };

  // 1. Visibility.
  visibility_.use();
  visibility_.set("uView", params.view);
  visibility_.set("uProjection", params.projection);
  visibility_.set("uBufferSize", size);
  runOver(visibility_);
  PBPR_GL_CHECK("the compute visibility pass");
  mark("visibility");

  // 2. Moments, left in storage for the resolve.
  moments_.use();
  moments_.set("uView", params.view);
  moments_.set("uProjection", params.projection);
  moments_.set("uBufferSize", size);
  moments_.set("uGamma", params.gamma);
  moments_.set("uFootprintPerDepth", footprint);
  moments_.set("uProjScale", glm::vec2(params.projection[0][0], params.projection[1][1]));
  moments_.set("uHasColor", cloud.hasColor() ? 1 : 0);
  moments_.set("uMaterial", params.materialColor);
  runOver(moments_);
  PBPR_GL_CHECK("the compute moments pass");
  mark("moments");
}

bool ComputePointAccumulation::coveredAny() const {
  return gl::readWords(covered_, 1)[0] > 0;
}

}  // namespace pbpr
