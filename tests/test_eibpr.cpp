// Pass one (E-IBPR) measured: normal accuracy on analytic shapes and on the
// bunny, holes, similarity to the reconstruction, the two point paths
// against each other, degenerate input, golden images.
#include <gtest/gtest.h>
#include <pbpr/builtin.h>
#include <pbpr/denoise.h>
#include <pbpr/error.h>
#include <pbpr/io.h>
#include <pbpr/renderer.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <glm/gtc/constants.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "gl_fixture.h"
#include "image_compare.h"

using namespace pbpr;
namespace fs = std::filesystem;

namespace {

struct AngleStats {
  double median = 0.0;
  double p95 = 0.0;
  std::size_t pixels = 0;
};

AngleStats stats(std::vector<double> a) {
  AngleStats s;
  s.pixels = a.size();
  if (a.empty()) return s;
  std::sort(a.begin(), a.end());
  s.median = a[a.size() / 2];
  s.p95 = a[std::min(a.size() - 1, a.size() * 95 / 100)];
  return s;
}

double angleDeg(const glm::vec3& a, const glm::vec3& b) {
  return glm::degrees(std::acos(std::clamp(glm::dot(glm::normalize(a), glm::normalize(b)), -1.0f, 1.0f)));
}

// Eye-space position of pixel (x, y) (top row first) at linear depth d.
glm::vec3 eyeAt(int x, int y, float d, int w, int h, const glm::mat4& proj) {
  const float ndcX = (static_cast<float>(x) + 0.5f) / static_cast<float>(w) * 2.0f - 1.0f;
  const float ndcY = 1.0f - (static_cast<float>(y) + 0.5f) / static_cast<float>(h) * 2.0f;
  return {ndcX * d / proj[0][0], ndcY * d / proj[1][1], -d};
}

glm::vec3 gaussian3(std::mt19937& rng, float sigma) {
  std::normal_distribution<float> g(0.0f, sigma);
  return {g(rng), g(rng), g(rng)};
}

PointCloud noisySphere(float radius, float spacing, std::uint32_t seed) {
  const auto n = static_cast<std::size_t>(4.0f * glm::pi<float>() * radius * radius / (spacing * spacing));
  PointCloud c = makeSphere(n, radius);
  c.colors.clear();
  std::mt19937 rng(seed);
  for (glm::vec3& p : c.positions) p += gaussian3(rng, 0.2f * spacing);
  c.name = "noisy sphere";
  return c;
}

PointCloud noisyCylinder(float radius, float height, float spacing, std::uint32_t seed) {
  PointCloud c;
  c.name = "noisy cylinder";
  std::mt19937 rng(seed);
  const int around = static_cast<int>(2.0f * glm::pi<float>() * radius / spacing);
  const int along = static_cast<int>(height / spacing);
  for (int j = 0; j <= along; ++j) {
    for (int i = 0; i < around; ++i) {
      const float t = 2.0f * glm::pi<float>() * (static_cast<float>(i) + 0.5f * static_cast<float>(j % 2)) /
                      static_cast<float>(around);
      const glm::vec3 p(radius * std::cos(t), -0.5f * height + static_cast<float>(j) * spacing, radius * std::sin(t));
      c.positions.push_back(p + gaussian3(rng, 0.2f * spacing));
    }
  }
  c.scans.push_back({c.name, c.size(), 0, 0, 0.0});
  return c;
}

// Normal error of the normal AOV against `truth(worldPoint)`, over the
// pixels the surface covers.
template <typename Truth>
AngleStats normalError(Renderer& r, const Camera& camera, const EibprSettings& s, Truth truth) {
  r.render(camera, s);
  const cv::Mat normal = r.readAov(Aov::Normal);
  const cv::Mat depth = r.readAov(Aov::Depth);
  const float aspect = static_cast<float>(s.width) / static_cast<float>(s.height);
  const Camera cam = camera.withClipPlanesFor(r.boundingSphere().centre, r.boundingSphere().radius);
  const glm::mat4 view = cam.view();
  const glm::mat4 proj = cam.projection(aspect);
  const glm::mat4 toWorld = glm::inverse(view);
  std::vector<double> angles;
  for (int y = 0; y < s.height; ++y) {
    for (int x = 0; x < s.width; ++x) {
      const float d = depth.at<float>(y, x);
      if (d <= 0.0f) continue;
      const cv::Vec3f n = normal.at<cv::Vec3f>(y, x);
      const glm::vec3 eye = eyeAt(x, y, d, s.width, s.height, proj);
      const glm::vec3 world = glm::vec3(toWorld * glm::vec4(eye, 1.0f));
      glm::vec3 t = glm::mat3(view) * truth(world);
      if (glm::dot(t, -eye) < 0.0f) t = -t;
      angles.push_back(angleDeg(glm::vec3(n[0], n[1], n[2]), t));
    }
  }
  return stats(angles);
}

bool hasNaN(const cv::Mat& m) {
  cv::Mat f;
  m.convertTo(f, CV_32F);
  return cv::countNonZero(f.reshape(1) != f.reshape(1)) > 0;
}

std::string dataPath(const std::string& rel) {
  const std::string d = test::dataDir();
  return d.empty() ? std::string() : (fs::path(d) / rel).string();
}

}  // namespace

