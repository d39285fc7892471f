// Cameras that move into the scene. A camera inside a scanned room and
// along a corridor draws surface in every frame, in pass one and in the
// painting (the frame is planned from the points in front of the eye, not
// from the bounding sphere's centre, which sits at the eye or behind it);
// and on a dolly toward a sphere that looks past its centre, the near plane
// clips none of the near side (pass one's depth against the sphere's).
// The scans are written as PTX files under the build tree and read back, as
// a scanner's files are.

#include <gtest/gtest.h>
#include <pbpr/io.h>
#include <pbpr/painterly.h>
#include <pbpr/point_cloud.h>
#include <pbpr/renderer.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "gl_fixture.h"
#include "lod/point_lod.h"
#include "passes/pass_one_params.h"
#include "passes/seen_points.h"

using namespace pbpr;
namespace fs = std::filesystem;

namespace {

struct Box {
  glm::dvec3 lo, hi;
};

// The nearest hit of the ray o + t d (t > 0) on the inside of `room` or
// the outside of one of `solids`.
double castRay(const glm::dvec3& o, const glm::dvec3& d, const Box& room,
               const std::vector<Box>& solids) {
  double t = 1e30;
  for (int k = 0; k < 3; ++k) {
    if (d[k] > 1e-12) t = std::min(t, (room.hi[k] - o[k]) / d[k]);
    if (d[k] < -1e-12) t = std::min(t, (room.lo[k] - o[k]) / d[k]);
  }
  for (const Box& b : solids) {
    double lo = -1e30, hi = 1e30;
    bool miss = false;
    for (int k = 0; k < 3 && !miss; ++k) {
      if (std::abs(d[k]) < 1e-12) {
        miss = o[k] < b.lo[k] || o[k] > b.hi[k];
        continue;
      }
      double a = (b.lo[k] - o[k]) / d[k], c = (b.hi[k] - o[k]) / d[k];
      if (a > c) std::swap(a, c);
      lo = std::max(lo, a);
      hi = std::min(hi, c);
    }
    if (!miss && lo > 0.0 && lo <= hi) t = std::min(t, lo);
  }
  return t;
}

// One scan from `station`: columns of azimuth, rows of elevation, as a
// terrestrial scanner sweeps (denser near the station), in PTX with the
// station as its registration.
void appendScan(std::string& out, const glm::dvec3& station, int columns, int rows, const Box& room,
                const std::vector<Box>& solids) {
  char line[160];
  out += std::to_string(columns) + "\n" + std::to_string(rows) + "\n";
  std::snprintf(line, sizeof line, "%.6f %.6f %.6f\n1 0 0\n0 1 0\n0 0 1\n", station.x, station.y,
                station.z);
  out += line;
  std::snprintf(line, sizeof line, "1 0 0 0\n0 1 0 0\n0 0 1 0\n%.6f %.6f %.6f 1\n", station.x,
                station.y, station.z);
  out += line;
  for (int c = 0; c < columns; ++c) {
    const double az = 2.0 * M_PI * c / columns;
    for (int r = 0; r < rows; ++r) {
      const double el = glm::radians(-85.0 + 170.0 * r / (rows - 1));
      const glm::dvec3 d(std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az));
      const glm::dvec3 p = station + d * castRay(station, d, room, solids);
      const glm::dvec3 local = p - station;
      std::snprintf(line, sizeof line, "%.5f %.5f %.5f 0.5 %d %d %d\n", local.x, local.y, local.z,
                    static_cast<int>(60 + 30 * p.y), static_cast<int>(100 + 5 * std::abs(p.x)),
                    static_cast<int>(120 + 4 * std::abs(p.z)));
      out += line;
    }
  }
}

fs::path writeFile(const std::string& name, const std::string& text) {
  const fs::path dir = fs::path(PBPR_TEST_BINARY_DIR) / "flythrough";
  fs::create_directories(dir);
  const fs::path path = dir / name;
  std::ofstream(path) << text;
  return path;
}

