// Tests that need no GL context: names, camera math, image files.
#include <gtest/gtest.h>
#include <pbpr/builtin.h>
#include <pbpr/camera.h>
#include <pbpr/context.h>
#include <pbpr/error.h>
#include <pbpr/image_io.h>
#include <pbpr/io.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <opencv2/imgcodecs.hpp>

#include "image_compare.h"
#include "stray_cloud.h"

using namespace pbpr;
namespace fs = std::filesystem;

TEST(Backend, NamesRoundTrip) {
  for (Backend b : {Backend::Auto, Backend::Egl, Backend::OsMesa, Backend::Glfw}) {
    EXPECT_EQ(parseBackend(toString(b)), b);
  }
  EXPECT_EQ(parseBackend("OSMesa"), Backend::OsMesa);
}

TEST(Backend, UnknownNameListsTheChoices) {
  try {
    parseBackend("vulkan");
    FAIL() << "no exception";
  } catch (const UsageError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("vulkan"), std::string::npos) << m;
    EXPECT_NE(m.find("egl"), std::string::npos) << m;
    EXPECT_NE(m.find("osmesa"), std::string::npos) << m;
  }
}

TEST(Backend, ExplicitChoiceBeatsEnvironmentWhichBeatsAuto) {
  ::setenv("PBPR_BACKEND", "osmesa", 1);
  EXPECT_EQ(resolveBackend(std::nullopt), Backend::OsMesa);
  EXPECT_EQ(resolveBackend(Backend::Egl), Backend::Egl);
  ::setenv("PBPR_BACKEND", "bogus", 1);
  EXPECT_THROW(resolveBackend(std::nullopt), UsageError);
  ::unsetenv("PBPR_BACKEND");
  EXPECT_EQ(resolveBackend(std::nullopt), Backend::Auto);
}

TEST(Camera, FramingKeepsTheWholeSphereInView) {
  const glm::vec3 centre(10.0f, -2.0f, 3.0f);
  const float radius = 2.5f;
  for (float aspect : {0.5f, 1.0f, 2.0f}) {
    const Camera c = Camera::framing(centre, radius, aspect, 40.0f);
    c.validate();
    const glm::mat4 vp = c.projection(aspect) * c.view();
    for (int axis = 0; axis < 3; ++axis) {
      for (float sign : {-1.0f, 1.0f}) {
        glm::vec3 p = centre;
        p[axis] += sign * radius;
        const glm::vec4 clip = vp * glm::vec4(p, 1.0f);
        const glm::vec3 ndc = glm::vec3(clip) / clip.w;
        EXPECT_LE(std::abs(ndc.x), 1.0f) << "aspect " << aspect << " axis " << axis;
        EXPECT_LE(std::abs(ndc.y), 1.0f) << "aspect " << aspect << " axis " << axis;
        EXPECT_GT(ndc.z, -1.0f);
        EXPECT_LT(ndc.z, 1.0f);
      }
    }
  }
}

TEST(Camera, DefaultLooksDownMinusZWithYUp) {
  const Camera c = Camera::framing(glm::vec3(0.0f), 1.0f, 1.0f);
  EXPECT_GT(c.eye.z, 1.0f);
  const glm::vec4 right = c.view() * glm::vec4(1.0f, 0.0f, 0.0f, 0.0f);
  EXPECT_NEAR(right.x, 1.0f, 1e-5f);  // +x world is +x eye: right in the image
}

TEST(Camera, DegenerateCamerasAreUsageErrors) {
  Camera c;
  c.eye = c.target;
  EXPECT_THROW(c.validate(), UsageError);
  c = Camera{};
  c.up = glm::normalize(c.target - c.eye);
  EXPECT_THROW(c.validate(), UsageError);
  c = Camera{};
  c.fovYDegrees = 180.0f;
  EXPECT_THROW(c.validate(), UsageError);
  c = Camera{};
  c.eye.x = std::nanf("");
  EXPECT_THROW(c.validate(), UsageError);
}

TEST(Builtin, SphereIsOnTheUnitSphereWithColour) {
  const PointCloud s = makeSphere(5000);
  ASSERT_EQ(s.size(), 5000u);
  ASSERT_TRUE(s.hasColor());
  for (const glm::vec3& p : s.positions) ASSERT_NEAR(glm::length(p), 1.0f, 1e-5f);
  const BoundingSphere b = s.boundingSphere();
  EXPECT_NEAR(b.radius, 1.0f, 1e-3f);
  EXPECT_NO_THROW(s.validate());
}