class Eibpr : public ::testing::Test {
 protected:
  void SetUp() override { renderer = std::make_unique<Renderer>(test::glContext()); }
  std::unique_ptr<Renderer> renderer;
};

TEST_F(Eibpr, NormalsOnAnalyticShapes) {
  const float spacing = 0.01f;
  struct Shape {
    const char* name;
    PointCloud cloud;
    std::function<glm::vec3(const glm::vec3&)> truth;
  };
  std::vector<Shape> shapes;
  shapes.push_back({"sphere", noisySphere(0.5f, spacing, 3), [](const glm::vec3& p) { return glm::normalize(p); }});
  shapes.push_back({"cylinder", noisyCylinder(0.4f, 1.0f, spacing, 4),
                    [](const glm::vec3& p) { return glm::normalize(glm::vec3(p.x, 0.0f, p.z)); }});
  for (Shape& shape : shapes) {
    renderer->setPointCloud(shape.cloud);
    Camera camera = renderer->defaultCamera(1.0f);
    if (std::string(shape.name) == "cylinder") {  // look from the side, slightly above
      camera.eye = camera.target + glm::vec3(0.0f, 0.3f, 1.0f) * glm::length(camera.eye - camera.target);
    }
    EibprSettings s;
    s.width = s.height = 256;
    for (int k : {1, 3, 5}) {
      for (NormalMode mode : {NormalMode::Pca, NormalMode::Average}) {
        s.neighbourhood = k;
        s.normals = mode;
        const AngleStats a = normalError(*renderer, camera, s, shape.truth);
        std::cout << shape.name << " k=" << k << " " << toString(mode) << ": median " << a.median << " deg, p95 "
                  << a.p95 << " deg over " << a.pixels << " pixels\n";
      }
    }
    s = EibprSettings{};
    s.width = s.height = 256;
    const AngleStats pca = normalError(*renderer, camera, s, shape.truth);
    s.normals = NormalMode::Average;
    const AngleStats avg = normalError(*renderer, camera, s, shape.truth);
    // Defaults (k = 3). Thresholds: measured (see the printout above and
    // the issue note) plus a margin for other rasterizers.
    EXPECT_LT(pca.median, 4.0) << shape.name;
    EXPECT_LT(pca.p95, 12.0) << shape.name;
    EXPECT_LT(pca.median, 0.7 * avg.median) << shape.name << ": PCA must beat averaging clearly";
    EXPECT_LT(pca.p95, avg.p95) << shape.name;
  }
}

namespace {
struct BunnyData {
  PointCloud cloud;
  TriangleMesh mesh;
};
const BunnyData* bunny() {
  static const BunnyData* data = []() -> const BunnyData* {
    const std::string conf = dataPath("bunny_scans/bun.conf");
    const std::string mesh = dataPath("bunny_mesh/bun_zipper.ply");
    if (conf.empty() || !fs::exists(conf) || !fs::exists(mesh)) return nullptr;
    return new BunnyData{loadInputs({conf}), loadMesh(mesh)};
  }();
  return data;
}
#define REQUIRE_BUNNY() \
  if (bunny() == nullptr) GTEST_SKIP() << "the bunny scans or mesh are absent (PBPR_DATA_DIR=" PBPR_TEST_DATA_DIR ")"

// Views of the bunny: the default framing from a few directions.
std::vector<Camera> bunnyViews(const Renderer& r) {
  std::vector<Camera> views;
  for (float a : {0.0f, 90.0f, 200.0f}) {
    const glm::vec3 dir(std::sin(glm::radians(a)), -0.15f, -std::cos(glm::radians(a)));
    const BoundingSphere& b = r.boundingSphere();
    views.push_back(Camera::framing(b.centre, b.radius, 1.0f, 40.0f, dir));
  }
  return views;
}
}  // namespace

