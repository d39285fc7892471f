#include "passes/point_accumulation.h"

#include <pbpr/error.h>

#include <algorithm>
#include <string>

#include "gl/check.h"
#include "gl/state.h"

namespace pbpr {

void declarePointPasses(FrameGraph& graph, PointAccumulation& accumulate, const FrameSetup& setup,
                        const FrameResources& res) {
  // The view, the buffer's projection and the whole image's buffer, gamma,
  // the material colour, and whether to sum the file's normals.
  const AccumulationParams ap{
      setup.view,       setup.bufferProjection, setup.frameBuffer,
      setup.plan.gamma, setup.shading.material, setup.settings.normals == NormalMode::File};
  graph.pass(
      "visibility", [&](Builder& b) { b.read(res.points, res.selection).write(res.depth); },
      [&accumulate, ap, res](const Resources& r) {
        accumulate.visibility({r.get(res.points), r.get(res.selection), ap}, r.get(res.depth));
      });
  graph.pass(
      "moments",
      [&](Builder& b) { b.read(res.points, res.selection, res.depth).write(res.moments); },
      [&accumulate, ap, res](const Resources& r) {
        accumulate.moments({r.get(res.points), r.get(res.selection), ap}, r.get(res.depth),
                           r.get(res.moments));
      });
}

RasterPointAccumulation::RasterPointAccumulation()
    : visibility_({{GL_VERTEX_SHADER, "visibility.vert"}, {GL_FRAGMENT_SHADER, "visibility.frag"}}),
      moments_({{GL_VERTEX_SHADER, "moments.vert", {}, 330, {"color.glsl"}},
                {GL_FRAGMENT_SHADER, "moments.frag", {}, 330, {"common.glsl"}}},
               {"FILE_NORMALS"}) {
  moments_.get(0);  // at once: a shader error shows on construction
}

void RasterPointAccumulation::visibility(const PointInput& in, NearestDepth& depth) {
  const AccumulationParams& params = in.params;
  // The nearest linear depth per buffer pixel, by the depth test.
  depth.target.bind();
  gl::clearColor(0, glm::vec4(0.0f));
  gl::clearDepth();
  gl::PipelineState nearest;
  nearest.depthTest = true;
  gl::apply(nearest);
  visibility_.use();
  visibility_.set("uView", params.view);
  visibility_.set("uProjection", params.projection);
  in.cloud.bind();
  covered_.begin();
  gl::drawPointRanges(in.selection.first, in.selection.count);
  covered_.end();
  gl::apply(gl::PipelineState{});
  gl::unbindVertexArray();
  depth.inStorage = false;
  PBPR_GL_CHECK("the visibility pass");
}

void RasterPointAccumulation::moments(const PointInput& in, const NearestDepth& depth,
                                      MomentSums& moments) {
  const AccumulationParams& params = in.params;
  // Additive float blending of every point within gamma of the nearest.
  moments.targets.bind();
  for (std::size_t i = 0; i < kMomentTargets; ++i)
    gl::clearColor(static_cast<int>(i), glm::vec4(0.0f));
  gl::PipelineState sums;
  sums.blend = gl::Blend::Additive;
  gl::apply(sums);
  const gl::Program& program = moments_.get(params.fileNormals ? 1u : 0u);
  program.use();
  program.set("uView", params.view);
  program.set("uProjection", params.projection);
  program.set("uHasColor", in.cloud.hasColor() ? 1 : 0);
  program.set("uMaterial", params.materialColor);
  program.set("uGamma", params.gamma);
  program.set("uBufferSize", glm::vec2(moments.targets.width(), moments.targets.height()));
  program.set("uPixelRay", pixelRay(params.projection));
  gl::bindTexture(0, depth.target.color(0));
  program.set("uVisible", 0);
  in.cloud.bind();
  gl::drawPointRanges(in.selection.first, in.selection.count);
  gl::apply(gl::PipelineState{});
  gl::unbindVertexArray();
  moments.inStorage = false;
  PBPR_GL_CHECK("the moments pass");
}

namespace {
gl::ShaderSource computeStage(const char* file) {
  return {GL_COMPUTE_SHADER, file, {}, 430, {"common.glsl", "color.glsl", "point_compute.glsl"}};
}
constexpr std::size_t kMomentsPerPixel = PBPR_MOMENTS_PER_PIXEL;
constexpr std::uint32_t kGroup = 256;  // local_size_x of point_compute.glsl
constexpr std::size_t kPositionBytes = 12;

std::string bytesText(std::int64_t b) {
  return std::to_string(b) + " bytes (" + std::to_string(b >> 20) + " MiB)";
}

/// A storage buffer of `bytes`, allocated when it is missing or of another size.
void ensureStorage(gl::Buffer& buffer, std::size_t bytes) {
  if (buffer.id() != 0 && buffer.size() == bytes) return;
  buffer = gl::Buffer();
  buffer.setData(GL_SHADER_STORAGE_BUFFER, nullptr, bytes, GL_DYNAMIC_COPY);
}
}  // namespace

ComputePointAccumulation::ComputePointAccumulation()
    : limits_(gl::queryLimits(true)),
      visibility_({computeStage("visibility.comp")}),
      moments_({computeStage("moments.comp")}, {"FILE_NORMALS"}) {
  moments_.get(0);
  const std::int64_t unit = 4 * limits_.storageOffsetAlignment;  // points a window starts on
  if (limits_.maxStorageBlockBytes < unit * static_cast<std::int64_t>(kPositionBytes)) {
    throw Error("the compute point path cannot bind points: GL_MAX_SHADER_STORAGE_BLOCK_SIZE is " +
                bytesText(limits_.maxStorageBlockBytes) + " (use --point-path raster)");
  }
  covered_.setData(GL_SHADER_STORAGE_BUFFER, nullptr, 4, GL_DYNAMIC_COPY);
}

std::size_t ComputePointAccumulation::momentBytes(int pixels) const {
  const std::int64_t bytes =
      static_cast<std::int64_t>(pixels) * 4 * static_cast<std::int64_t>(kMomentsPerPixel);
  if (bytes > limits_.maxStorageBlockBytes) {
    throw Error("the compute point path needs " + bytesText(bytes) + " of moments for " +
                std::to_string(pixels) + " buffer pixels; GL_MAX_SHADER_STORAGE_BLOCK_SIZE is " +
                bytesText(limits_.maxStorageBlockBytes) +
                " (raise -s, render smaller, or use --point-path raster)");
  }
  return static_cast<std::size_t>(bytes);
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
                                          std::size_t index) const {
  gl::bindStorageRange(slot(StorageSlot::Positions), cloud.positions(), w.base * kPositionBytes,
                       w.count * kPositionBytes);
  if (cloud.hasColor()) {
    const std::size_t offset = w.base * 3;
    const std::size_t bytes = std::min((w.count * 3 + 3) / 4 * 4, cloud.colors().size() - offset);
    gl::bindStorageRange(slot(StorageSlot::Colors), cloud.colors(), offset, bytes);
  } else {
    // Unread; GL wants something bound.
    gl::bindStorageRange(slot(StorageSlot::Colors), cloud.positions(), 0, 16);
  }
  if (cloud.hasNormals()) {
    gl::bindStorageRange(slot(StorageSlot::Normals), cloud.normals(), w.base * kPositionBytes,
                         w.count * kPositionBytes);
  } else {
    gl::bindStorageRange(slot(StorageSlot::Normals), cloud.positions(), 0, 16);  // unread
  }
  gl::bindStorage(slot(StorageSlot::Ranges), tables_[index]);
}

void ComputePointAccumulation::runOverWindows(const gl::Program& p, const GpuPointCloud& cloud) {
  for (std::size_t k = 0; k < windows_.size(); ++k) {
    bindWindow(cloud, windows_[k], k);
    p.set("uRangeCount", windows_[k].ranges);
    p.set("uThreadCount", static_cast<std::uint32_t>(windows_[k].threads));
    submissions_ += gl::dispatch1D(p, "uThreadBase", windows_[k].threads, kGroup, limits_);
  }
  gl::storageBarrier();
}

void ComputePointAccumulation::visibility(const PointInput& in, NearestDepth& depth) {
  const AccumulationParams& params = in.params;
  const int w = depth.target.width();
  const int h = depth.target.height();
  const auto pixels = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  ensureStorage(depth.words, pixels * 4);
  ensureStorage(depth.counts, pixels * 4);
  ensureStorage(depth.maxCount, 4);
  gl::clearStorage(depth.words, 0xffffffffu);
  for (const gl::Buffer* b : {&depth.counts, &depth.maxCount, &covered_}) gl::clearStorage(*b, 0);
  gl::bindStorage(slot(StorageSlot::Depths), depth.words);
  gl::bindStorage(slot(StorageSlot::Counts), depth.counts);
  gl::bindStorage(slot(StorageSlot::MaxCount), depth.maxCount);
  gl::bindStorage(slot(StorageSlot::Covered), covered_);

  windows_ = windowsFor(in.cloud, in.selection);
  if (tables_.size() < windows_.size()) tables_.resize(windows_.size());
  for (std::size_t k = 0; k < windows_.size(); ++k) {
    tables_[k].setData(GL_SHADER_STORAGE_BUFFER, windows_[k].table.data(),
                       windows_[k].table.size() * 4, GL_STREAM_DRAW);
  }
  submissions_ = 0;
  visibility_.use();
  visibility_.set("uView", params.view);
  visibility_.set("uProjection", params.projection);
  visibility_.set("uBufferSize", glm::ivec2(w, h));
  runOverWindows(visibility_, in.cloud);
  depth.inStorage = true;
  PBPR_GL_CHECK("the compute visibility pass");
}

void ComputePointAccumulation::moments(const PointInput& in, const NearestDepth& depth,
                                       MomentSums& moments) {
  const AccumulationParams& params = in.params;
  const int w = depth.target.width();
  const int h = depth.target.height();
  ensureStorage(moments.sums, momentBytes(w * h));
  gl::clearStorage(moments.sums, 0);
  gl::bindStorage(slot(StorageSlot::Depths), depth.words);
  gl::bindStorage(slot(StorageSlot::Counts), depth.counts);
  gl::bindStorage(slot(StorageSlot::MaxCount), depth.maxCount);
  gl::bindStorage(slot(StorageSlot::Moments), moments.sums);
  gl::bindStorage(slot(StorageSlot::Covered), covered_);

  const glm::vec2 footprint(2.0f / (params.projection[0][0] * static_cast<float>(w)),
                            2.0f / (params.projection[1][1] * static_cast<float>(h)));
  const gl::Program& program = moments_.get(params.fileNormals && in.cloud.hasNormals() ? 1u : 0u);
  program.use();
  program.set("uView", params.view);
  program.set("uProjection", params.projection);
  program.set("uBufferSize", glm::ivec2(w, h));
  program.set("uGamma", params.gamma);
  program.set("uFootprintPerDepth", footprint);
  program.set("uFrameBufferSize",
              params.frameBufferSize.x > 0.0f ? params.frameBufferSize : glm::vec2(w, h));
  program.set("uPixelRay", pixelRay(params.projection));
  program.set("uHasColor", in.cloud.hasColor() ? 1 : 0);
  program.set("uMaterial", params.materialColor);
  runOverWindows(program, in.cloud);
  moments.inStorage = true;
  PBPR_GL_CHECK("the compute moments pass");
}

bool ComputePointAccumulation::coveredAny() const {
  return gl::readWords(covered_, 1)[0] > 0;
}

}  // namespace pbpr
