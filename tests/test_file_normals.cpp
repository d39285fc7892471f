// Normals from the file (NormalMode::File, --normals file) against PCA: a
// sphere with exact normals, its positions noisy along the normal, written
// as a PLY with nx ny nz and read back; both normal AOVs against each other
// and against the analytic normal, on both point paths. Also a cloud
// without normals asked for them.
#include <gtest/gtest.h>
#include <pbpr/error.h>
#include <pbpr/io.h>
#include <pbpr/renderer.h>

#include <cmath>
#include <cstdio>
#include <glm/gtc/constants.hpp>
#include <random>
#include <string>
#include <vector>

#include "angle_stats.h"
#include "gl_fixture.h"
#include "image_compare.h"

using namespace pbpr;

namespace {

// A unit sphere of n points, uniform over its area, each moved along its
// normal by Gaussian noise of `noise` x the mean spacing; the normals exact.
PointCloud sphereWithNormals(std::size_t n, float noise, std::uint32_t seed) {
  PointCloud c;
  c.name = "sphere with normals";
  std::mt19937 rng(seed);
  std::normal_distribution<float> g(0.0f, 1.0f);
  const float spacing = std::sqrt(4.0f * glm::pi<float>() / static_cast<float>(n));
  for (std::size_t i = 0; i < n; ++i) {
    glm::vec3 d(g(rng), g(rng), g(rng));
    d = glm::normalize(d);
    c.positions.push_back(d * (1.0f + noise * spacing * g(rng)));
    c.normals.push_back(d);
  }
  c.scans.push_back({c.name, c.size(), 0, 0, 0.0});
  return c;
}

// The normal AOV and, per covered pixel, the analytic normal (eye space).
struct NormalImage {
  cv::Mat normal;
  std::vector<glm::vec3> truth;  // per pixel, 0 where uncovered
};

NormalImage renderNormals(Renderer& r, const Camera& camera, const EibprSettings& s) {
  r.render(camera, s);
  NormalImage out;
  out.normal = r.readAov(Aov::Normal);
  const cv::Mat depth = r.readAov(Aov::Depth);
  const Camera cam = camera.withClipPlanesFor(r.boundingSphere().centre, r.boundingSphere().radius);
  const glm::mat4 view = cam.view();
  const glm::mat4 proj = cam.projection(static_cast<float>(s.width) / static_cast<float>(s.height));
  const glm::mat4 toWorld = glm::inverse(view);
  out.truth.assign(static_cast<std::size_t>(s.width * s.height), glm::vec3(0.0f));
  for (int y = 0; y < s.height; ++y) {
    for (int x = 0; x < s.width; ++x) {
      const float d = depth.at<float>(y, x);
      if (d <= 0.0f) continue;
      const glm::vec3 eye = test::eyePointOfPixel(proj, x, y, s.width, s.height, d);
      const glm::vec3 world = glm::vec3(toWorld * glm::vec4(eye, 1.0f));
      glm::vec3 t = glm::mat3(view) * glm::normalize(world);  // the sphere's centre is 0
      if (glm::dot(t, -eye) < 0.0f) t = -t;
      out.truth[static_cast<std::size_t>(y * s.width + x)] = t;
    }
  }
  return out;
}

glm::vec3 at(const cv::Mat& m, std::size_t i) {
  const cv::Vec3f v = m.at<cv::Vec3f>(static_cast<int>(i));
  return {v[0], v[1], v[2]};
}

test::AngleStats versusTruth(const NormalImage& a) {
  std::vector<double> angles;
  for (std::size_t i = 0; i < a.truth.size(); ++i) {
    if (a.truth[i] == glm::vec3(0.0f) || at(a.normal, i) == glm::vec3(0.0f)) continue;
    angles.push_back(test::angleDeg(at(a.normal, i), a.truth[i]));
  }
  return test::angleStats(angles);
}

test::AngleStats between(const NormalImage& a, const NormalImage& b) {
  std::vector<double> angles;
  for (std::size_t i = 0; i < a.truth.size(); ++i) {
    if (at(a.normal, i) == glm::vec3(0.0f) || at(b.normal, i) == glm::vec3(0.0f)) continue;
    angles.push_back(test::angleDeg(at(a.normal, i), at(b.normal, i)));
  }
  return test::angleStats(angles);
}

}  // namespace

// Range noise of 0.3 x the spacing tilts PCA's planes; the file's normals
// are exact, so their average misses the analytic normal only by how far
// the neighbourhood spans the curved surface (and the AOV's 16 bits).
TEST(FileNormals, ExactNormalsFromAPlyBeatPcaOnANoisySphere) {
  const std::string ply = test::scratchDir("file_normals") + "/sphere_normals.ply";
  writePointCloudPly(ply, sphereWithNormals(200000, 0.3f, 5));
  PointCloud cloud = loadInput(ply);
  ASSERT_TRUE(cloud.hasNormals());
  Renderer r(test::glContext());
  r.setPointCloud(std::move(cloud));
  const Camera camera = r.defaultCamera(1.0f);
  std::vector<PointPath> paths = {PointPath::Raster};
  if (r.computeAvailable()) paths.push_back(PointPath::Compute);
  for (PointPath path : paths) {
    SCOPED_TRACE(std::string(toString(path)));
    EibprSettings s;
    s.width = s.height = 384;
    s.pointPath = path;
    s.normals = NormalMode::Pca;
    const NormalImage pca = renderNormals(r, camera, s);
    s.normals = NormalMode::File;
    const NormalImage file = renderNormals(r, camera, s);
    const test::AngleStats pcaErr = versusTruth(pca), fileErr = versusTruth(file),
                           apart = between(pca, file);
    std::printf(
        "[ figures  ] %s path: pca vs file median %.2f deg (p95 %.2f); against the "
        "analytic normal: pca %.2f (p95 %.2f), file %.2f (p95 %.2f) deg, %zu pixels\n",
        std::string(toString(path)).c_str(), apart.median, apart.p95, pcaErr.median, pcaErr.p95,
        fileErr.median, fileErr.p95, fileErr.pixels);
    ASSERT_GT(fileErr.pixels, 60000u);
    EXPECT_LT(fileErr.median, 0.5) << "the file's exact normals, averaged";
    EXPECT_LT(fileErr.p95, 2.0);
    EXPECT_LT(fileErr.median, 0.5 * pcaErr.median) << "the file's normals beat PCA on noise";
    EXPECT_GT(apart.median, 0.5 * pcaErr.median) << "the two modes differ as PCA errs";
  }
}

TEST(FileNormals, ACloudWithoutNormalsIsAnErrorNamingIt) {
  PointCloud c = sphereWithNormals(5000, 0.0f, 1);
  c.normals.clear();
  c.name = "plain.ply";
  Renderer r(test::glContext());
  r.setPointCloud(std::move(c));
  EibprSettings s;
  s.width = s.height = 64;
  s.normals = NormalMode::File;
  try {
    r.render(r.defaultCamera(1.0f), s);
    FAIL() << "no error";
  } catch (const UsageError&) {
    FAIL() << "a data error (exit 1), not a usage error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("plain.ply has no normals"), std::string::npos)
        << e.what();
  }
}
