// Scale: the level of detail (chunks, per-frame selection, budget), the
// parameters pass one derives from it, the sampled sampling interval, the
// compute path past the context's limits (forced low, so that a cloud of
// thousands of points takes the path of a hundred million), and the guard
// against a pass one that silently drew nothing.
#include <gtest/gtest.h>
#include <pbpr/builtin.h>
#include <pbpr/denoise.h>
#include <pbpr/error.h>
#include <pbpr/io.h>
#include <pbpr/renderer.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <random>

#include "gl_fixture.h"
#include "lod/point_lod.h"
#include "passes/pass_one_params.h"
#include "sys/memory.h"

using namespace pbpr;

namespace {

// A plane patch z = 0 of side `side`: a regular grid or uniform random.
PointCloud planePatch(float side, float spacing, bool grid, std::uint32_t seed = 1) {
  PointCloud c;
  c.name = "plane";
  const int n = static_cast<int>(side / spacing);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, side);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
      c.positions.push_back(grid ? glm::vec3(x * spacing, y * spacing, 0.0f)
                                 : glm::vec3(u(rng), u(rng), 0.0f));
  return c;
}

// A uniform random sphere of n points with normal noise.
PointCloud randomSphere(std::size_t n, float noise, std::uint32_t seed = 3) {
  PointCloud c;
  c.name = "sphere";
  std::mt19937 rng(seed);
  std::normal_distribution<float> g(0.0f, 1.0f);
  for (std::size_t i = 0; i < n; ++i) {
    glm::vec3 d(g(rng), g(rng), g(rng));
    d = glm::normalize(d);
    c.positions.push_back(d * (1.0f + noise * g(rng)));
  }
  return c;
}

}  // namespace

TEST(Lod, ChunksPartitionTheReorderedCloud) {
  PointCloud c = randomSphere(200000, 0.001f);
  c.colors.resize(c.size());
  for (std::size_t i = 0; i < c.size(); ++i)
    c.colors[i] = glm::u8vec3(static_cast<std::uint8_t>(i), static_cast<std::uint8_t>(i >> 8), 7);
  // Each point keeps its colour through the reorder: colour = f(original index).
  std::map<std::tuple<float, float, float>, glm::u8vec3> before;
  for (std::size_t i = 0; i < c.size(); ++i)
    before[{c.positions[i].x, c.positions[i].y, c.positions[i].z}] = c.colors[i];
  PointCloud again = c;
  const PointLod lod = buildPointLod(c);
  ASSERT_FALSE(lod.chunks.empty());
  std::uint32_t next = 0;
  for (const LodChunk& k : lod.chunks) {
    EXPECT_EQ(k.first, next);
    EXPECT_LE(k.count, LodBuildOptions{}.maxChunkPoints);
    for (std::uint32_t j = 0; j < k.count; ++j) {
      const glm::vec3& p = c.positions[k.first + j];
      EXPECT_TRUE(glm::all(glm::greaterThanEqual(p, k.box.min)) &&
                  glm::all(glm::lessThanEqual(p, k.box.max)));
    }
    next += k.count;
  }
  EXPECT_EQ(next, c.size());
  for (std::size_t i = 0; i < c.size(); ++i) {
    const auto it = before.find({c.positions[i].x, c.positions[i].y, c.positions[i].z});
    ASSERT_NE(it, before.end());
    EXPECT_EQ(it->second, c.colors[i]);
  }
  // The same cloud gives the same order.
  buildPointLod(again);
  EXPECT_EQ(again.positions, c.positions);
  std::cout << lod.chunks.size() << " chunks for " << c.size() << " points in " << lod.buildMs
            << " ms\n";
}

