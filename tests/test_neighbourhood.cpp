// Pass one's PCA neighbourhood on samplings nobody tuned for: the same unit
// sphere sampled four ways (scan lines, uniform random, blue noise, 4:1
// anisotropic), and the bunny against its reconstruction. The normal error
// of the shaded surface against the truth, at the default neighbourhood and
// at fixed k (the figures of docs/eibpr.md).

#include <gtest/gtest.h>
#include <pbpr/error.h>
#include <pbpr/io.h>
#include <pbpr/renderer.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <glm/gtc/constants.hpp>
#include <iostream>
#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "support/angle_stats.h"
#include "support/gl_fixture.h"
#include "support/image_compare.h"

using namespace pbpr;
namespace fs = std::filesystem;

namespace {

using Errors = test::AngleStats;
using test::angleDeg;

Errors summary(std::vector<double> a) {
  return test::angleStats(std::move(a));
}

constexpr std::size_t kPoints = 300000;

// The samplings of the unit sphere, kPoints each, with Gaussian noise of
// 0.2 x the mean spacing (sqrt(area / points)).
enum class Sampling { ScanLines, Random, BlueNoise, Anisotropic };
const char* name(Sampling s) {
  switch (s) {
    case Sampling::ScanLines: return "scan lines";
    case Sampling::Random: return "uniform random";
    case Sampling::BlueNoise: return "blue noise";
    case Sampling::Anisotropic: return "anisotropic 4:1";
  }
  return "?";
}

PointCloud sampledSphere(Sampling sampling) {
  PointCloud c;
  c.name = name(sampling);
  std::mt19937 rng(11);
  const double spacing = std::sqrt(4.0 * glm::pi<double>() / kPoints);
  std::normal_distribution<float> noise(0.0f, static_cast<float>(0.2 * spacing));
  auto add = [&](glm::dvec3 p) {
    p = glm::normalize(p);
    c.positions.emplace_back(glm::vec3(p) + glm::vec3(noise(rng), noise(rng), noise(rng)));
  };
  switch (sampling) {
    case Sampling::Random: {
      std::normal_distribution<double> g(0.0, 1.0);
      for (std::size_t i = 0; i < kPoints; ++i) add({g(rng), g(rng), g(rng)});
      break;
    }
    case Sampling::BlueNoise: {
      // The Fibonacci lattice: near-even spacing without a grid's rows.
      const double golden = glm::pi<double>() * (3.0 - std::sqrt(5.0));
      for (std::size_t i = 0; i < kPoints; ++i) {
        const double y = 1.0 - 2.0 * (static_cast<double>(i) + 0.5) / kPoints;
        const double r = std::sqrt(1.0 - y * y);
        const double t = golden * static_cast<double>(i);
        add({r * std::cos(t), y, r * std::sin(t)});
      }
      break;
    }
    case Sampling::ScanLines:
    case Sampling::Anisotropic: {
      // Latitude rows (a rotating line scanner): rows `aspect` times as far
      // apart as the points along them, the same mean spacing.
      const double aspect = sampling == Sampling::Anisotropic ? 4.0 : 1.0;
      const double along = spacing / std::sqrt(aspect);
      const double across = spacing * std::sqrt(aspect);
      const int rows = static_cast<int>(glm::pi<double>() / across);
      for (int j = 0; j < rows; ++j) {
        const double lat = -0.5 * glm::pi<double>() + (j + 0.5) * glm::pi<double>() / rows;
        const int n =
            std::max(1, static_cast<int>(2.0 * glm::pi<double>() * std::cos(lat) / along));
        for (int i = 0; i < n; ++i) {
          const double lon = 2.0 * glm::pi<double>() * (i + 0.5 * (j % 2)) / n;
          add({std::cos(lat) * std::cos(lon), std::sin(lat), std::cos(lat) * std::sin(lon)});
        }
      }
      break;
    }
  }
  c.scans.push_back({c.name, c.size(), 0, 0, 0.0});
  return c;
}

// Normal error (degrees) of the normal AOV against the sphere's radial
// normal at each covered pixel, from the camera of docs/eibpr.md: (0, 0, 4)
// toward the centre, fov 40, 512 x 512.
Errors sphereError(Renderer& r, const EibprSettings& s) {
  Camera cam;
  cam.eye = {0.0, 0.0, 4.0};
  cam.target = {0.0, 0.0, 0.0};
  cam.fovYDegrees = 40.0f;
  r.render(cam, s);
  const cv::Mat normal = r.readAov(Aov::Normal);
  const cv::Mat depth = r.readAov(Aov::Depth);
  const float t = std::tan(glm::radians(cam.fovYDegrees) * 0.5f);
  std::vector<double> angles;
  for (int y = 0; y < s.height; ++y) {
    for (int x = 0; x < s.width; ++x) {
      const float d = depth.at<float>(y, x);
      if (d <= 0.0f) continue;
      const float nx = ((x + 0.5f) / s.width * 2.0f - 1.0f) * t;
      const float ny = (1.0f - (y + 0.5f) / s.height * 2.0f) * t;
      const glm::vec3 eye(nx * d, ny * d, -d);  // eye space; the view is a translation by -4 z
      const glm::vec3 truth = eye + glm::vec3(0.0f, 0.0f, 4.0f);
      const cv::Vec3f n = normal.at<cv::Vec3f>(y, x);
      angles.push_back(angleDeg({n[0], n[1], n[2]}, truth));
    }
  }
  return summary(angles);
}

// Median points per fit (the resolved buffer's eigen .w) over valid pixels.
double medianSupport(const Renderer& r) {
  const std::vector<cv::Mat> resolved = r.readClusterBuffer();
  std::vector<double> n;
  for (int y = 0; y < resolved[4].rows; ++y)
    for (int x = 0; x < resolved[4].cols; ++x)
      if (resolved[3].at<cv::Vec4f>(y, x)[3] > 0.0f)
        n.push_back(resolved[4].at<cv::Vec4f>(y, x)[3]);
  if (n.empty()) return 0.0;
  std::nth_element(n.begin(), n.begin() + static_cast<std::ptrdiff_t>(n.size() / 2), n.end());
  return n[n.size() / 2];
}

// The bunny scans against Stanford's reconstruction, from docs/eibpr.md's view
// (eye 0, 0.11, 0.35 toward the bunny's centre, fov 35): the normal AOV
// against the mesh's where both show the same surface (depths within 2
// gamma).
Errors bunnyError(Renderer& r, const TriangleMesh& mesh, const EibprSettings& s,
                  Renderer::MeshShading shading, double* support) {
  Camera cam;
  cam.eye = {0.0, 0.11, 0.35};
  cam.target = r.boundingSphere().centre;
  cam.fovYDegrees = 35.0f;
  r.renderMesh(mesh, cam, s, shading);
  const cv::Mat refNormal = r.readAov(Aov::Normal);
  const cv::Mat refDepth = r.readAov(Aov::Depth);
  const Frame f = r.render(cam, s);
  if (support) *support = medianSupport(r);
  const cv::Mat normal = r.readAov(Aov::Normal);
  const cv::Mat depth = r.readAov(Aov::Depth);
  std::vector<double> angles;
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      const float d = depth.at<float>(y, x), dr = refDepth.at<float>(y, x);
      if (d <= 0.0f || dr <= 0.0f || std::abs(d - dr) > 2.0f * f.stats.gamma) continue;
      const cv::Vec3f a = normal.at<cv::Vec3f>(y, x), b = refNormal.at<cv::Vec3f>(y, x);
      angles.push_back(angleDeg({a[0], a[1], a[2]}, {b[0], b[1], b[2]}));
    }
  return summary(angles);
}

