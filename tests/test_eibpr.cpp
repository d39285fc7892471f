// Pass one (E-IBPR) measured: normal accuracy on analytic shapes and on the
// bunny, holes, similarity to the reconstruction, the two point paths
// against each other, degenerate input, golden images.
#include <gtest/gtest.h>
#include <pbpr/builtin.h>
#include <pbpr/denoise.h>
#include <pbpr/error.h>
#include <pbpr/io.h>
#include <pbpr/point_frames.h>
#include <pbpr/renderer.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <glm/gtc/constants.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <utility>
#include <vector>

#include "angle_stats.h"
#include "gl_fixture.h"
#include "image_compare.h"

using namespace pbpr;
namespace fs = std::filesystem;

namespace {

using test::angleDeg;
using test::AngleStats;

AngleStats stats(std::vector<double> a) {
  return test::angleStats(std::move(a));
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
  const auto n =
      static_cast<std::size_t>(4.0f * glm::pi<float>() * radius * radius / (spacing * spacing));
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
      const float t = 2.0f * glm::pi<float>() *
                      (static_cast<float>(i) + 0.5f * static_cast<float>(j % 2)) /
                      static_cast<float>(around);
      const glm::vec3 p(radius * std::cos(t), -0.5f * height + static_cast<float>(j) * spacing,
                        radius * std::sin(t));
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
  shapes.push_back({"sphere", noisySphere(0.5f, spacing, 3),
                    [](const glm::vec3& p) { return glm::normalize(p); }});
  shapes.push_back({"cylinder", noisyCylinder(0.4f, 1.0f, spacing, 4),
                    [](const glm::vec3& p) { return glm::normalize(glm::vec3(p.x, 0.0f, p.z)); }});
  for (Shape& shape : shapes) {
    renderer->setPointCloud(shape.cloud);
    Camera camera = renderer->defaultCamera(1.0f);
    if (std::string(shape.name) == "cylinder") {  // look from the side, slightly above
      camera.eye =
          camera.target + glm::dvec3(0.0, 0.3, 1.0) * glm::length(camera.eye - camera.target);
    }
    EibprSettings s;
    s.width = s.height = 256;
    for (int k : {1, 3, 5}) {
      for (NormalMode mode : {NormalMode::Pca, NormalMode::Average}) {
        s.neighbourhood = k;
        s.normals = mode;
        const AngleStats a = normalError(*renderer, camera, s, shape.truth);
        std::cout << shape.name << " k=" << k << " " << toString(mode) << ": median " << a.median
                  << " deg, p95 " << a.p95 << " deg over " << a.pixels << " pixels\n";
      }
    }
    s = EibprSettings{};
    s.width = s.height = 256;
    const AngleStats pca = normalError(*renderer, camera, s, shape.truth);
    s.normals = NormalMode::Average;
    const AngleStats avg = normalError(*renderer, camera, s, shape.truth);
    // Defaults (k = 3). Thresholds: measured (see the printout above and
    // docs/eibpr.md, "Measured") plus a margin for other rasterizers.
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
#define REQUIRE_BUNNY()   \
  if (bunny() == nullptr) \
  GTEST_SKIP() << "the bunny scans or mesh are absent (PBPR_DATA_DIR=" PBPR_TEST_DATA_DIR ")"

// Views of the bunny: the default framing from a few directions.
std::vector<Camera> bunnyViews(const Renderer& r) {
  std::vector<Camera> views;
  for (float a : {0.0f, 90.0f, 200.0f}) {
    const glm::vec3 dir(std::sin(glm::radians(a)), -0.15f, -std::cos(glm::radians(a)));
    const WorldSphere b = r.boundingSphere();
    views.push_back(Camera::framing(b.centre, b.radius, 1.0f, 40.0f, dir));
  }
  return views;
}
// The share of the mesh's pixels (its depth > 0) each surface mode leaves
// empty; `s.surface` is back at Hybrid after.
std::map<SurfaceMode, double> holesInsideMesh(Renderer& renderer, const Camera& camera,
                                              EibprSettings& s, const cv::Mat& refDepth) {
  std::map<SurfaceMode, double> holes;
  for (SurfaceMode mode : {SurfaceMode::Hybrid, SurfaceMode::Mesh, SurfaceMode::Splats}) {
    s.surface = mode;
    renderer.render(camera, s);
    const cv::Mat depth = renderer.readAov(Aov::Depth);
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
  return holes;
}

// Pass one's and the mesh's normal and depth AOVs of one view.
struct ViewAovs {
  cv::Mat normal, depth, refNormal, refDepth;
};

// PCL's normals against ours and against the mesh's, in degrees.
struct PclAngles {
  std::vector<double> vsOurs, vsMesh;
};

// PCL's normals of every 7th point seen in the image (on pass one's surface,
// within gamma), in eye space, against pass one's normal there and, where
// the mesh shows the same surface, against the mesh's: how near the scans'
// best local fit comes to the reconstruction at all.
PclAngles comparePclNormals(const Renderer& renderer, const Camera& camera, const PointCloud& cloud,
                            const std::vector<glm::vec3>& pclNormals, const ViewAovs& aov,
                            float gamma) {
  const Camera cam =
      camera.withClipPlanesFor(renderer.boundingSphere().centre, renderer.boundingSphere().radius);
  const glm::mat4 viewM = cam.view();
  const glm::mat4 proj = cam.projection(1.0f);
  const int width = aov.depth.cols, height = aov.depth.rows;
  PclAngles out;
  for (std::size_t i = 0; i < cloud.size(); i += 7) {
    const glm::vec3 eye = glm::vec3(viewM * glm::vec4(cloud.positions[i], 1.0f));
    const glm::vec4 clip = proj * glm::vec4(eye, 1.0f);
    if (clip.w <= 0.0f) continue;
    const int x = int((clip.x / clip.w * 0.5f + 0.5f) * float(width));
    const int y = int((0.5f - clip.y / clip.w * 0.5f) * float(height));
    if (x < 0 || y < 0 || x >= width || y >= height) continue;
    const float d = aov.depth.at<float>(y, x);
    if (d <= 0.0f || std::abs(-eye.z - d) > gamma) continue;  // hidden or off the surface
    glm::vec3 n = glm::mat3(viewM) * pclNormals[i];
    if (!std::isfinite(n.x)) continue;
    if (glm::dot(n, -eye) < 0.0f) n = -n;
    const cv::Vec3f a = aov.normal.at<cv::Vec3f>(y, x);
    out.vsOurs.push_back(angleDeg({a[0], a[1], a[2]}, n));
    const cv::Vec3f r = aov.refNormal.at<cv::Vec3f>(y, x);
    const float dr = aov.refDepth.at<float>(y, x);
    if (dr > 0.0f && std::abs(dr - d) < gamma)
      out.vsMesh.push_back(angleDeg({r[0], r[1], r[2]}, n));
  }
  return out;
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

    std::map<SurfaceMode, double> holes = holesInsideMesh(*renderer, camera, s, refDepth);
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
    const PclAngles pcl = comparePclNormals(*renderer, camera, b.cloud, pclNormals,
                                            {normal, depth, refNormal, refDepth}, f.stats.gamma);
    const AngleStats m = stats(vsMesh), p = stats(pcl.vsOurs), pm = stats(pcl.vsMesh);
    const cv::Mat shaded = f.color;
    const double ssim = test::diffImages(shaded, refColor, 0).ssim;
    std::cout << "bunny view " << view << ": s " << f.stats.bufferRatio << ", gamma "
              << f.stats.gamma << "; normal vs mesh median " << m.median << " p95 " << m.p95
              << " deg (" << m.pixels << " px); vs PCL k=16 median " << p.median << " p95 " << p.p95
              << " deg (" << p.pixels << " points); PCL k=16 vs mesh median " << pm.median
              << " deg; holes hybrid " << holes[SurfaceMode::Hybrid] * 100 << "%, mesh "
              << holes[SurfaceMode::Mesh] * 100 << "%, splats " << holes[SurfaceMode::Splats] * 100
              << "%; SSIM vs mesh " << ssim << "\n";
    cv::imwrite(test::outputDir() + "/bunny_view" + std::to_string(view) + "_eibpr.png", shaded);
    cv::imwrite(test::outputDir() + "/bunny_view" + std::to_string(view) + "_mesh.png", refColor);
    // Thresholds from the measurements in docs/eibpr.md, with a margin.
    // Holes: at most 0.1%; measured 0%, 0% and 0.003%. They come back when
    // a cell without a joined diagonal lacks splats at any corner, when the
    // splats behind occluders do not reach under them, or when a filled
    // hole leaves its own pixel ray (0.009% to 0.33%).
    EXPECT_LE(holes[SurfaceMode::Hybrid], 0.001) << "view " << view;
    // Against the smooth reconstruction (Renderer::MeshShading::Smooth):
    // measured 1.8, 2.1 and 1.7 degrees (3.8-4.1 against its facets); the
    // target is 3.0.
    EXPECT_LT(m.median, 2.6) << "view " << view;
    EXPECT_GT(ssim, 0.80) << "view " << view;
    ++view;
  }
}

TEST_F(Eibpr, RasterAndComputePathsAgree) {
  if (!renderer->computeAvailable())
    GTEST_SKIP() << "no OpenGL 4.3: only the raster path exists here";
  renderer->setPointCloud(makeScannedScene());
  EibprSettings s;
  s.width = s.height = 256;
  for (float angle : {0.0f, 130.0f}) {
    const WorldSphere b = renderer->boundingSphere();
    const Camera camera =
        Camera::framing(b.centre, b.radius, 1.0f, 40.0f,
                        {std::sin(glm::radians(angle)), -0.3f, -std::cos(glm::radians(angle))});
    s.pointPath = PointPath::Raster;
    const Frame fr = renderer->render(camera, s);
    ASSERT_EQ(fr.stats.pointPath, PointPath::Raster);
    const cv::Mat nr = renderer->readAov(Aov::Normal), dr = renderer->readAov(Aov::Depth),
                  cr = renderer->readAov(Aov::Count);
    s.pointPath = PointPath::Compute;
    const Frame fc = renderer->render(camera, s);
    ASSERT_EQ(fc.stats.pointPath, PointPath::Compute);
    const cv::Mat nc = renderer->readAov(Aov::Normal), dc = renderer->readAov(Aov::Depth),
                  cc = renderer->readAov(Aov::Count);
    // The paths differ only in how a point finds its pixel at pixel borders
    // (rasterization rule vs floor) and in fixed-point rounding, so the
    // G-buffers agree almost everywhere: compare where both cover.
    std::size_t both = 0, coverageDiffers = 0, normalOff = 0, depthOff = 0, countOff = 0;
    std::vector<double> angles;
    for (int y = 0; y < s.height; ++y)
      for (int x = 0; x < s.width; ++x) {
        const bool a = dr.at<float>(y, x) > 0.0f, c = dc.at<float>(y, x) > 0.0f;
        if (a != c) ++coverageDiffers;
        if (!a || !c) continue;
        ++both;
        const cv::Vec3f u = nr.at<cv::Vec3f>(y, x), v = nc.at<cv::Vec3f>(y, x);
        const double ang = angleDeg({u[0], u[1], u[2]}, {v[0], v[1], v[2]});
        angles.push_back(ang);
        normalOff += ang > 5.0 ? 1 : 0;
        depthOff += std::abs(dr.at<float>(y, x) - dc.at<float>(y, x)) > fr.stats.gamma ? 1 : 0;
        // A point on a pixel border may land on either side: counts agree
        // within a point and a quarter.
        const float ca = cr.at<float>(y, x), cb = cc.at<float>(y, x);
        countOff += std::abs(ca - cb) > 1.0f + 0.25f * std::max(ca, cb) ? 1 : 0;
      }
    const AngleStats a = stats(angles);
    std::cout << "raster vs compute at " << angle << " deg: " << both << " px, coverage differs "
              << 100.0 * coverageDiffers / both << "%, normals median " << a.median
              << " deg, >5 deg " << 100.0 * normalOff / both << "%, depth > gamma "
              << 100.0 * depthOff / both << "%, count differs " << 100.0 * countOff / both
              << "%; frame " << fr.stats.totalMs << " vs " << fc.stats.totalMs << " ms\n";
    EXPECT_LT(double(coverageDiffers) / both, 0.01);
    EXPECT_LT(a.median, 0.5);
    EXPECT_LT(double(normalOff) / both, 0.02);
    EXPECT_LT(double(depthOff) / both, 0.01);
    EXPECT_LT(double(countOff) / both, 0.05);
  }
}

TEST_F(Eibpr, DegenerateInputNeverGivesNaN) {
  auto check = [&](const PointCloud& cloud, const Camera* camera, EibprSettings s,
                   const char* what) {
    SCOPED_TRACE(what);
    renderer->setPointCloud(cloud);
    const Camera cam =
        camera != nullptr ? *camera : renderer->defaultCamera(float(s.width) / float(s.height));
    for (PointPath path : {PointPath::Raster, PointPath::Compute}) {
      if (path == PointPath::Compute && !renderer->computeAvailable()) continue;
      s.pointPath = path;
      const Frame f = renderer->render(cam, s);
      EXPECT_EQ(f.color.cols, s.width);
      for (Aov aov : {Aov::Normal, Aov::Depth, Aov::E1, Aov::Count}) {
        EXPECT_FALSE(hasNaN(renderer->readAov(aov))) << toString(aov) << " " << toString(path);
      }
      for (const cv::Mat& m : renderer->readClusterBuffer())
        EXPECT_FALSE(hasNaN(m)) << toString(path);
    }
  };
  EibprSettings s;
  s.width = s.height = 64;
  // One or two points fit no surface: refused, naming the cloud (a blank
  // frame otherwise).
  PointCloud one;
  one.name = "one.ply";
  one.positions = {{0.0f, 0.0f, 0.0f}};
  PointCloud two = one;
  two.positions.push_back({0.1f, 0.0f, 0.0f});
  for (const PointCloud* few : {&one, &two}) {
    renderer->setPointCloud(*few);
    try {
      renderer->render(renderer->defaultCamera(1.0f), s);
      ADD_FAILURE() << few->size() << " points: no error";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("one.ply: "), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("at least 3 points"), std::string::npos) << e.what();
    }
  }
  PointCloud line;
  for (int i = 0; i < 500; ++i) line.positions.emplace_back(0.01f * i, 0.0f, 0.0f);
  check(line, nullptr, s, "collinear points");
  PointCloud lump;
  for (int i = 0; i < 1000; ++i)
    lump.positions.emplace_back(1e-7f * float(i % 10), 1e-7f * float(i / 10 % 10), 0.0f);
  check(lump, nullptr, s, "all points in one buffer pixel");
  const PointCloud sphere = makeSphere(20000);
  Camera inside;
  inside.eye = {0.1f, 0.0f, 0.2f};
  inside.target = {0.0f, 0.0f, -1.0f};
  check(sphere, &inside, s, "camera inside the cloud");
  Camera behind;
  behind.eye = {0.0f, 0.0f, 1.5f};
  behind.target = {0.0f, 0.0f, 5.0f};  // looking away: every point behind the camera
  check(sphere, &behind, s, "points behind the camera");
  EibprSettings tiny = s;
  tiny.width = tiny.height = 1;
  check(sphere, nullptr, tiny, "1 x 1 target");
  EibprSettings big = s;
  big.width = big.height = 4096;
  check(makeSphere(50000), nullptr, big, "4096 x 4096 target");
  EibprSettings ratio = s;
  ratio.bufferRatio = 0.25f;  // below 1: clamped to 1 (the buffer never exceeds the screen)
  check(sphere, nullptr, ratio, "s below 1");
  ratio.bufferRatio = 1000.0f;  // huge: clamped so that the buffer keeps 2 x 2 pixels
  check(sphere, nullptr, ratio, "s huge");
  EibprSettings gamma = s;
  gamma.gamma = -1.0f;  // <= 0 means automatic (gamma-factor x sampling interval)
  check(sphere, nullptr, gamma, "gamma negative");
}

TEST_F(Eibpr, AbsurdSettingsAreUsageErrors) {
  renderer->setPointCloud(makeSphere(1000));
  const Camera c = renderer->defaultCamera(1.0f);
  auto bad = [&](auto change) {
    EibprSettings s;
    s.width = s.height = 16;
    change(s);
    EXPECT_THROW(renderer->render(c, s), UsageError);
  };
  bad([](EibprSettings& s) { s.neighbourhood = 4; });
  bad([](EibprSettings& s) { s.bufferRatio = 5000.0f; });
  bad([](EibprSettings& s) { s.gammaFactor = 0.0f; });
  bad([](EibprSettings& s) { s.edgeTau = 2.0f; });
  bad([](EibprSettings& s) { s.width = 0; });
  bad([](EibprSettings& s) { s.gamma = std::nanf(""); });
}

TEST_F(Eibpr, Goldens) {
  // llvmpipe is deterministic on one machine; elsewhere (another SIMD width
  // or Mesa) shading can move by a few levels along silhouettes.
  const test::ImageTolerance tolerance{24, 0.02, 0.95};
  renderer->setPointCloud(makeScannedScene());
  EibprSettings s;
  s.width = s.height = 256;
  s.pointPath = PointPath::Raster;
  const WorldSphere b = renderer->boundingSphere();
  int i = 0;
  for (float angle : {0.0f, 150.0f}) {
    const Camera camera =
        Camera::framing(b.centre, b.radius, 1.0f, 40.0f,
                        {std::sin(glm::radians(angle)), -0.35f, -std::cos(glm::radians(angle))});
    EXPECT_IMAGE_MATCHES(renderer->render(camera, s).color, "eibpr_scene_view" + std::to_string(i),
                         tolerance);
    EXPECT_IMAGE_MATCHES(encodeAov(Aov::Normal, renderer->readAov(Aov::Normal)),
                         "eibpr_scene_normal_view" + std::to_string(i),
                         (test::ImageTolerance{3000, 0.02, 0.95}));
    ++i;
  }
  if (bunny() == nullptr) return;
  renderer->setPointCloud(bunny()->cloud);
  i = 0;
  for (const Camera& camera : bunnyViews(*renderer)) {
    if (i == 2) break;  // two views are enough for the golden set
    EXPECT_IMAGE_MATCHES(renderer->render(camera, s).color, "eibpr_bunny_view" + std::to_string(i),
                         tolerance);
    ++i;
  }
}