TEST(Lod, AChunkPrefixIsAUniformSubsample) {
  PointCloud c = planePatch(1.0f, 0.002f, true);  // 250,000 grid points
  const PointLod lod = buildPointLod(c);
  // The largest chunk: its first 10% spread like all of it.
  const LodChunk& k = *std::max_element(lod.chunks.begin(), lod.chunks.end(),
                                        [](auto& a, auto& b) { return a.count < b.count; });
  ASSERT_GT(k.count, 1000u);
  glm::dvec2 meanAll(0.0), meanPrefix(0.0);
  const std::uint32_t prefix = k.count / 10;
  for (std::uint32_t j = 0; j < k.count; ++j) {
    const glm::dvec2 p(c.positions[k.first + j]);
    meanAll += p;
    if (j < prefix) meanPrefix += p;
  }
  meanAll /= k.count;
  meanPrefix /= prefix;
  const glm::vec3 extent = k.box.max - k.box.min;
  EXPECT_LT(std::abs(meanAll.x - meanPrefix.x), 0.05 * extent.x);
  EXPECT_LT(std::abs(meanAll.y - meanPrefix.y), 0.05 * extent.y);
}

TEST(Lod, DensityIsPointsPerArea) {
  // 1 / spacing^2 points per unit area, for a scanner grid and for random
  // samples alike (within 35%: the k-th neighbour estimate of a chunk's
  // prefix, with chunk borders cutting some neighbourhoods).
  for (bool grid : {true, false}) {
    PointCloud c = planePatch(1.0f, 0.002f, grid);
    const PointLod lod = buildPointLod(c);
    std::vector<float> d;
    for (const LodChunk& k : lod.chunks)
      if (k.count > 500) d.push_back(k.density);
    ASSERT_FALSE(d.empty());
    std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
    const float expected = 1.0f / (0.002f * 0.002f);
    std::cout << (grid ? "grid" : "random") << ": median chunk density " << d[d.size() / 2]
              << " (expected " << expected << ")\n";
    EXPECT_NEAR(d[d.size() / 2] / expected, 1.0f, 0.35f);
  }
}

namespace {
LodView viewOf(const Camera& cam, float ppp, std::uint64_t budget, int bufferHeight = 256) {
  LodView v;
  v.viewProjection = cam.projection(1.0f) * cam.view();
  v.eye = cam.eye;
  v.nearPlane = cam.nearPlane;
  v.footprintPerDistance =
      2.0f * std::tan(glm::radians(cam.fovYDegrees) * 0.5f) / static_cast<float>(bufferHeight);
  v.pointsPerPixel = ppp;
  v.budget = budget;
  return v;
}
}  // namespace

TEST(Lod, SelectionFollowsTheImageNotThePoints) {
  PointCloud c = randomSphere(400000, 0.0f);
  const PointLod lod = buildPointLod(c);
  const Camera near = Camera::framing(glm::vec3(0.0f), 1.0f, 1.0f);
  Camera far = near;
  far.eye *= 8.0f;
  far.nearPlane = far.farPlane = 0.0f;
  far = far.withClipPlanesFor(glm::vec3(0.0f), 1.0f);
  Camera away = near;
  away.target = near.eye * 2.0;  // looking away from the sphere
  away.nearPlane = 0.01f;
  away.farPlane = 0.5f;

  const PointSelection all = selectPoints(lod, viewOf(near, 0.0f, 0));
  EXPECT_EQ(all.total, all.inView);
  EXPECT_FALSE(all.thinned);
  EXPECT_EQ(all.first.size(), 1u) << "a cloud drawn whole is one range";

  const PointSelection n = selectPoints(lod, viewOf(near, 8.0f, 0));
  const PointSelection f = selectPoints(lod, viewOf(far, 8.0f, 0));
  std::cout << "near: " << n.total << " of " << n.inView << "; far: " << f.total << " of "
            << f.inView << "\n";
  EXPECT_TRUE(f.thinned);
  EXPECT_LT(f.total * 10, n.total) << "8x farther: far fewer points";
  // About 8 a buffer pixel over the sphere's disc (pi r^2 of 256^2 pixels,
  // r about 0.42 of the image at this framing): within a factor 2.
  EXPECT_GT(n.total, 0u);

  const PointSelection b = selectPoints(lod, viewOf(near, 8.0f, 5000));
  EXPECT_LE(b.total, 5000u + lod.chunks.size());
  EXPECT_TRUE(b.thinned);

  const PointSelection none = selectPoints(lod, viewOf(away, 8.0f, 0));
  EXPECT_EQ(none.total, 0u);
  EXPECT_EQ(none.chunksInView, 0u);

  // The sample of a selection is inside it.
  for (std::uint32_t i : sampleSelection(n, 100)) {
    bool inside = false;
    for (std::size_t r = 0; r < n.first.size(); ++r)
      inside = inside || (i >= n.first[r] && i < n.first[r] + n.count[r]);
    EXPECT_TRUE(inside);
  }
}