// A room 10 x 4 x 8 with a table and a cabinet, scanned from its middle
// (5, 2, 4): 240 x 120 returns. `strayBehind`: one more scan of a single
// point far behind a camera at the middle looking along -z.
fs::path scannedRoom(bool strayBehind) {
  const Box room{{0, 0, 0}, {10, 4, 8}};
  const std::vector<Box> furniture{{{6, 0, 1}, {7.5, 0.8, 2}}, {{1, 0, 6.5}, {2.5, 2.0, 7.5}}};
  std::string text;
  appendScan(text, {5, 2, 4}, 240, 120, room, furniture);
  if (strayBehind)
    text +=
        "1\n1\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n"
        "5 2 30 0.5 200 200 200\n";
  return writeFile(strayBehind ? "room_stray.ptx" : "room.ptx", text);
}

// A corridor 2 wide, 2.5 high and 24 long, scanned from three stations
// along its axis.
fs::path scannedCorridor() {
  const Box corridor{{0, 0, 0}, {2, 2.5, 24}};
  std::string text;
  for (double z : {4.0, 12.0, 20.0}) appendScan(text, {1, 1.2, z}, 180, 90, corridor, {});
  return writeFile("corridor.ptx", text);
}

// The share of pixels that are not the background (white): a surface or a
// stroke.
double surfaceShare(const cv::Mat& bgr) {
  int drawn = 0;
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = 0; x < bgr.cols; ++x) {
      const cv::Vec3b& p = bgr.at<cv::Vec3b>(y, x);
      if (p[0] < 245 || p[1] < 245 || p[2] < 245) ++drawn;
    }
  return static_cast<double>(drawn) / (bgr.rows * bgr.cols);
}

Camera looking(const glm::dvec3& eye, const glm::dvec3& target) {
  Camera c;
  c.eye = eye;
  c.target = target;
  return c;
}

class Flythrough : public ::testing::Test {
 protected:
  void SetUp() override {
    renderer = std::make_unique<Renderer>(test::glContext());
    settings.width = settings.height = 96;
    // A white canvas without grain: anything not white is paint.
    painterly.canvas = glm::vec3(1.0f);
    painterly.post.canvasGrain = false;
  }
  // Pass one and the painting of every camera cover most of the image.
  void expectSurfaceInEveryFrame(const fs::path& file, const std::vector<Camera>& cameras) {
    renderer->setPointCloud(loadInput(file.string()));
    int k = 0;
    for (const Camera& c : cameras) {
      const Frame one = renderer->render(c, settings);
      const Frame painted = renderer->renderPainterly(c, settings, painterly);
      const std::string name = file.stem().string() + "_" + std::to_string(k++);
      cv::imwrite((file.parent_path() / (name + "_normal.png")).string(), one.color);
      cv::imwrite((file.parent_path() / (name + "_painterly.png")).string(), painted.color);
      // The walls enclose the eye: every pixel sees one. The bound leaves
      // room for the splats' gaps at the frame's corners.
      const double shareOne = surfaceShare(one.color), sharePainted = surfaceShare(painted.color);
      std::printf("%s: s %.3g, surface %.3f in pass one, %.3f painted\n", name.c_str(),
                  one.stats.bufferRatio, shareOne, sharePainted);
      EXPECT_GT(shareOne, 0.9) << name;
      EXPECT_GT(sharePainted, 0.9) << name;
    }
  }
  std::unique_ptr<Renderer> renderer;
  EibprSettings settings;
  PainterlySettings painterly;
};

}  // namespace