std::string dataFile(const std::string& rel) {
  const std::string d = test::dataDir();
  return d.empty() ? std::string() : (fs::path(d) / rel).string();
}

}  // namespace

class Neighbourhood : public ::testing::Test {
 protected:
  void SetUp() override { renderer = std::make_unique<Renderer>(test::glContext()); }
  std::unique_ptr<Renderer> renderer;
};

// The unit sphere's disc seen from (0, 0, 4) at fov 40 and 512 x 512:
// radius tan(asin(1/4)) / tan(20 deg) x 256 pixels.
double sphereDiscPixels() {
  const double r = std::tan(std::asin(0.25)) / std::tan(glm::radians(20.0)) * 256.0;
  return glm::pi<double>() * r * r;
}

// The figures of docs/eibpr.md's table, with margins: the adaptive
// neighbourhood (the default) fits its target of 40 points on every
// sampling and keeps the error low there (measured at most 1.1 / 4.3
// degrees, median / p95); the fixed 3 x 3 block, whose points per fit
// follow the sampling (9 to 26), is worse on each, and far worse on the
// random and anisotropic ones (4.3 and 6.8 degrees); a fixed 7 x 7 block
// smooths the sphere more (0.47 degrees on the regular samplings) but blurs
// the bunny's detail (BunnyAgainstItsReconstruction): the adaptive median
// stays within twice its.
TEST_F(Neighbourhood, SpheresSampledFourWays) {
  for (Sampling sampling :
       {Sampling::ScanLines, Sampling::Random, Sampling::BlueNoise, Sampling::Anisotropic}) {
    SCOPED_TRACE(name(sampling));
    renderer->setPointCloud(sampledSphere(sampling));
    std::map<int, Errors> error;
    std::map<int, double> support;
    for (int k : {0, 3, 7}) {
      EibprSettings s;
      s.neighbourhood = k;  // 0: adaptive
      error[k] = sphereError(*renderer, s);
      support[k] = medianSupport(*renderer);
      std::cout << "support " << support[k] << "; " << name(sampling) << " k "
                << (k == 0 ? std::string("adaptive") : std::to_string(k)) << ": median "
                << error[k].median << " p95 " << error[k].p95 << " (" << error[k].pixels
                << " px)\n";
      // The whole disc is surface at every k (splats widen it by a pixel).
      EXPECT_NEAR(static_cast<double>(error[k].pixels), sphereDiscPixels(),
                  0.05 * sphereDiscPixels())
          << "k " << k;
    }
    EXPECT_GE(support[0], 36.0);
    EXPECT_LT(error[0].median, 1.5);
    EXPECT_LT(error[0].p95, 5.0);
    EXPECT_LT(error[0].median, error[3].median);
    EXPECT_LT(error[0].p95, error[3].p95);
    EXPECT_LT(error[0].median, 2.0 * error[7].median);
  }
}