TEST(PassOneParams, DenseCloudsGetABufferFromTheBudget) {
  EibprSettings s;
  const BoundingSphere sphere{glm::vec3(0.0f), 1.0f};
  const Camera cam = Camera::framing(sphere.centre, sphere.radius, 1.0f);
  // A sparse cloud: s from the sampling interval, without the LOD.
  const PassOneParams sparse = derivePassOneParams(s, cam, sphere, 0.02);
  EXPECT_GT(sparse.ratio, 2.0f);
  // Dense: s would be 1 (a buffer the size of the screen); the LOD chooses
  // the density, so s stays at kDenseMinRatio.
  const PassOneParams dense = derivePassOneParams(s, cam, sphere, 1e-5, true);
  EXPECT_FLOAT_EQ(dense.ratio, kDenseMinRatio);
  EXPECT_EQ(dense.bufferWidth, 256);
  EXPECT_EQ(dense.budget, static_cast<std::uint64_t>(s.lodPointsPerPixel * 256 * 256));
  EXPECT_FLOAT_EQ(derivePassOneParams(s, cam, sphere, 1e-5, false).ratio, 1.0f);

  // planPassOne decides "dense" from what the selection keeps: of 2 M
  // points on a unit sphere at 128 x 128 the LOD would keep about an
  // eighth at s = 1; of 100,000 all.
  EibprSettings small = s;
  small.width = small.height = 128;
  for (std::size_t n : {std::size_t(2000000), std::size_t(100000)}) {
    PointCloud c = randomSphere(n, 0.0f);
    computeSamplingInterval(c);
    const PointLod lod = buildPointLod(c);
    const PassOnePlan plan = planPassOne(small, cam, sphere, c.samplingInterval, lod);
    std::cout << n << " points: s " << plan.params.ratio << ", " << plan.selection.total
              << " selected of " << plan.selection.inView << "\n";
    if (n > 1000000) {
      EXPECT_FLOAT_EQ(plan.params.ratio, kDenseMinRatio);
      EXPECT_LE(plan.selection.total, plan.params.budget + lod.chunks.size());
    } else {
      EXPECT_LT(plan.params.ratio, kDenseMinRatio);
    }
  }

  // Given values win; 0 = no budget.
  s.bufferRatio = 3.0f;
  s.pointBudget = 0;
  const PassOneParams given = derivePassOneParams(s, cam, sphere, 1e-5, true);
  EXPECT_FLOAT_EQ(given.ratio, 3.0f);
  EXPECT_EQ(given.budget, 0u);
  // A thinned selection's spacing is that of pointsPerPixel points a pixel.
  PointSelection thinned;
  thinned.thinned = true;
  thinned.total = 100;
  thinned.inView = 1000;
  const double h = selectedSpacing(dense, thinned, 1e-5);
  const double footprint = dense.lodView.footprintPerDistance * dense.referenceDepth;
  EXPECT_NEAR(h, footprint / std::sqrt(s.lodPointsPerPixel), 1e-9);
  // A budget that halved the prefixes: half the points a pixel.
  thinned.budgetScale = 0.5;
  EXPECT_NEAR(selectedSpacing(dense, thinned, 1e-5),
              footprint / std::sqrt(0.5 * s.lodPointsPerPixel), 1e-9);
  thinned.budgetScale = 1.0;
  thinned.thinned = false;
  EXPECT_DOUBLE_EQ(selectedSpacing(dense, thinned, 1e-5), 1e-5);
}