TEST_F(Flythrough, ACameraWalkingThroughAScannedRoomDrawsSurfaceInEveryFrame) {
  // From the scanner's station (where the sphere's centre is) and around
  // it, looking at the walls, the furniture and a corner.
  const std::vector<Camera> walk{
      looking({5, 2, 4}, {5, 2, 0}), looking({5.5, 1.6, 3.0}, {7, 0.6, 1.5}),
      looking({3.5, 1.6, 5.0}, {1.5, 1.0, 7.0}), looking({6.5, 1.8, 5.5}, {10, 1.5, 8})};
  expectSurfaceInEveryFrame(scannedRoom(false), walk);
}

TEST_F(Flythrough, AStrayPointBehindTheEyeDoesNotBlankTheWallInFront) {
  expectSurfaceInEveryFrame(scannedRoom(true), {looking({5, 2, 4}, {5, 2, 0})});
}

TEST_F(Flythrough, ACameraAlongAScannedCorridorDrawsSurfaceInEveryFrame) {
  std::vector<Camera> walk;
  for (double z : {2.0, 9.0, 15.0, 22.0}) walk.push_back(looking({1, 1.5, z}, {1, 1.3, z - 5}));
  walk.push_back(looking({0.8, 1.5, 12.0}, {2.0, 1.2, 11.0}));  // at a side wall
  expectSurfaceInEveryFrame(scannedCorridor(), walk);
}

namespace {

// A unit sphere of points (a Fibonacci lattice).
PointCloud unitSphere(int n) {
  PointCloud cloud;
  for (int i = 0; i < n; ++i) {
    const float z = 1.0f - 2.0f * (static_cast<float>(i) + 0.5f) / static_cast<float>(n);
    const float r = std::sqrt(1.0f - z * z), a = 2.399963f * static_cast<float>(i);
    cloud.positions.emplace_back(r * std::cos(a), r * std::sin(a), z);
  }
  return cloud;
}

// Of the pixels where `safe` (the same frame with clip planes set wide
// around the sphere by hand) shows the sphere, the share where `frame`
// shows nothing or a surface beyond it: the near side clipped away.
double nearSideLost(const cv::Mat& frame, const cv::Mat& safe) {
  int shown = 0, lost = 0;
  for (int y = 0; y < safe.rows; ++y)
    for (int x = 0; x < safe.cols; ++x) {
      const float near = safe.at<float>(y, x);
      if (!(near > 0.0f)) continue;
      ++shown;
      const float seen = frame.at<float>(y, x);
      if (!(seen > 0.0f) || seen > near + 0.2f) ++lost;
    }
  return shown > 0 ? static_cast<double>(lost) / shown : 0.0;
}

}  // namespace

TEST_F(Flythrough, TheNearPlaneClipsNothingOnADollyThatLooksPastTheCentre) {
  // A dolly from 4 radii to 0.4 radii from the surface, looking at a point
  // of the surface off the line to the centre (a path's camera rarely
  // looks at the centre): the near side in view is nearer along the view
  // axis than the distance to the sphere less its radius.
  renderer->setPointCloud(unitSphere(40000));
  settings.width = settings.height = 128;
  const glm::dvec3 from(0.0, 0.0, 4.0), to(0.62, 0.0, 1.05), target(0.8, 0.0, 0.6);
  for (int k = 0; k < 6; ++k) {
    const double s = k / 5.0;
    const Camera c = looking(from + (to - from) * s, target);
    renderer->render(c, settings);
    const cv::Mat depth = renderer->readAov(Aov::Depth).clone();
    Camera wide = c;  // planes given with the camera are kept
    wide.nearPlane = 1e-3f;
    wide.farPlane = 10.0f;
    renderer->render(wide, settings);
    const double lost = nearSideLost(depth, renderer->readAov(Aov::Depth));
    std::printf("dolly frame %d: %.4f of the near side lost\n", k, lost);
    EXPECT_LT(lost, 0.002) << "frame " << k;
  }
}