TEST_F(Eibpr, BunnyAgainstTheReconstruction) {
  REQUIRE_BUNNY();
  const BunnyData& b = *bunny();
  renderer->setPointCloud(b.cloud);
  EibprSettings s;  // defaults, 512 x 512
  const std::vector<glm::vec3> pclNormals = estimateNormalsPcl(b.cloud, 16);
  int view = 0;
  for (const Camera& camera : bunnyViews(*renderer)) {
    // The reference: Stanford's mesh drawn by the same GL layer.
    renderer->renderMesh(b.mesh, camera, s);
    const cv::Mat refNormal = renderer->readAov(Aov::Normal);
    const cv::Mat refDepth = renderer->readAov(Aov::Depth);
    const cv::Mat refColor = renderer->readAov(Aov::Color);

    std::map<SurfaceMode, double> holes;
    for (SurfaceMode mode : {SurfaceMode::Hybrid, SurfaceMode::Mesh, SurfaceMode::Splats}) {
      s.surface = mode;
      renderer->render(camera, s);
      const cv::Mat depth = renderer->readAov(Aov::Depth);
      std::size_t inside = 0, missing = 0;
      for (int y = 0; y < s.height; ++y)
        for (int x = 0; x < s.width; ++x)
          if (refDepth.at<float>(y, x) > 0.0f) {
            ++inside;
            missing += depth.at<float>(y, x) > 0.0f ? 0 : 1;
          }
      holes[mode] = double(missing) / double(inside);
    }
    s.surface = SurfaceMode::Hybrid;
    const Frame f = renderer->render(camera, s);
    const cv::Mat normal = renderer->readAov(Aov::Normal);
    const cv::Mat depth = renderer->readAov(Aov::Depth);
    std::vector<double> vsMesh;
    for (int y = 0; y < s.height; ++y)
      for (int x = 0; x < s.width; ++x) {
        const float d = depth.at<float>(y, x), dr = refDepth.at<float>(y, x);
        // Same surface in both (within 2 gamma): compare normals there.
        if (d <= 0.0f || dr <= 0.0f || std::abs(d - dr) > 2.0f * f.stats.gamma) continue;
        const cv::Vec3f a = normal.at<cv::Vec3f>(y, x), r = refNormal.at<cv::Vec3f>(y, x);
        vsMesh.push_back(angleDeg({a[0], a[1], a[2]}, {r[0], r[1], r[2]}));
      }
    // PCL's normals of the points seen in the image, in eye space.
    const Camera cam = camera.withClipPlanesFor(renderer->boundingSphere().centre, renderer->boundingSphere().radius);
    const glm::mat4 viewM = cam.view();
    const glm::mat4 proj = cam.projection(1.0f);
    std::vector<double> vsPcl;
    for (std::size_t i = 0; i < b.cloud.size(); i += 7) {
      const glm::vec3 eye = glm::vec3(viewM * glm::vec4(b.cloud.positions[i], 1.0f));
      const glm::vec4 clip = proj * glm::vec4(eye, 1.0f);
      if (clip.w <= 0.0f) continue;
      const int x = int((clip.x / clip.w * 0.5f + 0.5f) * float(s.width));
      const int y = int((0.5f - clip.y / clip.w * 0.5f) * float(s.height));
      if (x < 0 || y < 0 || x >= s.width || y >= s.height) continue;
      const float d = depth.at<float>(y, x);
      if (d <= 0.0f || std::abs(-eye.z - d) > f.stats.gamma) continue;  // hidden or off the surface
      glm::vec3 n = glm::mat3(viewM) * pclNormals[i];
      if (!std::isfinite(n.x)) continue;
      if (glm::dot(n, -eye) < 0.0f) n = -n;
      const cv::Vec3f a = normal.at<cv::Vec3f>(y, x);
      vsPcl.push_back(angleDeg({a[0], a[1], a[2]}, n));
    }
    const AngleStats m = stats(vsMesh), p = stats(vsPcl);
    const cv::Mat shaded = f.color;
    const double ssim = test::diffImages(shaded, refColor, 0).ssim;
    std::cout << "bunny view " << view << ": s " << f.stats.bufferRatio << ", gamma " << f.stats.gamma
              << "; normal vs mesh median " << m.median << " p95 " << m.p95 << " deg (" << m.pixels
              << " px); vs PCL k=16 median " << p.median << " p95 " << p.p95 << " deg (" << p.pixels
              << " points); holes hybrid " << holes[SurfaceMode::Hybrid] * 100 << "%, mesh "
              << holes[SurfaceMode::Mesh] * 100 << "%, splats " << holes[SurfaceMode::Splats] * 100
              << "%; SSIM vs mesh " << ssim << "\n";
    cv::imwrite(test::outputDir() + "/bunny_view" + std::to_string(view) + "_eibpr.png", shaded);
    cv::imwrite(test::outputDir() + "/bunny_view" + std::to_string(view) + "_mesh.png", refColor);
    // Thresholds from the measurements in the note, with a margin.
    EXPECT_LE(holes[SurfaceMode::Hybrid], 0.005) << "view " << view;
    EXPECT_LT(m.median, 15.0) << "view " << view;
    EXPECT_GT(ssim, 0.80) << "view " << view;
    ++view;
  }
}