TEST_F(Neighbourhood, BunnyAgainstItsReconstruction) {
  const std::string conf = dataFile("bunny_scans/bun.conf");
  const std::string mesh = dataFile("bunny_mesh/bun_zipper.ply");
  if (conf.empty() || !fs::exists(conf) || !fs::exists(mesh))
    GTEST_SKIP() << "the bunny scans or mesh are absent (PBPR_DATA_DIR=" PBPR_TEST_DATA_DIR ")";
  renderer->setPointCloud(loadInputs({conf}));
  const TriangleMesh zipper = loadMesh(mesh);
  // The reference drawn smooth (the surface its 69,000 triangles
  // approximate) and flat (the facets: each triangle's normal also carries
  // the reconstruction's own noise, a few degrees from its neighbours', and
  // at this distance a triangle covers about 3 pixels). Measured: adaptive
  // 1.9 / 9.5 smooth, 3.9 / 14.2 flat; k = 5 2.9 smooth, k = 7 4.8.
  using Shading = Renderer::MeshShading;
  for (Shading shading : {Shading::Smooth, Shading::Flat})
    for (int k : {0, 3, 5, 7}) {
      EibprSettings s;
      s.neighbourhood = k;  // 0: adaptive
      double support = 0.0;
      const Errors e = bunnyError(*renderer, zipper, s, shading, &support);
      if (k == 0) {
        // The bunny's scans are dense (70 points in the 3 x 3 block), so the
        // adaptive neighbourhood (the default) stays at 3 x 3. The target,
        // a median of 3.0 degrees, holds against the smooth
        // reconstruction (1.9, margin for drivers); against its facets the
        // median is 3.9 (docs/eibpr.md).
        EXPECT_LE(e.median, shading == Shading::Smooth ? 2.3 : 4.2);
        EXPECT_GE(support, 40.0);
      }
      // A fixed large k reaches across the bunny's detail (what the
      // adaptive choice avoids): the comparison can tell neighbourhoods apart.
      if (k == 7 && shading == Shading::Smooth) {
        EXPECT_GT(e.median, 3.5);
      }
      std::cout << "support " << support << "; bunny against the "
                << (shading == Shading::Smooth ? "smooth" : "flat") << " mesh, k "
                << (k == 0 ? std::string("adaptive") : std::to_string(k)) << ": median " << e.median
                << " p95 " << e.p95 << " (" << e.pixels << " px)\n";
    }
}