TEST(Framing, StrayClustersNeitherShiftNorShrinkTheFramingSphere) {
  // A sphere of radius 1 at 0 and 48 strays in two clusters 4 and 5 radii
  // to its -x side: the bounding sphere reaches over them (centre near
  // x = -2, radius above 3), the framing sphere stays on the object.
  const PointCloud c = test::sphereWithStrays();
  const BoundingSphere all = c.boundingSphere();
  const BoundingSphere f = c.framingSphere();
  EXPECT_GT(all.radius, 2.5f);
  // Measured: centre 0.000, radius 1.000 (every object point is in the dense
  // part, so its sphere is the object's own). 2% leaves room for a sample.
  EXPECT_LT(glm::length(f.centre), 0.02f) << f.centre.x << " " << f.centre.y << " " << f.centre.z;
  EXPECT_NEAR(f.radius, 1.0f, 0.02f);
  // Strays near the object (clusters at 1.2 and 0.96 radii, the nearer 0.05
  // from its surface) are left out as well: they are parts of the cloud
  // apart from the rest, 0.048% of it. Measured: centre 0.000, radius 1.000.
  test::StrayCloudOptions near;
  near.strayDistance = 1.2f;
  const PointCloud n = test::sphereWithStrays(near);
  EXPECT_GT(n.boundingSphere().radius, 1.05f);
  EXPECT_LT(glm::length(n.framingSphere().centre), 0.02f);
  EXPECT_NEAR(n.framingSphere().radius, 1.0f, 0.02f);
}

TEST(Framing, CleanCloudsAreFramedByTheirBoundingSphere) {
  // Exactly: the images framed by the bounding sphere (the goldens) stay.
  DenseSurfaceOptions dense;
  dense.points = 300000;
  for (const PointCloud& c : {makeSphere(), test::sphereWithStrays({}, false), makeScannedScene(),
                              makeDenseSurface(dense)}) {
    const BoundingSphere all = c.boundingSphere();
    const BoundingSphere f = c.framingSphere();
    EXPECT_EQ(f.centre, all.centre) << c.name;
    EXPECT_EQ(f.radius, all.radius) << c.name;
  }
  const std::string data = test::dataDir();
  if (data.empty()) return;
  const PointCloud bunny = loadInputs({(fs::path(data) / "bunny_scans/bun.conf").string()});
  EXPECT_EQ(bunny.framingSphere().centre, bunny.boundingSphere().centre);
  EXPECT_EQ(bunny.framingSphere().radius, bunny.boundingSphere().radius);
}

// The cloud's points in another order (a fixed shuffle), attributes left
// out: the framing reads positions only.
PointCloud shuffled(const PointCloud& c, unsigned seed) {
  PointCloud out;
  out.name = c.name + " shuffled";
  out.positions = c.positions;
  std::mt19937 random(seed);
  std::shuffle(out.positions.begin(), out.positions.end(), random);
  return out;
}

TEST(Framing, AnyOrderOfTheCloudFramesItAlike) {
  // The renderer frames the level of detail's reordered copy of a cloud, a
  // program the cloud as loaded: the dense part's sample is chosen by the
  // points' coordinates, so both get the same sphere to the bit. Clouds
  // above the sample's 65,536 points, with strays near and far and without.
  test::StrayCloudOptions options;
  options.objectPoints = 300000;
  test::StrayCloudOptions near = options;
  near.strayDistance = 1.2f;
  std::vector<PointCloud> clouds = {test::sphereWithStrays(options),
                                    test::sphereWithStrays(near),
                                    test::sphereWithStrays(options, false), makeScannedScene()};
  const std::string data = test::dataDir();
  if (!data.empty()) clouds.push_back(loadInputs({(fs::path(data) / "bunny_scans/bun.conf").string()}));
  // Above the sample's size, a few positions repeated: the hash keeps each
  // position with its copies or drops them all, and may leave no sample.
  PointCloud repeated;
  repeated.name = "three positions";
  for (int i = 0; i < 100000; ++i)
    repeated.positions.push_back(glm::vec3(float(i % 3), 0.0f, 1.0f));
  clouds.push_back(repeated);
  PointCloud one;
  one.name = "one position";
  one.positions.assign(100000, glm::vec3(2.0f, 3.0f, 4.0f));
  clouds.push_back(one);
  for (const PointCloud& c : clouds) {
    const BoundingSphere f = c.framingSphere();
    EXPECT_TRUE(std::isfinite(f.radius)) << c.name;
    for (unsigned seed : {1u, 2u}) {
      const BoundingSphere g = shuffled(c, seed).framingSphere();
      EXPECT_EQ(g.centre, f.centre) << c.name << ", shuffle " << seed;
      EXPECT_EQ(g.radius, f.radius) << c.name << ", shuffle " << seed;
    }
  }
}

TEST(Builtin, UnknownNameIsAUsageErrorListingTheNames) {
  try {
    loadInput("builtin:teapot");
    FAIL() << "no exception";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("builtin:sphere"), std::string::npos) << e.what();
  }
}

TEST(Input, MissingFileNamesTheFile) {
  try {
    loadInput("/no/such/file.ply");
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/no/such/file.ply"), std::string::npos) << e.what();
  }
}

