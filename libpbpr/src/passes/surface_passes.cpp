#include "passes/surface_passes.h"

#include <algorithm>
#include <vector>

#include "gl/check.h"
#include "gl/compute.h"
#include "gl/state.h"

namespace pbpr {

namespace {
glm::vec2 bufferSize(const ResolvedBuffer& r) {
  return glm::vec2(r.targets.width(), r.targets.height());
}
glm::ivec2 bufferPixels(const ResolvedBuffer& r) {
  return glm::ivec2(r.targets.width(), r.targets.height());
}
}  // namespace

namespace {
// The resolve's switches: the neighbourhood and the normals' source.
constexpr unsigned kAdaptive = 1u;
constexpr unsigned kAverageNormals = 2u;
constexpr unsigned kFileNormals = 4u;
const std::vector<std::string> kResolveSwitches{"ADAPTIVE", "AVERAGE_NORMALS", "FILE_NORMALS"};

std::vector<gl::ShaderSource> resolveStages(bool storage) {
  const int version = storage ? 430 : 330;
  std::vector<std::pair<std::string, std::string>> defines;
  if (storage) defines.emplace_back("STORAGE_MOMENTS", "1");
  return {{GL_VERTEX_SHADER, "fullscreen.vert", {}, version},
          {GL_FRAGMENT_SHADER, "resolve.frag", defines, version, {"common.glsl"}}};
}
}  // namespace

PcaResolvePass::PcaResolvePass()
    : textures_(resolveStages(false), kResolveSwitches),
      storage_(resolveStages(true), kResolveSwitches) {
  textures_.get(0);  // the baseline's, at once: a shader error shows on construction
}

void PcaResolvePass::execute(const NearestDepth& depth, const MomentSums& moments,
                             const ResolveParams& params, ResolvedBuffer& resolved) const {
  const bool storage = moments.inStorage;
  resolved.targets.bind();
  gl::apply(gl::PipelineState{});
  const bool adaptive = params.neighbourhood <= 0;
  const unsigned variant = (adaptive ? kAdaptive : 0u) |
                           (params.normals == NormalMode::Average ? kAverageNormals : 0u) |
                           (params.normals == NormalMode::File ? kFileNormals : 0u);
  const gl::Program& program = (storage ? storage_ : textures_).get(variant);
  program.use();
  const glm::vec2 size = bufferSize(resolved);
  if (storage) {
    gl::bindStorage(slot(StorageSlot::Depths), depth.words);
    gl::bindStorage(slot(StorageSlot::MaxCount), depth.maxCount);
    gl::bindStorage(slot(StorageSlot::Moments), moments.sums);
    program.set("uFootprintPerDepth", glm::vec2(2.0f / (params.projection[0][0] * size.x),
                                                2.0f / (params.projection[1][1] * size.y)));
    program.set("uHasColor", params.hasColor ? 1 : 0);
    program.set("uMaterial", params.materialColor);
    program.set("uFrameBufferSize",
                params.frameBufferSize.x > 0.0f ? params.frameBufferSize : size);
  } else {
    const char* names[5] = {"uVisible", "uM0", "uM1", "uM2", "uM3"};
    const gl::Texture2D* textures[5] = {&depth.target.color(0), &moments.targets.color(0),
                                        &moments.targets.color(1), &moments.targets.color(2),
                                        &moments.targets.color(3)};
    for (int i = 0; i < 5; ++i) {
      gl::bindTexture(static_cast<unsigned>(i), *textures[i]);
      program.set(names[i], i);
    }
  }
  program.set("uGamma", params.gamma);
  program.set("uBufferSize", size);
  program.set("uPixelRay", pixelRay(params.projection));
  if (adaptive) {
    program.set("uTargetPoints", params.neighbourhoodPoints);
    program.set("uMaxRadius", 3);  // up to 7 x 7
  } else {
    program.set("uRadius", (params.neighbourhood - 1) / 2);
  }
  gl::bind(empty_);
  gl::drawArrays(GL_TRIANGLES, 0, 3);
  gl::unbindVertexArray();
  PBPR_GL_CHECK("the PCA resolve pass");
}

namespace {
// The samplers of the resolved buffer a surface shader reads, on units 0-3.
constexpr struct {
  const char* uniform;
  ResolvedTarget target;
} kResolvedSamplers[] = {{"uPosition", ResolvedTarget::Position},
                         {"uNormal", ResolvedTarget::Normal},
                         {"uE1", ResolvedTarget::E1},
                         {"uColor", ResolvedTarget::Color}};
constexpr unsigned kLinksUnit = 4;

void bindResolvedSamplers(const gl::Program& program, const ResolvedBuffer& resolved) {
  for (unsigned i = 0; i < 4; ++i) {
    gl::bindTexture(i, resolved[kResolvedSamplers[i].target]);
    program.set(kResolvedSamplers[i].uniform, static_cast<int>(i));
  }
  program.set("uBufferSize", bufferPixels(resolved));
}

// What the mesh and the splats both read: the resolved buffer, the links,
// the screen's projection.
void useSurfaceProgram(const gl::Program& program, const ResolvedBuffer& resolved,
                       const LinkTarget& links, const SurfaceParams& params) {
  program.use();
  bindResolvedSamplers(program, resolved);
  gl::bindTexture(kLinksUnit, links.target.color(0));
  program.set("uLinks", static_cast<int>(kLinksUnit));
  program.set("uProjection", params.projection);
}
}  // namespace

TopologyPass::TopologyPass()
    : program_({{GL_VERTEX_SHADER, "fullscreen.vert"},
                {GL_FRAGMENT_SHADER, "topology.frag", {}, 330, {"common.glsl"}}}) {}

void TopologyPass::execute(const ResolvedBuffer& resolved, float gamma, float edgeTau,
                           bool removeIslands, LinkTarget& links) const {
  links.target.bind();
  gl::apply(gl::PipelineState{});
  program_.use();
  bindResolvedSamplers(program_, resolved);
  program_.set("uGamma", gamma);
  program_.set("uTau", edgeTau);
  program_.set("uRemoveIslands", removeIslands ? 1 : 0);
  gl::bind(empty_);
  gl::drawArrays(GL_TRIANGLES, 0, 3);
  gl::unbindVertexArray();
  PBPR_GL_CHECK("the topology pass");
}

SurfaceParams surfaceParams(const FrameSetup& setup) {
  const EibprSettings& settings = setup.settings;
  SurfaceParams sp;
  sp.view = setup.view;
  sp.projection = setup.screenProjection;
  sp.bufferProjection = setup.bufferProjection;
  sp.gamma = setup.plan.gamma;
  sp.splatScale = settings.splatScale;
  // The splats baseline draws every point: their own spacing.
  sp.pointRadius = static_cast<float>(settings.splatScale * setup.samplingInterval);
  sp.fallbackDepth = setup.fallbackDepth;
  sp.pixelScale = static_cast<float>(setup.ssaa);
  sp.background = setup.shading.background;
  sp.materialColor = setup.shading.material;
  sp.lighting = setup.shading.lighting;
  sp.light = setup.light;
  sp.normalColor = setup.shading.normalColor;
  return sp;
}

namespace {
void declareResolve(FrameGraph& graph, const PcaResolvePass& resolve, const FrameSetup& setup,
                    const FrameResources& res) {
  ResolveParams rp;
  rp.projection = setup.bufferProjection;
  rp.frameBufferSize = setup.frameBuffer;
  rp.gamma = setup.plan.gamma;
  rp.neighbourhood = setup.settings.neighbourhood;
  rp.neighbourhoodPoints = setup.settings.neighbourhoodPoints;
  rp.normals = setup.settings.normals;
  rp.hasColor = setup.cloudHasColor;
  rp.materialColor = setup.shading.material;
  graph.pass(
      "resolve", [&](Builder& b) { b.read(res.depth, res.moments).write(res.resolved); },
      [&resolve, rp, res](const Resources& r) {
        resolve.execute(r.get(res.depth), r.get(res.moments), rp, r.get(res.resolved));
      });
}
}  // namespace

void declareSurfacePasses(FrameGraph& graph, const SurfaceSteps& steps, const FrameSetup& setup,
                          const FrameResources& res) {
  declareResolve(graph, steps.resolve, setup, res);
  const float gamma = setup.plan.gamma, tau = setup.settings.edgeTau;
  // The whole image's buffer decides, so that its tiles agree.
  const bool islands =
      std::min(setup.frameBuffer.x, setup.frameBuffer.y) > PBPR_TOPOLOGY_ISLAND + 2;
  const TopologyPass& topology = steps.topology;
  graph.pass(
      "topology", [&](Builder& b) { b.read(res.resolved).write(res.links); },
      [&topology, gamma, tau, islands, res](const Resources& r) {
        topology.execute(r.get(res.resolved), gamma, tau, islands, r.get(res.links));
      });
  const SurfaceMode mode = setup.surface;
  SurfacePass& surface = steps.surface;
  const SurfaceParams sp = surfaceParams(setup);
  if (mode == SurfaceMode::Hybrid || mode == SurfaceMode::Mesh) {
    graph.pass(
        "mesh", [&](Builder& b) { b.read(res.resolved, res.links).write(res.screen); },
        [&surface, sp, res](const Resources& r) {
          surface.mesh(r.get(res.resolved), r.get(res.links), sp, r.get(res.screen));
        });
  }
  if (mode == SurfaceMode::Hybrid) {
    graph.pass(
        "splats",
        [&](Builder& b) { b.read(res.resolved, res.links, res.screen).write(res.screen); },
        [&surface, sp, res](const Resources& r) {
          surface.splats(r.get(res.resolved), r.get(res.links), sp, r.get(res.screen));
        });
  }
  if (mode == SurfaceMode::Splats) {
    graph.pass(
        "point-splats", [&](Builder& b) { b.read(res.points, res.resolved).write(res.screen); },
        [&surface, sp, res](const Resources& r) {
          surface.pointSprites(r.get(res.points), r.get(res.resolved), sp, r.get(res.screen));
        });
  }
}

namespace {
gl::ShaderSource surfaceFragment(const char* kind) {
  return {GL_FRAGMENT_SHADER,
          "surface.frag",
          {{kind, "1"}},
          330,
          {"common.glsl", "color.glsl", "lighting.glsl"}};
}
const std::vector<std::string> kSurfaceSwitches{"NORMAL_COLOR"};  // --color normal
}  // namespace

SurfacePass::SurfacePass()
    : mesh_({{GL_VERTEX_SHADER, "mesh.vert", {}, 330, {"common.glsl"}}, surfaceFragment("MESH")},
            kSurfaceSwitches),
      splats_({{GL_VERTEX_SHADER, "splat.vert", {}, 330, {"common.glsl"}},
               {GL_GEOMETRY_SHADER, "splat.geom"},
               surfaceFragment("SPLAT")},
              kSurfaceSwitches),
      pointSprites_({{GL_VERTEX_SHADER, "pointsplat.vert", {}, 330, {"color.glsl"}},
                     surfaceFragment("POINT_SPRITE")},
                    kSurfaceSwitches) {
  mesh_.get(0);  // at once: a shader error shows on construction
  splats_.get(0);
  pointSprites_.get(0);
}

void SurfacePass::mesh(const ResolvedBuffer& resolved, const LinkTarget& links,
                       const SurfaceParams& params, ScreenTargets& screen) {
  const glm::ivec2 size = bufferPixels(resolved);
  if (size != gridSize_) {
    // Triangle 2c of cell c: (0,0) (1,0) (1,1); 2c + 1: (0,0) (1,1) (0,1),
    // in the order surface.frag decodes gl_PrimitiveID with.
    const int w = size.x;
    const int h = size.y;
    std::vector<GLuint> indices;
    indices.reserve(static_cast<std::size_t>(std::max(w - 1, 0)) *
                    static_cast<std::size_t>(std::max(h - 1, 0)) * 6);
    for (int y = 0; y + 1 < h; ++y) {
      for (int x = 0; x + 1 < w; ++x) {
        const GLuint a = static_cast<GLuint>(y * w + x);
        const GLuint b = a + 1;
        const GLuint c = a + static_cast<GLuint>(w) + 1;
        const GLuint d = a + static_cast<GLuint>(w);
        indices.insert(indices.end(), {a, b, c, a, c, d});
      }
    }
    gl::bind(grid_);  // the element buffer belongs to the vertex array bound
    gridIndices_.setData(GL_ELEMENT_ARRAY_BUFFER, indices.data(), indices.size() * sizeof(GLuint));
    gl::unbindVertexArray();
    gridIndexCount_ = static_cast<GLsizei>(indices.size());
    gridSize_ = size;
  }
  screen.beginSurface(params.background);
  const gl::Program& program = mesh_.get(params.normalColor ? 1u : 0u);
  useSurfaceProgram(program, resolved, links, params);
  program.set("uPixelRay", pixelRay(params.bufferProjection));
  program.set("uFallbackDepth", params.fallbackDepth);
  program.set("uLighting", params.lighting);
  program.set("uLight", params.light);
  program.set("uEyeToWorld", glm::inverse(params.view));
  gl::bind(grid_);
  gl::drawElements(GL_TRIANGLES, gridIndexCount_);
  gl::unbindVertexArray();
  PBPR_GL_CHECK("the mesh of the surface pass");
}

void SurfacePass::splats(const ResolvedBuffer& resolved, const LinkTarget& links,
                         const SurfaceParams& params, ScreenTargets& screen) const {
  const glm::vec2 size = bufferSize(resolved);
  screen.surface.bind();
  gl::PipelineState state;
  state.depthTest = true;
  state.srgbWrites = true;
  gl::apply(state);
  const gl::Program& program = splats_.get(params.normalColor ? 1u : 0u);
  useSurfaceProgram(program, resolved, links, params);
  program.set("uGamma", params.gamma);
  program.set("uAllPixels", 0);
  program.set("uFootprintScale", glm::vec2(2.0f / (params.bufferProjection[0][0] * size.x),
                                           2.0f / (params.bufferProjection[1][1] * size.y)));
  program.set("uSplatScale", params.splatScale);
  program.set("uLighting", params.lighting);
  program.set("uLight", params.light);
  program.set("uEyeToWorld", glm::inverse(params.view));
  gl::bind(empty_);
  gl::drawArrays(GL_POINTS, 0, resolved.targets.width() * resolved.targets.height());
  gl::unbindVertexArray();
  PBPR_GL_CHECK("the splats of the surface pass");
}

void SurfacePass::pointSprites(const GpuPointCloud& cloud, const ResolvedBuffer& resolved,
                               const SurfaceParams& params, ScreenTargets& screen) const {
  screen.beginSurface(params.background);
  const gl::Program& program = pointSprites_.get(params.normalColor ? 1u : 0u);
  program.use();
  gl::bindTexture(0, resolved[ResolvedTarget::Normal]);
  program.set("uNormal", 0);
  gl::bindTexture(1, resolved[ResolvedTarget::E1]);
  program.set("uE1", 1);
  program.set("uBufferSize", bufferPixels(resolved));
  program.set("uView", params.view);
  program.set("uProjection", params.projection);
  program.set("uBufferProjection", params.bufferProjection);
  program.set("uHasColor", cloud.hasColor() ? 1 : 0);
  program.set("uMaterial", params.materialColor);
  program.set("uRadius", params.pointRadius);
  program.set("uViewportHeight", static_cast<float>(screen.height()));
  program.set("uPixelScale", params.pixelScale);
  program.set("uLighting", params.lighting);
  program.set("uLight", params.light);
  program.set("uEyeToWorld", glm::inverse(params.view));
  gl::PipelineState sprites;
  sprites.depthTest = true;
  sprites.programPointSize = true;
  sprites.srgbWrites = true;
  gl::apply(sprites);
  cloud.bind();
  gl::drawArrays(GL_POINTS, 0, cloud.count());
  gl::unbindVertexArray();
  gl::apply(gl::PipelineState{});
  PBPR_GL_CHECK("the point sprites of the splats baseline");
}

}  // namespace pbpr
