// pbpr-viewer's camera paths on the test binary's own Xvfb, scripted: the
// keys it adds are the views it showed and the path file it saves loads;
// pbpr-batch path renders that recorded path (frames, manifest, video); and
// the viewer's view at a path time is batch's frame at that time, pixel for
// pixel; the Path panel's edits (moving, deleting, re-timing keys, playing)
// hold the path valid.
#include <gtest/gtest.h>

#include <pbpr/camera_path.h>
#include <pbpr/error.h>
#include <pbpr/style.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "image_compare.h"
#include "path_player.h"
#include "run_process.h"
#include "viewer_process.h"

namespace fs = std::filesystem;
using pbpr::test::ProcessResult;
using pbpr::test::runProcess;
using pbpr::test::runViewer;

namespace {

std::string scratch(const std::string& name) {
  return (fs::path(pbpr::test::scratchDir("viewer_path")) / name).string();
}

// Three keys from the scripted viewer, 1.5 s apart, in the impasto style
// (so that a path that lost its style renders otherwise); also the style
// file of its last view.
struct Recorded {
  std::string path, lastView;
};

const Recorded& recordedPath() {
  static Recorded r;
  if (!r.path.empty()) return r;
  r.path = scratch("recorded.json");
  r.lastView = scratch("recorded_last_view.json");
  const ProcessResult p = runViewer({"builtin:scene",
                                     "--style",
                                     "impasto",
                                     "--add-key",
                                     "0,12,1",
                                     "--add-key",
                                     "50,25,0.8",
                                     "--add-key",
                                     "110,35,0.65",
                                     "--key-spacing",
                                     "1.5",
                                     "--frames",
                                     "1",
                                     "--save-path",
                                     r.path,
                                     "--save-style",
                                     r.lastView,
                                     "--width",
                                     "480",
                                     "--height",
                                     "320"});
  EXPECT_EQ(p.exitCode, 0) << p.err;
  EXPECT_NE(p.err.find("wrote " + r.path + " (3 keys, 3 s)"), std::string::npos) << p.err;
  return r;
}

}  // namespace

TEST(ViewerPath, ScriptedKeysAreSavedAsAPathThatLoads) {
  const Recorded& r = recordedPath();
  const pbpr::CameraPath path = pbpr::CameraPath::load(r.path);  // throws for a bad file
  ASSERT_EQ(path.keys.size(), 3u);
  EXPECT_DOUBLE_EQ(path.keys[0].time, 0.0);
  EXPECT_DOUBLE_EQ(path.keys[1].time, 1.5);
  EXPECT_DOUBLE_EQ(path.keys[2].time, 3.0);
  EXPECT_EQ(path.speed, pbpr::PathSpeed::Keyed);
  // Each key is a different view of the same target (the orbit's centre).
  EXPECT_GT(glm::length(path.keys[1].eye - path.keys[0].eye), 0.5);
  EXPECT_GT(glm::length(path.keys[2].eye - path.keys[1].eye), 0.5);
  EXPECT_LT(glm::length(path.keys[2].target - path.keys[0].target), 1e-9);
  // The last key is the view the viewer showed last.
  const pbpr::Style last = pbpr::loadStyle(r.lastView);
  ASSERT_TRUE(last.camera.has_value());
  EXPECT_EQ(path.keys[2].eye, last.camera->eye);
  EXPECT_EQ(path.keys[2].target, last.camera->target);
  // The style in force travels with the path, without the window's size.
  ASSERT_FALSE(path.styleJson.empty());
  const pbpr::Style style = pbpr::styleFromJson(path.styleJson, r.path);
  EXPECT_EQ(style.name, "impasto");
  EXPECT_FALSE(style.hasSize);
}

TEST(ViewerPath, BatchRendersTheRecordedPathWithItsVideo) {
  // The acceptance command at a test's size: 2 fps over 4 s, 96 x 96.
  const Recorded& r = recordedPath();
  const fs::path dir = scratch("batch_path");
  const std::string video = (dir / "path.mp4").string();
  const ProcessResult b = runProcess({PBPR_BATCH_EXE, "path", "builtin:scene", "--camera-path",
                                      r.path, "-o", dir.string(), "--fps", "2", "--duration", "4",
                                      "--video", video, "--width", "96", "--height", "96"});
  ASSERT_EQ(b.exitCode, 0) << b.err;
  EXPECT_NE(b.err.find("3 keys, 3 s, 8 frames"), std::string::npos) << b.err;
  for (int f = 0; f < 8; ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%04d.png", f);
    const cv::Mat img = cv::imread((dir / name).string());
    ASSERT_FALSE(img.empty()) << name;
    EXPECT_EQ(img.size(), cv::Size(96, 96)) << name;
  }
  // The camera moves: the first and last frames differ.
  EXPECT_FALSE(pbpr::test::identical(cv::imread((dir / "frame_0000.png").string()),
                                     cv::imread((dir / "frame_0007.png").string())));
  std::ifstream in(dir / "run.json");
  const nlohmann::json manifest = nlohmann::json::parse(in);
  EXPECT_EQ(manifest["status"], "complete");
  EXPECT_EQ(manifest["complete"], 8);
  EXPECT_EQ(manifest["settings"]["frames"], 8);
  EXPECT_EQ(manifest["settings"]["style"]["name"], "impasto") << "the path's style";
  EXPECT_EQ(manifest["settings"]["camera_path"]["hash"].get<std::string>().rfind("fnv1a64:", 0),
            0u);
  cv::VideoCapture capture(video);
  ASSERT_TRUE(capture.isOpened()) << video;
  int frames = 0;
  for (cv::Mat frame; capture.read(frame); ++frames) EXPECT_EQ(frame.size(), cv::Size(96, 96));
  EXPECT_EQ(frames, 8) << video;
}

