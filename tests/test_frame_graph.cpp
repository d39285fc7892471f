// The frame graph (passes/frame_graph.h) and pass one's derived parameters
// (passes/pass_one_params.h): CPU only (in the scale suite, which reaches
// into libpbpr/src).

#include <gtest/gtest.h>
#include <pbpr/error.h>

#include <string>
#include <vector>

#include "lod/point_lod.h"
#include "passes/frame_graph.h"
#include "passes/pass_one_params.h"

using namespace pbpr;
using R = Resource;

namespace {
std::vector<std::pair<std::string, double>> unusedTimes;
PassProfiler off() {
  return PassProfiler(false, unusedTimes);
}
}  // namespace

TEST(FrameGraph, RunsPassesInOrderAndDropsWhatNoOutputNeeds) {
  std::vector<std::string> ran;
  auto record = [&](const char* name) { return [&ran, name] { ran.emplace_back(name); }; };
  FrameGraph g;
  g.import(R::Points).import(R::Selection).output(R::Screen).output(R::Image);
  g.add("visibility", {R::Points, R::Selection}, {R::NearestDepth}, record("visibility"));
  g.add("moments", {R::Points, R::NearestDepth}, {R::MomentSums}, record("moments"));
  g.add("resolve", {R::NearestDepth, R::MomentSums}, {R::Resolved}, record("resolve"));
  g.add("topology", {R::Resolved}, {R::Links}, record("topology"));  // nobody reads the links
  g.add("point-splats", {R::Points, R::Resolved}, {R::Screen}, record("point-splats"));
  g.add("readback", {R::Screen}, {R::Image}, record("readback"));
  PassProfiler p = off();
  g.execute(p);
  EXPECT_EQ(ran, (std::vector<std::string>{"visibility", "moments", "resolve", "point-splats",
                                           "readback"}));
  EXPECT_TRUE(g.passes()[3].culled);
  EXPECT_NE(g.describe().find("topology: resolved -> links (dropped)"), std::string::npos);
}

TEST(FrameGraph, AWriteSatisfiesTheNeedButAReadKeepsTheWriterBefore) {
  // Pass two overwrites the image: pass one's readback is dropped; the
  // splats read the mesh's screen, so the mesh stays.
  std::vector<std::string> ran;
  auto record = [&](const char* name) { return [&ran, name] { ran.emplace_back(name); }; };
  FrameGraph g;
  g.import(R::Points).output(R::Screen).output(R::Image);
  g.add("mesh", {R::Points}, {R::Screen}, record("mesh"));
  g.add("splats", {R::Points, R::Screen}, {R::Screen}, record("splats"));
  g.add("readback", {R::Screen}, {R::Image}, record("readback"));
  g.add("strokes", {R::Points, R::Screen}, {R::Canvas}, record("strokes"));
  g.add("post", {R::Canvas, R::Screen}, {R::Image}, record("post"));
  PassProfiler p = off();
  g.execute(p);
  EXPECT_EQ(ran, (std::vector<std::string>{"mesh", "splats", "strokes", "post"}));
}

TEST(FrameGraph, ReadingWhatNothingWroteIsAnError) {
  FrameGraph g;
  g.import(R::Points);
  try {
    g.add("resolve", {R::MomentSums}, {R::Resolved}, [] {});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'resolve' reads moment-sums"), std::string::npos)
        << e.what();
  }
  // A later write does not help an earlier read: the order is the pipeline.
  FrameGraph h;
  EXPECT_THROW(h.add("topology", {R::Resolved}, {R::Links}, [] {}), Error);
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