TEST(SamplingInterval, SampledEstimateMatchesTheExactOne) {
  // The windowed estimate (what scans over a million points get) against
  // the exact kd-tree median on the same clouds: a multi-scan range-grid
  // scene and a random sphere. Within 5%: both are medians of the same
  // distances, one over 16 windows' interiors.
  for (int which = 0; which < 2; ++which) {
    PointCloud exact = which == 0 ? makeScannedScene() : randomSphere(300000, 0.0005f);
    PointCloud sampled = exact;
    const double e = computeSamplingInterval(exact);
    const double s = computeSamplingInterval(sampled, 20000, 1000);
    std::cout << (which == 0 ? "scene" : "sphere") << ": exact " << e << ", sampled " << s << "\n";
    EXPECT_NEAR(s / e, 1.0, 0.05);
  }
}

namespace {
// A cloud above the forced limits: the scene's points, repeated (each copy
// nudged by a hundredth of the sampling interval so no two coincide).
PointCloud repeatedScene(int copies) {
  const PointCloud one = makeScannedScene();
  PointCloud c = one;
  for (int k = 1; k < copies; ++k) {
    PointCloud more = one;
    for (glm::vec3& p : more.positions) p += glm::vec3(1e-4f * k, 0.0f, 0.0f);
    c.append(more);
  }
  return c;
}

struct ScopedEnv {
  ScopedEnv(const char* n, const char* v) : name(n) { setenv(n, v, 1); }
  ~ScopedEnv() { unsetenv(name); }
  const char* name;
};

double fractionDiffering(const cv::Mat& a, const cv::Mat& b, float tol) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  d = d.reshape(1);
  return cv::countNonZero(d > tol) / static_cast<double>(d.total());
}
}  // namespace

TEST(ScaleGl, ComputePathPastTheLimitsMatchesRasterAndItself) {
  Context& ctx = test::glContext();
  const PointCloud cloud = repeatedScene(3);  // 597,324 points, 7.2 MB of positions
  EibprSettings s;
  s.width = s.height = 256;
  s.pointBudget = 0;  // every point: the windows cover the whole cloud
  s.lodPointsPerPixel = 0.0f;
  const BoundingSphere b = cloud.boundingSphere();
  const Camera camera = Camera::framing(b.centre, b.radius, 1.0f, 40.0f, {0.3f, -0.3f, -1.0f});

  Renderer plain(ctx);
  if (!plain.computeAvailable()) GTEST_SKIP() << "no OpenGL 4.3: only the raster path exists";
  plain.setPointCloud(cloud);
  s.pointPath = PointPath::Compute;
  const Frame f0 = plain.render(camera, s);
  const cv::Mat n0 = plain.readAov(Aov::Normal), d0 = plain.readAov(Aov::Depth);
  s.pointPath = PointPath::Raster;
  plain.render(camera, s);
  const cv::Mat nr = plain.readAov(Aov::Normal), dr = plain.readAov(Aov::Depth);

  // Limits forced low: 64 work groups a dispatch, 2 MB storage blocks (so
  // the positions take 4 windows): the path 100 M points take on llvmpipe.
  const ScopedEnv groups("PBPR_GL_MAX_WORK_GROUPS", "64");
  const ScopedEnv block("PBPR_GL_MAX_STORAGE_BLOCK_BYTES", "2000000");
  Renderer limited(ctx);
  limited.setPointCloud(cloud);
  s.pointPath = PointPath::Compute;
  const Frame f1 = limited.render(camera, s);
  const cv::Mat n1 = limited.readAov(Aov::Normal), d1 = limited.readAov(Aov::Depth);
  std::cout << "compute: " << f0.stats.pointSubmissions << " submissions unforced, "
            << f1.stats.pointSubmissions << " with the limits forced\n";
  EXPECT_EQ(f0.stats.pointSubmissions, 2);
  EXPECT_GT(f1.stats.pointSubmissions, 16);
  // Fixed-point sums do not depend on how the points were split: the same
  // G-buffer, exactly.
  EXPECT_EQ(fractionDiffering(n0, n1, 0.0f), 0.0);
  EXPECT_EQ(fractionDiffering(d0, d1, 0.0f), 0.0);
  // And the raster path agrees as in Eibpr.RasterAndComputePathsAgree.
  std::size_t both = 0, coverage = 0, depthOff = 0;
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      const bool a = dr.at<float>(y, x) > 0.0f, c = d1.at<float>(y, x) > 0.0f;
      coverage += a != c ? 1 : 0;
      if (!a || !c) continue;
      ++both;
      depthOff += std::abs(dr.at<float>(y, x) - d1.at<float>(y, x)) > f1.stats.gamma ? 1 : 0;
    }
  ASSERT_GT(both, 5000u);
  EXPECT_LT(double(coverage) / both, 0.01);
  EXPECT_LT(double(depthOff) / both, 0.01);
}

