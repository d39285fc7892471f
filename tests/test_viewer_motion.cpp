// pbpr-viewer while the camera moves: MotionPolicy's decisions frame by
// frame (moving frames while the camera moves, the full frame once it has
// held still for the settle time, a changed setting drawn in full at once,
// nothing drawn again while nothing changes), the moving frame's style, the
// benchmark's figures; and the viewer's --benchmark-motion run, whose three
// lines are read and whose full frame is pbpr-batch's and a --no-motion
// run's, pixel for pixel.
#include <gtest/gtest.h>

#include <pbpr/error.h>
#include <pbpr/style.h>

#include <cmath>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <regex>
#include <sstream>

#include "image_compare.h"
#include "motion.h"
#include "run_process.h"
#include "viewer_process.h"

using pbpr::test::outputPath;
using pbpr::viewer::FrameKind;
using pbpr::viewer::MotionPolicy;

TEST(ViewerMotion, TheFirstFrameIsFullAndAStillOneIsKept) {
  MotionPolicy policy(true, 0.15);
  EXPECT_EQ(policy.next(0.0, "camera a", "scene"), FrameKind::Full);
  EXPECT_EQ(policy.next(0.02, "camera a", "scene"), FrameKind::Kept);
  EXPECT_EQ(policy.next(5.0, "camera a", "scene"), FrameKind::Kept);
  EXPECT_FALSE(policy.refining());
}

TEST(ViewerMotion, AMovingCameraGivesMovingFramesThenTheFullFrameAfterTheSettleTime) {
  MotionPolicy policy(true, 0.15);
  policy.next(0.0, "a", "scene");
  EXPECT_EQ(policy.next(1.00, "b", "scene"), FrameKind::Moving);
  EXPECT_EQ(policy.next(1.03, "c", "scene"), FrameKind::Moving);
  EXPECT_DOUBLE_EQ(policy.lastMove(), 1.03);
  EXPECT_TRUE(policy.refining());
  // Held still: the moving frame stays until 0.15 s after the last move.
  EXPECT_EQ(policy.next(1.06, "c", "scene"), FrameKind::Kept);
  EXPECT_EQ(policy.next(1.17, "c", "scene"), FrameKind::Kept);
  EXPECT_EQ(policy.next(1.19, "c", "scene"), FrameKind::Full);
  EXPECT_FALSE(policy.refining());
  EXPECT_EQ(policy.next(1.25, "c", "scene"), FrameKind::Kept);
  // Moving again before the full frame puts it off.
  EXPECT_EQ(policy.next(2.00, "d", "scene"), FrameKind::Moving);
  EXPECT_EQ(policy.next(2.10, "c", "scene"), FrameKind::Moving);
  EXPECT_EQ(policy.next(2.20, "c", "scene"), FrameKind::Kept);
  EXPECT_EQ(policy.next(2.26, "c", "scene"), FrameKind::Full);
}

TEST(ViewerMotion, AChangedSettingIsDrawnInFullAtOnceUnlessTheCameraIsSettling) {
  MotionPolicy policy(true, 0.15);
  policy.next(0.0, "a", "style 1");
  EXPECT_EQ(policy.next(0.5, "a", "style 2"), FrameKind::Full);
  EXPECT_EQ(policy.next(0.6, "a", "style 2"), FrameKind::Kept);
  EXPECT_EQ(policy.next(1.0, "b", "style 2"), FrameKind::Moving);
  EXPECT_EQ(policy.next(1.05, "b", "style 3"), FrameKind::Moving);
  EXPECT_EQ(policy.next(1.16, "b", "style 3"), FrameKind::Full);
}

TEST(ViewerMotion, WithoutMotionEveryChangeIsAFullFrame) {
  MotionPolicy policy(false, 0.15);
  EXPECT_EQ(policy.next(0.0, "a", "scene"), FrameKind::Full);
  EXPECT_EQ(policy.next(0.01, "b", "scene"), FrameKind::Full);
  EXPECT_DOUBLE_EQ(policy.lastMove(), 0.01);
  EXPECT_FALSE(policy.refining());
  EXPECT_EQ(policy.next(0.02, "b", "scene"), FrameKind::Kept);
}

TEST(ViewerMotion, CameraKeysTellCamerasApartByTheLeastStep) {
  pbpr::Camera a;
  pbpr::Camera b = a;
  EXPECT_EQ(pbpr::viewer::cameraKey(a), pbpr::viewer::cameraKey(b));
  b.eye.x = std::nextafter(a.eye.x, 1e9);
  EXPECT_NE(pbpr::viewer::cameraKey(a), pbpr::viewer::cameraKey(b));
  b = a;
  b.fovYDegrees += 1.0f;
  EXPECT_NE(pbpr::viewer::cameraKey(a), pbpr::viewer::cameraKey(b));
}