TEST(ViewerPath, ViewerAtAPathTimeIsBatchFramePixelForPixel) {
  // Key 1 (1.5 s) and a time between keys (0.75 s): frames 2 and 1 of 5
  // over the 3 s path. Viewer and batch load the same file, so they take
  // the same keys, the same style (its seed, its post steps, no
  // supersampling) and the same camera from CameraPath::cameraAt; the
  // viewer's view is its window less the panel, and batch renders at that
  // size. Both run the same pipeline on the same llvmpipe, which renders
  // deterministically, so nothing is left to differ: the bound is 0.
  const Recorded& r = recordedPath();
  const fs::path dir = scratch("batch_frames");
  cv::Size size;
  std::vector<std::pair<std::string, int>> cases = {{"1.5", 2}, {"0.75", 1}};
  std::vector<cv::Mat> views;
  for (const auto& [time, frame] : cases) {
    const std::string render = scratch("viewer_at_" + time + ".png");
    const ProcessResult v =
        runViewer({"builtin:scene", "--camera-path", r.path, "--path-time", time, "--frames", "2",
                   "--save-render", render, "--width", "480", "--height", "320"});
    ASSERT_EQ(v.exitCode, 0) << v.err;
    views.push_back(cv::imread(render));
    ASSERT_FALSE(views.back().empty()) << render;
    size = views.back().size();
  }
  const ProcessResult b =
      runProcess({PBPR_BATCH_EXE, "path", "builtin:scene", "--camera-path", r.path, "-o",
                  dir.string(), "--frames", "5", "--width", std::to_string(size.width), "--height",
                  std::to_string(size.height), "--frames-range", "1:3"});
  ASSERT_EQ(b.exitCode, 0) << b.err;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%04d.png", cases[i].second);
    const cv::Mat frame = cv::imread((dir / name).string());
    ASSERT_EQ(frame.size(), views[i].size()) << name;
    const pbpr::test::ImageDiff d = pbpr::test::diffImages(views[i], frame, 0);
    std::cout << "viewer at " << cases[i].first << " s vs batch " << name << ": max "
              << d.maxAbsDiff << ", " << d.failingFraction * 100 << "% of pixels differ\n";
    EXPECT_TRUE(pbpr::test::identical(views[i], frame)) << cases[i].first << " s";
  }
}

TEST(ViewerPath, BadPathOptionsAreRefusedNamingThem) {
  const ProcessResult noPath = runViewer({"builtin:sphere", "--path-time", "1", "--frames", "1"});
  EXPECT_EQ(noPath.exitCode, 2) << noPath.err;
  EXPECT_NE(noPath.err.find("--path-time needs a path"), std::string::npos) << noPath.err;
  const ProcessResult badKey =
      runViewer({"builtin:sphere", "--add-key", "10,95,1", "--frames", "1"});
  EXPECT_EQ(badKey.exitCode, 2) << badKey.err;
  EXPECT_NE(badKey.err.find("--add-key expects YAW,PITCH,ZOOM"), std::string::npos) << badKey.err;
  const std::string bad = scratch("bad_path.json");
  std::ofstream(bad) << R"({"keys": [{"eye": [0, 0, 0], "target": [0, 0, 0]}]})";
  const ProcessResult badFile =
      runViewer({"builtin:sphere", "--camera-path", bad, "--frames", "1"});
  EXPECT_EQ(badFile.exitCode, 1) << badFile.err;
  EXPECT_NE(badFile.err.find(bad), std::string::npos) << badFile.err;
  EXPECT_NE(badFile.err.find("key 0"), std::string::npos) << badFile.err;
  const ProcessResult late = runViewer({"builtin:sphere", "--add-key", "0,12,1", "--add-key",
                                        "40,12,1", "--path-time", "1.5", "--frames", "1"});
  EXPECT_EQ(late.exitCode, 2) << late.err;
  EXPECT_NE(late.err.find("--path-time 1.5 is outside the path (0 to 1 s)"), std::string::npos)
      << late.err;
}