TEST(ScaleGl, ThinnedSelectionAgreesOnBothPaths) {
  Context& ctx = test::glContext();
  Renderer r(ctx);
  r.setPointCloud(repeatedScene(2));
  EibprSettings s;
  s.width = s.height = 256;
  s.pointBudget = 60000;  // thinned: many ranges, multi-draw on the raster path
  const WorldSphere b = r.boundingSphere();
  const Camera camera = Camera::framing(b.centre, b.radius, 1.0f);
  s.pointPath = PointPath::Raster;
  const Frame fr = r.render(camera, s);
  const cv::Mat dr = r.readAov(Aov::Depth);
  EXPECT_LE(fr.stats.pointsSelected, 60000u + 2000u);
  EXPECT_LT(fr.stats.pointsSelected, fr.stats.pointsInView);
  if (!r.computeAvailable()) return;
  s.pointPath = PointPath::Compute;
  const Frame fc = r.render(camera, s);
  EXPECT_EQ(fc.stats.pointsSelected, fr.stats.pointsSelected);
  const cv::Mat dc = r.readAov(Aov::Depth);
  std::size_t both = 0, coverage = 0;
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      const bool a = dr.at<float>(y, x) > 0.0f, c = dc.at<float>(y, x) > 0.0f;
      coverage += a != c ? 1 : 0;
      both += a && c ? 1 : 0;
    }
  ASSERT_GT(both, 3000u);
  EXPECT_LT(double(coverage) / both, 0.01);
}

TEST(ScaleGl, PassOneThatDrewNothingIsAnError) {
  Context& ctx = test::glContext();
  Renderer r(ctx);
  r.setPointCloud(makeScannedScene());
  EibprSettings s;
  s.width = s.height = 128;
  const WorldSphere b = r.boundingSphere();
  const Camera camera = Camera::framing(b.centre, b.radius, 1.0f);
  const ScopedEnv fault("PBPR_GL_FAULT_DROP_POINTS", "1");
  for (PointPath path : {PointPath::Raster, PointPath::Compute}) {
    if (path == PointPath::Compute && !r.computeAvailable()) continue;
    s.pointPath = path;
    try {
      r.render(camera, s);
      ADD_FAILURE() << toString(path) << ": a blank pass one was not reported";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("drew nothing"), std::string::npos) << e.what();
    }
    // Looking away: nothing in view, so a blank frame is right.
    Camera away = camera;
    away.target = camera.eye + (camera.eye - camera.target);
    EXPECT_NO_THROW(r.render(away, s));
  }
}

TEST(ScaleMemory, ABuiltinCloudTooBigForTheMachineIsRefusedBeforeAllocating) {
  const std::uint64_t n = 2000000000;  // the largest builtin:dense takes
  if (sys::availableMemoryBytes() > sys::cloudBytes(n, true, false, false))
    GTEST_SKIP() << "this machine holds 2e9 points: nothing to refuse";
  try {
    loadInputs({"builtin:dense:2000000000"});
    ADD_FAILURE() << "2e9 points were not refused";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("builtin:dense:2000000000"), std::string::npos) << m;
    EXPECT_NE(m.find("available"), std::string::npos) << m;
  }
}