TEST(ViewerMotion, TheMovingStyleIsSmallerWithItsKeysAndStrokesOfTheSameSizeOnScreen) {
  pbpr::Style full;
  full.eibpr.width = 634;
  full.eibpr.height = 768;
  full.painterly.layers = 3;
  full.painterly.strokeSize = 20.0f;
  pbpr::viewer::MotionSettings motion;
  motion.scale = 0.3f;
  const pbpr::Style moving = pbpr::viewer::movingStyle(full, motion);
  EXPECT_EQ(moving.eibpr.width, 190);
  EXPECT_EQ(moving.eibpr.height, 230);
  EXPECT_EQ(moving.painterly.layers, 1);
  EXPECT_EQ(moving.eibpr.neighbourhood, 3);
  EXPECT_FLOAT_EQ(moving.painterly.strokeSize, 6.0f);
  // Strokes sized in the world keep their size; a small view keeps 16 pixels.
  full.painterly.sizeUnit = pbpr::SizeUnit::World;
  full.eibpr.width = 40;
  const pbpr::Style small = pbpr::viewer::movingStyle(full, motion);
  EXPECT_FLOAT_EQ(small.painterly.strokeSize, 20.0f);
  EXPECT_EQ(small.eibpr.width, 16);
  EXPECT_EQ(small.eibpr.height, 307);
}

TEST(ViewerMotion, ScalesOutsideOneAndKeysNotOfTheStyleAreUsageErrors) {
  pbpr::viewer::MotionSettings motion;
  EXPECT_NO_THROW(motion.validate());
  motion.scale = 0.0f;
  EXPECT_THROW(motion.validate(), pbpr::UsageError);
  motion.scale = 1.5f;
  EXPECT_THROW(motion.validate(), pbpr::UsageError);
  motion.scale = 0.5f;
  motion.overrides = {"painterly.no_such_key=1"};
  EXPECT_THROW(motion.validate(), pbpr::UsageError);
}

TEST(ViewerMotion, TheBenchmarkTimesTheMovingFramesAndTheWaitForTheFullOne) {
  pbpr::viewer::MotionBenchmark bench(4, 2.0f);
  EXPECT_EQ(bench.step(), 0.0f);  // the first, still frame
  EXPECT_FALSE(bench.frameDone(FrameKind::Full, 10.0, -1.0, 50.0));
  const double ends[] = {10.02, 10.06, 10.08, 10.12};  // 20, 40, 20, 40 ms
  for (double end : ends) {
    EXPECT_EQ(bench.step(), 2.0f);
    EXPECT_FALSE(bench.frameDone(FrameKind::Moving, end, end - 0.01, 8.0));
  }
  EXPECT_EQ(bench.step(), 0.0f);
  EXPECT_FALSE(bench.frameDone(FrameKind::Kept, 10.15, 10.11, 0.0));
  EXPECT_TRUE(bench.frameDone(FrameKind::Full, 10.41, 10.11, 100.0));
  EXPECT_EQ(bench.movingLine(), "moving: mean 30.0 ms, p95 40.0 ms, fps 33.3 (4 frames)");
  EXPECT_EQ(bench.fullFrameLine(), "full frame: 0.300 s after the input stopped");
  EXPECT_EQ(bench.renderLine(), "render: mean 8.0 ms of the moving frames");
}

// --benchmark-motion on a small cloud: three lines on stdout, and its full
// frame after the orbit is the frame pbpr-batch renders with the style the
// viewer saved, and a --no-motion run's, pixel for pixel (one pipeline on
// one driver: no tolerance).
TEST(Viewer, BenchmarkMotionPrintsMovingAndFullFrameLines) {
  const std::string render = outputPath("motion_full.png"), style = outputPath("motion_style.json"),
                    still = outputPath("motion_no_motion.png"),
                    batch = outputPath("motion_batch.png");
  const std::vector<std::string> common{
      "builtin:sphere", "--benchmark-motion", "3", "--width", "320", "--height", "240"};
  std::vector<std::string> moving = common, full = common;
  moving.insert(moving.end(), {"--save-render", render, "--save-style", style});
  full.insert(full.end(), {"--no-motion", "--save-render", still});
  const pbpr::test::ProcessResult r = pbpr::test::runViewer(moving);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  std::cout << r.out;
  const std::regex lines(
      "moving: mean [0-9.]+ ms, p95 [0-9.]+ ms, fps [0-9.]+ \\(3 frames\\)\n"
      "full frame: [0-9]+\\.[0-9]{3} s after the input stopped\n"
      "frame: view 160 x 240 \\(window 320 x 240\\), moving 32 x 48 \\(scale 0.2, "
      "painterly.layers=1, [^)]*\\), 100000 points\n");
  EXPECT_TRUE(std::regex_match(r.out, lines)) << r.out;
  const pbpr::test::ProcessResult s = pbpr::test::runViewer(full);
  ASSERT_EQ(s.exitCode, 0) << s.err;
  EXPECT_NE(s.out.find("moving frames in full (--no-motion)"), std::string::npos) << s.out;
  const pbpr::test::ProcessResult b = pbpr::test::runProcess(
      {PBPR_BATCH_EXE, "render", "builtin:sphere", "--style", style, "-o", batch});
  ASSERT_EQ(b.exitCode, 0) << b.err;
  const cv::Mat a = cv::imread(render), c = cv::imread(batch), n = cv::imread(still);
  ASSERT_FALSE(a.empty());
  EXPECT_TRUE(pbpr::test::identical(a, c)) << "the full frame differs from pbpr-batch's";
  EXPECT_TRUE(pbpr::test::identical(a, n)) << "the full frame differs from --no-motion's";
}

TEST(Viewer, BenchmarkMotionOfNoFramesIsAUsageError) {
  const pbpr::test::ProcessResult r =
      pbpr::test::runProcess({PBPR_VIEWER_EXE, "builtin:sphere", "--benchmark-motion", "0"});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.err.find("--benchmark-motion N needs N >= 1"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}
