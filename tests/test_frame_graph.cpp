// The frame graph (passes/frame_graph.h) and pass one's derived parameters
// (passes/pass_one_params.h): the graph's order, dropping, pooling and
// declaration checks on CPU-only resources, then, in a GL context, the
// check that a pass binds only what it declares, planted and over the real
// pipeline (in the scale suite, which reaches into libpbpr/src).

#include <gtest/gtest.h>
#include <pbpr/builtin.h>
#include <pbpr/error.h>
#include <pbpr/renderer.h>

#include <string>
#include <vector>

#include "gl/check.h"
#include "gl/objects.h"
#include "gl/state.h"
#include "gl_fixture.h"
#include "lod/point_lod.h"
#include "passes/frame_graph.h"
#include "passes/pass_one_params.h"

namespace pbpr {
// A CPU-only target: the graph makes it from its description, the pool counts.
struct FakeTarget {
  TargetDesc desc;
};
template <>
std::unique_ptr<FakeTarget> makeTarget(const TargetDesc& desc) {
  return std::make_unique<FakeTarget>(FakeTarget{desc});
}
void listGlNames(const FakeTarget&, std::vector<gl::ObjectName>&) {}
}  // namespace pbpr

using namespace pbpr;

namespace {
std::vector<std::pair<std::string, double>> unusedTimes;
PassProfiler off() {
  return PassProfiler(false, unusedTimes);
}

// The frame of the old enum-tagged tests, on fake targets.
struct Fake {
  explicit Fake(FrameGraph& g) {
    points = g.import("points", cloud);
    depth = g.create<FakeTarget>("nearest-depth", TargetDesc{glm::ivec2(4)});
    moments = g.create<FakeTarget>("moment-sums", TargetDesc{glm::ivec2(4)});
    resolved = g.create<FakeTarget>("resolved", TargetDesc{glm::ivec2(4)});
    links = g.create<FakeTarget>("links", TargetDesc{glm::ivec2(4)});
    screen = g.create<FakeTarget>("screen", TargetDesc{glm::ivec2(8)});
    canvas = g.create<FakeTarget>("canvas", TargetDesc{glm::ivec2(8)});
    image = g.import("image", pixels);
  }
  FakeTarget cloud;
  cv::Mat pixels;
  Handle<FakeTarget> points, depth, moments, resolved, links, screen, canvas;
  Handle<cv::Mat> image;
};

// A pass that reads `reads`, writes `writes` and records its name when it runs.
void add(FrameGraph& g, const char* name, std::vector<Handle<FakeTarget>> reads,
         std::vector<Handle<FakeTarget>> writes, std::vector<std::string>& ran,
         Handle<cv::Mat> image = {}) {
  g.pass(
      name,
      [&](Builder& b) {
        for (auto h : reads) b.read(h);
        for (auto h : writes) b.write(h);
        if (image.valid()) b.write(image);
      },
      [&ran, name](const Resources&) { ran.emplace_back(name); });
}

// A graph over the fake pipeline's resources, with the names of the passes
// that ran.
struct FakeFrame {
  std::vector<std::string> ran;
  TargetPool pool;
  FrameGraph g{pool};
  Fake f{g};
};
}  // namespace

TEST(FrameGraph, RunsPassesInOrderAndDropsWhatNoOutputNeeds) {
  FakeFrame frame;
  auto& [ran, pool, g, f] = frame;
  g.output(f.screen);
  g.output(f.image);
  add(g, "visibility", {f.points}, {f.depth}, ran);
  add(g, "moments", {f.points, f.depth}, {f.moments}, ran);
  add(g, "resolve", {f.depth, f.moments}, {f.resolved}, ran);
  add(g, "topology", {f.resolved}, {f.links}, ran);  // nobody reads the links
  add(g, "point-splats", {f.points, f.resolved}, {f.screen}, ran);
  add(g, "readback", {f.screen}, {}, ran, f.image);
  PassProfiler p = off();
  g.execute(p);
  EXPECT_EQ(ran, (std::vector<std::string>{"visibility", "moments", "resolve", "point-splats",
                                           "readback"}));
  EXPECT_TRUE(g.passes()[3].culled);
  EXPECT_NE(g.describe().find("topology: resolved -> links (dropped)"), std::string::npos)
      << g.describe();
  // The dropped pass's target was never made; the pool keeps the others.
  EXPECT_EQ(pool.find<FakeTarget>("links"), nullptr);
  EXPECT_NE(pool.find<FakeTarget>("resolved"), nullptr);
}

TEST(FrameGraph, AWriteSatisfiesTheNeedButAReadKeepsTheWriterBefore) {
  // Pass two overwrites the image: pass one's readback is dropped; the
  // splats read the mesh's screen, so the mesh stays.
  FakeFrame frame;
  auto& [ran, pool, g, f] = frame;
  g.output(f.screen);
  g.output(f.image);
  add(g, "mesh", {f.points}, {f.screen}, ran);
  add(g, "splats", {f.points, f.screen}, {f.screen}, ran);
  add(g, "readback", {f.screen}, {}, ran, f.image);
  add(g, "strokes", {f.points, f.screen}, {f.canvas}, ran);
  add(g, "post", {f.canvas, f.screen}, {}, ran, f.image);
  PassProfiler p = off();
  g.execute(p);
  EXPECT_EQ(ran, (std::vector<std::string>{"mesh", "splats", "strokes", "post"}));
}