TEST(PointCloud, NonFinitePointIsRejected) {
  PointCloud c = makeSphere(10);
  c.positions[3].y = std::numeric_limits<float>::infinity();
  EXPECT_THROW(c.validate(), Error);
  c = makeSphere(10);
  c.colors.pop_back();
  EXPECT_THROW(c.validate(), Error);
}

TEST(PointCloud, AppendingManyScansGrowsGeometrically) {
  // Reallocating the positions to their exact new size at each append would
  // make a .conf of 2,000 small scans quadratic in copying (minutes).
  // Counted, not timed: the positions move O(log n) times, not once a scan.
  PointCloud merged;
  PointCloud scan = makeSphere(10);
  int moves = 0;
  const glm::vec3* at = nullptr;
  for (int i = 0; i < 2000; ++i) {
    merged.append(scan);
    if (merged.positions.data() != at) ++moves;
    at = merged.positions.data();
  }
  EXPECT_EQ(merged.size(), 2000 * scan.size());
  EXPECT_EQ(merged.scanCount(), 2000u);
  EXPECT_LE(moves, 40) << "the positions were reallocated " << moves << " times for 2000 appends";
  merged.validate();
}

TEST(ImageIo, WritesAtomicallyAndLeavesNoTemporaryFile) {
  const fs::path dir = fs::path(test::outputDir()) / "image_io";
  fs::remove_all(dir);
  fs::create_directories(dir);
  cv::Mat img(7, 5, CV_8UC3, cv::Scalar(10, 20, 30));
  const std::string path = (dir / "a.png").string();
  writeImage(path, img);
  const cv::Mat back = readImage(path);
  ASSERT_EQ(back.size(), img.size());
  EXPECT_EQ(cv::norm(back, img, cv::NORM_INF), 0.0);
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    ++files;
    EXPECT_EQ(e.path().filename(), "a.png");
  }
  EXPECT_EQ(files, 1u);
}

TEST(ImageIo, ThreeChannelFloatTiffRoundTripsExactly) {
  // OpenCV's default for CV_32FC3 TIFF is LogLuv (0.1 read back as 0.1025).
  cv::Mat img(3, 4, CV_32FC3, cv::Scalar(0.1, 0.2, -7.25));
  img.at<cv::Vec3f>(2, 3) = cv::Vec3f(1e-8f, 3.4e38f, 0.0f);
  const std::string path = (fs::path(test::outputDir()) / "float3.tiff").string();
  writeImage(path, img);
  const cv::Mat back = readImage(path);
  ASSERT_EQ(back.type(), CV_32FC3);
  EXPECT_EQ(cv::norm(back, img, cv::NORM_INF), 0.0);
}

TEST(ImageIo, BadOutputPathsAreClearErrors) {
  cv::Mat img(4, 4, CV_8UC3, cv::Scalar::all(0));
  EXPECT_THROW(writeImage("/no/such/folder/x.png", img), Error);
  EXPECT_THROW(writeImage((fs::path(test::outputDir()) / "x.notaformat").string(), img),
               UsageError);
  EXPECT_THROW(writeImage((fs::path(test::outputDir()) / "noextension").string(), img), UsageError);
  EXPECT_THROW(writeImage(test::outputDir(), img), UsageError);  // a folder, no extension
  try {
    writeImage("/no/such/folder/x.png", img);
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/no/such/folder"), std::string::npos) << e.what();
  }
}

TEST(ImageDiffHarness, FiguresReflectTheDifference) {
  cv::Mat a(32, 32, CV_8UC3, cv::Scalar(100, 100, 100));
  cv::Mat b = a.clone();
  b(cv::Rect(0, 0, 8, 4)).setTo(cv::Scalar(130, 100, 100));  // 32 of 1024 pixels by 30
  const test::ImageDiff d = test::diffImages(a, b, 10);
  EXPECT_DOUBLE_EQ(d.maxAbsDiff, 30.0);
  EXPECT_DOUBLE_EQ(d.failingFraction, 32.0 / 1024.0);
  EXPECT_LT(d.ssim, 1.0);
  const test::ImageDiff same = test::diffImages(a, a, 0);
  EXPECT_DOUBLE_EQ(same.maxAbsDiff, 0.0);
  EXPECT_DOUBLE_EQ(same.failingFraction, 0.0);
  EXPECT_NEAR(same.ssim, 1.0, 1e-9);
}

TEST(ImageDiffHarness, MissingBaselineFails) {
  if (std::getenv("PBPR_UPDATE_BASELINES") != nullptr) GTEST_SKIP() << "updating baselines";
  cv::Mat a(8, 8, CV_8UC3, cv::Scalar::all(1));
  EXPECT_FALSE(test::compareWithBaseline(a, "no_such_baseline_ever", {}, __FILE__, __LINE__));
}
