// The front door (pbpr/render.h): a file or a cloud to an image in one
// call, on one context that it makes once; and moving a Renderer.
#include <gtest/gtest.h>
#include <pbpr/builtin.h>
#include <pbpr/error.h>
#include <pbpr/gl_objects.h>
#include <pbpr/io.h>
#include <pbpr/render.h>
#include <pbpr/renderer.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <opencv2/imgproc.hpp>
#include <string>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

#include "front_door.h"
#include "gl_fixture.h"
#include "image_compare.h"

using namespace pbpr;
using pbpr::test::glContext;

namespace {

std::string bunnyConf() {
  return std::string(PBPR_TEST_DATA_DIR) + "/bunny_scans/bun.conf";
}

double msSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

// The pixels that differ from the canvas (the top-left corner's colour, which
// a framed cloud leaves bare) by more than a stroke's grain: their fraction
// of the image and the centre of their bounding box, in [0, 1] of each side.
struct Painted {
  double fraction = 0.0;
  cv::Point2d centre;
};

Painted paintedPart(const cv::Mat& bgr) {
  const cv::Vec3b canvas = bgr.at<cv::Vec3b>(0, 0);
  cv::Mat diff;
  cv::absdiff(bgr, cv::Scalar(canvas[0], canvas[1], canvas[2]), diff);
  std::vector<cv::Mat> channels;
  cv::split(diff, channels);
  cv::Mat largest = cv::max(cv::max(channels[0], channels[1]), channels[2]);
  const cv::Mat mask = largest > 40;
  Painted p;
  p.fraction = static_cast<double>(cv::countNonZero(mask)) / static_cast<double>(mask.total());
  if (p.fraction > 0.0) {
    const cv::Rect box = cv::boundingRect(mask);
    p.centre = {(box.x + box.width * 0.5) / bgr.cols, (box.y + box.height * 0.5) / bgr.rows};
  }
  return p;
}

cv::Mat sphereImage(const char* style, int width, int height) {
  return render(makeSphere(20000), style, width, height);
}

}  // namespace

// The README's example: the bunny's ten scans to a PNG in one statement.
TEST(FrontDoor, RendersTheBunnyConfToAPngInOneStatement) {
  const std::string conf = bunnyConf();
  if (!std::filesystem::exists(conf))
    GTEST_SKIP() << conf << " is not there (PBPR_DATA_DIR): the bunny's scans are needed";
  const std::string png = test::outputDir() + "/front_door_bunny.png";

  pbpr::writeImage(png, pbpr::render(conf, "impasto", 400, 300));

  const cv::Mat image = readImage(png);
  ASSERT_EQ(image.type(), CV_8UC3);
  ASSERT_EQ(image.cols, 400);
  ASSERT_EQ(image.rows, 300);
  // Not blank, not all paint: the framed bunny covers part of the canvas,
  // around the middle of the image.
  const Painted painted = paintedPart(image);
  EXPECT_GT(painted.fraction, 0.08) << png;
  EXPECT_LT(painted.fraction, 0.8) << png;
  EXPECT_NEAR(painted.centre.x, 0.5, 0.1) << png;
  EXPECT_NEAR(painted.centre.y, 0.5, 0.1) << png;

  // The bunny as the full API paints it with the same settings: context,
  // renderer, load, cloud, default camera, style at the size, frame.
  Renderer renderer(glContext());
  renderer.setPointCloud(loadInput(conf));
  Style style = loadStyle("impasto");
  style.eibpr.width = 400;
  style.eibpr.height = 300;
  const Frame frame = renderer.renderPainterly(renderer.defaultCamera(400.0f / 300.0f), style);
  // Two contexts of one driver, the same strokes from the same seed: the
  // images agree but for rounding, so a pixel may differ by a few levels.
  const test::ImageDiff diff = test::diffImages(image, frame.color, 8);
  EXPECT_LE(diff.failingFraction, 0.001) << "max " << diff.maxAbsDiff;
  EXPECT_GT(diff.ssim, 0.99);
  std::cout << "front door vs full API: max diff " << diff.maxAbsDiff << ", mean "
            << diff.meanAbsDiff << ", identical " << test::identical(image, frame.color) << "\n";
}

TEST(FrontDoor, ReusesOneContextAcrossCalls) {
  releaseSharedRenderer();
  const int before = detail::sharedContextsMade();
  auto t0 = std::chrono::steady_clock::now();
  const cv::Mat first = sphereImage("default", 160, 120);
  const double firstMs = msSince(t0);
  t0 = std::chrono::steady_clock::now();
  const cv::Mat second = sphereImage("default", 160, 120);
  const double secondMs = msSince(t0);
  EXPECT_EQ(detail::sharedContextsMade(), before + 1) << "the second call made a context";
  EXPECT_GT(paintedPart(first).fraction, 0.05);
  EXPECT_TRUE(test::identical(first, second)) << "the renderer kept nothing of the first cloud";
  std::cout << "front door: first call " << firstMs << " ms (context, shaders), second " << secondMs
            << " ms\n";

  releaseSharedRenderer();  // freed: the next call makes a new one
  const cv::Mat again = sphereImage("default", 160, 120);
  EXPECT_EQ(detail::sharedContextsMade(), before + 2);
  EXPECT_TRUE(test::identical(first, again)) << "a new context paints the same sphere";
}