TEST(FlythroughPlan, ACameraFlyingIntoTheCloudSeesNoStepInS) {
  // A dolly from outside the room's bounding sphere to its middle: outside
  // the plan is the sphere's, deep inside the points', and in between s
  // moves by small steps (the blend over the last tenth of the radius:
  // at most 10% a step of a hundredth of the radius, where the measure of
  // the points seen moves too), never by the jump between the two plans
  // (26% at once without the blend).
  PointCloud room = loadInput(scannedRoom(false).string());
  const PointLod lod = buildPointLod(room);
  const BoundingSphere sphere = room.boundingSphere();
  EibprSettings settings;
  settings.width = settings.height = 256;
  const glm::dvec3 centre(sphere.centre), away(0.0, 0.0, 1.0);
  const auto planAt = [&](double radii) {
    Camera c = looking(centre + away * (radii * sphere.radius), centre - away);
    c = c.withClipPlanesFor(centre, sphere.radius);
    const SeenPoints seen = planningView(c, settings.width, settings.height, sphere,
                                         room.samplingInterval, lod, room.positions);
    return planPassOne(settings, c, sphere, room.samplingInterval, lod, &seen).params;
  };
  // At the surface and beyond: the sphere's plan, as an outside camera.
  const PassOneParams atSurface = planAt(1.0);
  EXPECT_FLOAT_EQ(atSurface.referenceDepth, sphere.radius);
  float previous = atSurface.ratio;
  for (int k = 1; k <= 20; ++k) {
    const double radii = 1.0 - 0.01 * k;  // to 0.8 radii
    const float ratio = planAt(radii).ratio;
    EXPECT_LT(std::abs(std::log(ratio / previous)), 0.1) << radii << " radii";
    previous = ratio;
  }
  // Deep inside, the points' plan: a wall 4 away, not the sphere's centre
  // (the eye) at the near plane.
  const PassOneParams middle = planAt(0.0);
  EXPECT_GT(middle.referenceDepth, 2.0f);
  EXPECT_LT(middle.ratio, 0.25f * static_cast<float>(settings.height));
  EXPECT_FALSE(middle.tooSparse);
}

TEST(FlythroughPlan, InsideTheClipPlanesHoldEveryPointInViewAndKeepDepthPrecision) {
  // Down the corridor from near its end: the sphere's planes put the near
  // plane at 1e-4 of the far one (24-bit depth then tells surfaces apart
  // only metres apart at the corridor's far end); the planes fitted to the
  // chunks in view sit at half the nearest point's depth and at the
  // farthest chunk, and every point in view lies between them.
  PointCloud corridor = loadInput(scannedCorridor().string());
  const PointLod lod = buildPointLod(corridor);
  const BoundingSphere sphere = corridor.boundingSphere();
  const Camera sphereCamera =
      looking({1, 1.5, 22}, {1, 1.3, 17}).withClipPlanesFor(sphere.centre, sphere.radius);
  EXPECT_LT(sphereCamera.nearPlane / sphereCamera.farPlane, 2e-4f);
  const Camera c = clipPlanesForChunksInView(sphereCamera, sphere, lod, corridor.positions, 1.0f);
  std::printf("corridor's clip planes: sphere %.4g to %.4g, fitted %.4g to %.4g\n",
              sphereCamera.nearPlane, sphereCamera.farPlane, c.nearPlane, c.farPlane);
  EXPECT_GT(c.nearPlane / c.farPlane, 1e-2f);
  const glm::mat4 view = c.view();
  const float tanHalf = std::tan(glm::radians(c.fovYDegrees) * 0.5f);
  int inView = 0, outside = 0;
  for (const glm::vec3& p : corridor.positions) {
    const glm::vec3 v(view * glm::vec4(p, 1.0f));
    const float depth = -v.z;
    if (!(depth > 0.0f) || std::abs(v.x) > depth * tanHalf || std::abs(v.y) > depth * tanHalf)
      continue;
    ++inView;
    if (depth < c.nearPlane || depth > c.farPlane) ++outside;
  }
  EXPECT_GT(inView, 1000);
  EXPECT_EQ(outside, 0);
}