TEST(FrameGraph, ReadingWhatNothingWroteIsAnError) {
  FakeFrame frame;
  auto& [ran, pool, g, f] = frame;
  try {
    add(g, "resolve", {f.moments}, {f.resolved}, ran);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'resolve' reads moment-sums"), std::string::npos)
        << e.what();
  }
  // A later write does not help an earlier read: the order is the pipeline.
  EXPECT_THROW(add(g, "topology", {f.resolved}, {f.links}, ran), Error);
  EXPECT_TRUE(g.passes().empty());
}

TEST(FrameGraph, APassGetsOnlyWhatItDeclared) {
  TargetPool pool;
  FrameGraph g(pool);
  Fake f(g);
  g.output(f.depth);
  g.pass(
      "visibility", [&](Builder& b) { b.write(f.depth); },
      [&](const Resources& r) { r.get(f.moments); });
  PassProfiler p = off();
  try {
    g.execute(p);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("pass 'visibility' gets moment-sums, which it does not "
                                         "declare"),
              std::string::npos)
        << e.what();
  }
}

TEST(FrameGraph, TransientTargetsArePooledAcrossFramesOfTheSameSize) {
  TargetPool pool;
  std::vector<const FakeTarget*> made;
  auto frame = [&](int side) {
    FrameGraph g(pool);
    const auto depth = g.create<FakeTarget>("nearest-depth", TargetDesc{glm::ivec2(side)});
    g.output(depth);
    g.pass(
        "visibility", [&](Builder& b) { b.write(depth); },
        [&](const Resources& r) { made.push_back(&r.get(depth)); });
    PassProfiler p = off();
    g.execute(p);
  };
  frame(64);
  frame(64);
  EXPECT_EQ(pool.allocations(), 1);  // the second frame reused the first's
  ASSERT_EQ(made.size(), 2u);
  EXPECT_EQ(made[0], made[1]);
  frame(32);
  EXPECT_EQ(pool.allocations(), 2);  // another size: made again
  EXPECT_EQ(made.back()->desc.size, glm::ivec2(32));
  // Supersampling draws targets larger; a multisampled one is refused.
  FrameGraph g(pool);
  EXPECT_THROW(g.create<FakeTarget>("screen", TargetDesc{glm::ivec2(8), 0, 4, true}), Error);
}

TEST(FrameGraph, AnOnDemandPassNobodyReadsIsDeferredUntilAsked) {
  FakeFrame frame;
  auto& [ran, pool, g, f] = frame;
  g.output(f.screen);
  add(g, "mesh", {f.points}, {f.screen}, ran);
  g.pass(
      "reduce-aovs",
      [&](Builder& b) {
        b.read(f.screen);
        b.write(f.canvas);
      },
      [&](const Resources& r) {
        r.get(f.canvas);
        ran.emplace_back("reduce-aovs");
      },
      true);
  PassProfiler p = off();
  g.execute(p);
  EXPECT_EQ(ran, (std::vector<std::string>{"mesh"}));
  EXPECT_NE(g.describe().find("reduce-aovs: screen -> canvas (deferred"), std::string::npos)
      << g.describe();
  const std::function<void()> later = g.deferred(f.canvas);
  ASSERT_TRUE(later);
  later();
  EXPECT_EQ(ran, (std::vector<std::string>{"mesh", "reduce-aovs"}));
  EXPECT_FALSE(g.deferred(f.screen));  // the mesh ran: nothing deferred
}

TEST(PassOneParams, GammaFollowsTheSelectedSpacingUnlessGiven) {
  PointCloud c;
  for (int i = 0; i < 100; ++i)
    for (int j = 0; j < 100; ++j) c.positions.emplace_back(i * 0.01f, j * 0.01f, 0.0f);
  c.samplingInterval = 0.01;
  const PointLod lod = buildPointLod(c);
  const BoundingSphere sphere = c.boundingSphere();
  const Camera cam = Camera::framing(sphere.centre, sphere.radius, 1.0f)
                         .withClipPlanesFor(sphere.centre, sphere.radius);
  EibprSettings s;
  const PassOnePlan plan = planPassOne(s, cam, sphere, c.samplingInterval, lod);
  EXPECT_DOUBLE_EQ(plan.spacing, selectedSpacing(plan.params, plan.selection, 0.01));
  EXPECT_FLOAT_EQ(plan.gamma, static_cast<float>(s.gammaFactor * plan.spacing));
  s.gamma = 0.5f;
  EXPECT_FLOAT_EQ(planPassOne(s, cam, sphere, c.samplingInterval, lod).gamma, 0.5f);
}

// ---- in a GL context: what a pass binds ---------------------------------------