TEST(FrontDoor, CallsFromSeveralThreadsTakeTurns) {
  const cv::Mat expected = sphereImage("default", 96, 96);
  std::vector<cv::Mat> images(3);
  std::vector<std::string> errors(3);
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < images.size(); ++i) {
    threads.emplace_back([&, i] {
      try {
        images[i] = sphereImage("default", 96, 96);
      } catch (const std::exception& e) {
        errors[i] = e.what();
      }
    });
  }
  for (std::thread& t : threads) t.join();
  for (std::size_t i = 0; i < images.size(); ++i) {
    EXPECT_EQ(errors[i], "") << "thread " << i;
    EXPECT_TRUE(test::identical(images[i], expected)) << "thread " << i;
  }
  glContext().makeCurrent();
}

TEST(FrontDoor, AStyleValueAndACloudGoInAsTheyAre) {
  Style style = loadStyle("pointillist");
  style.eibpr.width = style.eibpr.height = 5;  // replaced by the size given
  PointCloud cloud = makeSphere(20000);
  const cv::Mat byValue = render(cloud, style, 120, 90);
  const cv::Mat byName = render(std::move(cloud), "pointillist", 120, 90);
  ASSERT_EQ(byValue.size(), cv::Size(120, 90));
  EXPECT_TRUE(test::identical(byValue, byName));
}

TEST(FrontDoor, BadInputFailsBeforeAContextIsMade) {
  releaseSharedRenderer();
  const int before = detail::sharedContextsMade();
  const std::string missing = test::outputDir() + "/no-such-scan.ply";
  try {
    render(missing);
    ADD_FAILURE() << "a missing file rendered";
  } catch (const UsageError& e) {
    ADD_FAILURE() << "a missing file is an input error, not a usage error: " << e.what();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
  try {
    render(makeSphere(100), "no-such-style");
    ADD_FAILURE() << "an unknown style rendered";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("no-such-style"), std::string::npos) << e.what();
  }
  EXPECT_THROW(render(makeSphere(100), "default", 0, 100), UsageError);
  EXPECT_THROW(render(makeSphere(100), "default", 100, kMaxImageSize + 1), UsageError);
  EXPECT_THROW(render(missing, "no-such-style"), UsageError) << "the style is checked first";
  EXPECT_EQ(detail::sharedContextsMade(), before);
}

static_assert(std::is_nothrow_move_constructible_v<Renderer>);
static_assert(std::is_nothrow_move_assignable_v<Renderer>);
static_assert(!std::is_copy_constructible_v<Renderer>);

namespace {

PointsSettings smallPoints() {
  PointsSettings s;
  s.width = s.height = 48;
  return s;
}

}  // namespace

TEST(RendererMove, TheMovedToRendererKeepsTheCloud) {
  Renderer a(glContext());
  a.setPointCloud(makeSphere(5000));
  const Camera camera = a.defaultCamera(1.0f);
  const cv::Mat before = a.renderPoints(camera, smallPoints());
  Renderer b(std::move(a));
  EXPECT_TRUE(test::identical(b.renderPoints(camera, smallPoints()), before));
  EXPECT_GT(b.samplingInterval(), 0.0);
}

TEST(RendererMove, AMovedFromRendererThrowsError) {
  Renderer a(glContext());
  a.setPointCloud(makeSphere(5000));
  const Camera camera = a.defaultCamera(1.0f);
  const Renderer b(std::move(a));
  try {
    (void)a.renderPoints(camera, smallPoints());  // NOLINT(bugprone-use-after-move): the point
    ADD_FAILURE() << "a moved-from Renderer rendered";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("moved from"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)a.bounds(), Error);
  EXPECT_THROW(a.setPointCloud(makeSphere(10)), Error);
  EXPECT_THROW((void)a.render(camera, EibprSettings{}), Error);
}

TEST(RendererMove, AssignmentFreesWhatItHeldAndTakesTheOther) {
  const GlObjectCounts start = liveGlObjects();
  {
    Renderer a(glContext());
    Renderer b(glContext());
    a.setPointCloud(makeSphere(3000, 1.0f));
    b.setPointCloud(makeSphere(3000, 5.0f));
    const cv::Mat fromB = b.renderPoints(b.defaultCamera(1.0f), smallPoints());
    const GlObjectCounts both = liveGlObjects();
    a = std::move(b);
    EXPECT_LT(liveGlObjects().total(), both.total()) << "a's own objects are freed";
    EXPECT_NEAR(a.boundingSphere().radius, 5.0, 0.1);
    EXPECT_TRUE(test::identical(a.renderPoints(a.defaultCamera(1.0f), smallPoints()), fromB));
    EXPECT_THROW((void)b.boundingSphere(), Error);  // NOLINT(bugprone-use-after-move)
    b = Renderer(glContext());                      // usable again
    b.setPointCloud(makeSphere(100));
    EXPECT_GT(b.samplingInterval(), 0.0);
  }
  EXPECT_EQ(liveGlObjects().total(), start.total()) << "every GL object freed";
}