// The Path panel's edits (viewer/path_player.h), without a window.
namespace {

pbpr::Camera cameraAt(double x) {
  pbpr::Camera c;
  c.eye = {x, 1.0, 5.0};
  c.target = {0.0, 0.5, 0.0};
  return c;
}

pbpr::viewer::PathEditor threeKeys() {
  pbpr::viewer::PathEditor editor;
  editor.keySpacing = 2.0;
  for (double x : {0.0, 1.0, 2.0}) pbpr::viewer::addKey(editor, cameraAt(x));
  return editor;
}

}  // namespace

TEST(ViewerPathEditor, KeysAreAddedAtTheSpacingAndMovedDeletedRetimedInOrder) {
  using namespace pbpr::viewer;
  PathEditor editor = threeKeys();
  ASSERT_EQ(editor.path.keys.size(), 3u);
  EXPECT_EQ(editor.path.keys[2].time, 4.0);
  EXPECT_EQ(editor.selected, 2);
  // Moving swaps the views; the times stay in increasing order.
  editor.selected = 0;
  moveSelectedKey(editor, +1);
  EXPECT_EQ(editor.selected, 1);
  EXPECT_EQ(editor.path.keys[0].eye.x, 1.0);
  EXPECT_EQ(editor.path.keys[1].eye.x, 0.0);
  EXPECT_EQ(editor.path.keys[0].time, 0.0);
  EXPECT_EQ(editor.path.keys[1].time, 2.0);
  moveSelectedKey(editor, -5);  // beyond the ends: nothing
  EXPECT_EQ(editor.selected, 1);
  // A time between the neighbours is taken; one past a neighbour is refused.
  EXPECT_TRUE(retimeSelectedKey(editor, 3.5));
  EXPECT_EQ(editor.path.keys[1].time, 3.5);
  EXPECT_FALSE(retimeSelectedKey(editor, 4.0));
  EXPECT_NE(editor.message.find("key 1"), std::string::npos) << editor.message;
  EXPECT_EQ(editor.path.keys[1].time, 3.5);
  EXPECT_NO_THROW(editor.path.validate());
  deleteSelectedKey(editor);
  ASSERT_EQ(editor.path.keys.size(), 2u);
  EXPECT_EQ(editor.path.keys[1].eye.x, 2.0);
  EXPECT_EQ(editor.selected, 1);
}

TEST(ViewerPathEditor, JumpingAndPlayingShowThePathsCamera) {
  using namespace pbpr::viewer;
  PathEditor editor = threeKeys();
  jumpToKey(editor, 1);
  ASSERT_TRUE(editor.view.has_value());
  EXPECT_EQ(editor.playhead, 2.0);
  EXPECT_EQ(editor.view->eye, editor.path.cameraAt(2.0).eye);
  // Playing moves the playhead by wall time; past the end it loops, or
  // stops at the last key.
  editor.playing = true;
  advancePlayhead(editor, 1.25);
  EXPECT_DOUBLE_EQ(editor.playhead, 3.25);
  EXPECT_EQ(editor.view->eye, editor.path.cameraAt(3.25).eye);
  advancePlayhead(editor, 1.0);
  EXPECT_DOUBLE_EQ(editor.playhead, 0.25);
  EXPECT_TRUE(editor.playing);
  editor.loop = false;
  advancePlayhead(editor, 10.0);
  EXPECT_EQ(editor.playhead, 4.0);
  EXPECT_FALSE(editor.playing);
  // The line drawn over the view runs through the keys' eyes.
  const std::vector<glm::dvec3> line = pathLine(editor.path, 8);
  ASSERT_EQ(line.size(), 17u);
  EXPECT_LT(glm::length(line.front() - editor.path.keys[0].eye), 1e-12);
  EXPECT_LT(glm::length(line[8] - editor.path.keys[1].eye), 1e-9);
  EXPECT_LT(glm::length(line.back() - editor.path.keys[2].eye), 1e-12);
}

TEST(ViewerPathEditor, SavingAPathWithoutKeysOrWithAStyleSaysSo) {
  using namespace pbpr::viewer;
  const std::string file = scratch("editor.json");
  PathEditor empty;
  try {
    savePath(empty, file, "");
    FAIL() << "a path without keys was saved";
  } catch (const pbpr::Error& e) {
    EXPECT_NE(std::string(e.what()).find(file + ": the path has no key"), std::string::npos);
  }
  savePath(threeKeys(), file, pbpr::toJson(pbpr::loadStyle("watercolour")));
  PathEditor loaded;
  loadPath(loaded, file);
  EXPECT_EQ(loaded.path.keys.size(), 3u);
  EXPECT_EQ(pbpr::styleFromJson(loaded.path.styleJson, file).name, "watercolour");
}