TEST(FrameGraphGl, APassThatBindsATargetItDidNotDeclareFails) {
  test::glContext();
  ASSERT_TRUE(gl::gChecksEnabled.load());  // the GL tests run with checks on
  gl::Framebuffer canvas(8, 8, {GL_RGBA8}, false);
  gl::Framebuffer screen(8, 8, {GL_RGBA8}, false);
  TargetPool pool;
  FrameGraph g(pool);
  const auto canvasH = g.import("canvas", canvas);
  g.import("screen", screen);  // a resource of the graph, not of the pass
  g.output(canvasH);
  // Declares the canvas alone, but binds the screen's colour as a texture.
  g.pass(
      "planted", [&](Builder& b) { b.write(canvasH); },
      [&](const Resources& r) {
        r.get(canvasH).bind();
        gl::bindTexture(0, screen.color(0));
      });
  PassProfiler p = off();
  try {
    g.execute(p);
    FAIL() << "the undeclared binding went unnoticed";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("pass 'planted' binds screen (texture "), std::string::npos) << what;
    EXPECT_NE(what.find("which it does not declare"), std::string::npos) << what;
  }
  // Declared, the same pass runs.
  FrameGraph h(pool);
  const auto canvas2 = h.import("canvas", canvas);
  const auto screen2 = h.import("screen", screen);
  h.output(canvas2);
  h.pass(
      "declared",
      [&](Builder& b) {
        b.read(screen2);
        b.write(canvas2);
      },
      [&](const Resources& r) {
        r.get(canvas2).bind();
        gl::bindTexture(0, r.get(screen2).color(0));
      });
  EXPECT_NO_THROW(h.execute(p));
}

namespace {
Renderer& checkedRenderer() {
  static Renderer* r = [] {
    auto* renderer = new Renderer(test::glContext());
    renderer->setPointCloud(makeBuiltin("scene"));
    return renderer;
  }();
  return *r;
}
}  // namespace

TEST(FrameGraphGl, TheRealPipelineBindsOnlyWhatItsPassesDeclare) {
  ASSERT_TRUE(gl::gChecksEnabled.load());
  Renderer& r = checkedRenderer();
  const Camera camera = r.defaultCamera(1.0f);
  struct Case {
    SurfaceMode surface;
    int ssaa;
    bool painterly;
    StrokePlacement placement;
    PointPath path;
  };
  const Case cases[] = {
      {SurfaceMode::Hybrid, 1, false, StrokePlacement::Anchored, PointPath::Raster},
      {SurfaceMode::Mesh, 1, false, StrokePlacement::Anchored, PointPath::Raster},
      {SurfaceMode::Splats, 1, false, StrokePlacement::Anchored, PointPath::Raster},
      {SurfaceMode::Hybrid, 2, false, StrokePlacement::Anchored, PointPath::Raster},
      {SurfaceMode::Hybrid, 1, true, StrokePlacement::Anchored, PointPath::Raster},
      {SurfaceMode::Hybrid, 2, true, StrokePlacement::Pixels, PointPath::Raster},
      {SurfaceMode::Hybrid, 1, true, StrokePlacement::Pixels, PointPath::Auto},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(std::string(toString(c.surface)) + " ssaa " + std::to_string(c.ssaa) +
                 (c.painterly ? " painterly" : ""));
    EibprSettings e;
    e.width = e.height = 160;
    e.surface = c.surface;
    e.ssaa = c.ssaa;
    e.pointPath = c.path;
    PainterlySettings p;
    p.placement = c.placement;
    Frame f;
    ASSERT_NO_THROW(f = c.painterly ? r.renderPainterly(camera, e, p) : r.render(camera, e));
    EXPECT_FALSE(f.color.empty());
    // The frame ran through the graph: its passes, the dropped marked.
    EXPECT_NE(f.stats.frameGraph.find("visibility: points, selection -> nearest-depth"),
              std::string::npos)
        << f.stats.frameGraph;
    if (c.painterly) {
      EXPECT_NE(f.stats.frameGraph.find("strokes: "), std::string::npos);
    }
    // The deferred AOV reduction runs, checked, when readAov asks.
    ASSERT_NO_THROW(r.readAov(Aov::Depth));
  }
  // A tile, and the post with the edge mask reading the reduced AOVs.
  EibprSettings e;
  e.width = 300;
  e.height = 200;
  e.ssaa = 2;
  PainterlySettings p;
  p.post.edgeDarkening = true;
  Frame tiled;
  ASSERT_NO_THROW(tiled = r.renderTiled(camera, e, &p, TileOptions{128, {Aov::Normal}}));
  EXPECT_GT(tiled.stats.tiles, 1);
  Frame posted;
  ASSERT_NO_THROW(posted = r.renderPainterly(camera, e, p));
  EXPECT_NE(posted.stats.frameGraph.find("reduce-aovs: screen -> output-aovs"), std::string::npos)
      << posted.stats.frameGraph;
  EXPECT_EQ(posted.stats.frameGraph.find("(deferred"), std::string::npos)
      << posted.stats.frameGraph;
}
