// Camera paths (pbpr/camera_path.h): the curves pass through the keys,
// centripetal Catmull-Rom makes no loop where uniform Catmull-Rom does,
// constant speed spaces frames evenly along the eye's arc and eases at the
// ends, the JSON round trip, every refusal naming its key, and every
// example of docs/camera-paths.md read as the doc says.
#include <gtest/gtest.h>
#include <pbpr/camera_path.h>
#include <pbpr/error.h>

#include <fstream>
#include <glm/glm.hpp>
#include <sstream>

namespace {

using pbpr::CameraKey;
using pbpr::CameraPath;
using pbpr::PathInterpolation;
using pbpr::PathSpeed;

CameraKey key(double time, glm::dvec3 eye, glm::dvec3 target = {0, 0, -100}) {
  CameraKey k;
  k.time = time;
  k.eye = eye;
  k.target = target;
  return k;
}

// Keys unevenly spaced: a long segment, a very short one, a long one.
CameraPath unevenPath() {
  CameraPath p;
  p.keys = {key(0, {0, 0, 0}), key(1, {10, 0, 0}), key(2, {10.3, 0.3, 0}), key(3, {20, 0.3, 0})};
  return p;
}

// Uniform Catmull-Rom between p1 and p2: the control that loops.
glm::dvec3 uniformCatmullRom(glm::dvec3 p0, glm::dvec3 p1, glm::dvec3 p2, glm::dvec3 p3, double u) {
  return 0.5 * ((2.0 * p1) + (-p0 + p2) * u + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * u * u +
                (-p0 + 3.0 * p1 - 3.0 * p2 + p3) * u * u * u);
}

// Whether a run of points always moves forward along the chord from the
// first to the last (a loop or cusp goes back somewhere).
bool movesForward(const std::vector<glm::dvec3>& points) {
  const glm::dvec3 chord = glm::normalize(points.back() - points.front());
  for (std::size_t i = 1; i < points.size(); ++i) {
    if (glm::dot(points[i] - points[i - 1], chord) < 0.0) return false;
  }
  return true;
}

TEST(CameraPath, PassesThroughItsKeysAtTheirTimes) {
  for (PathInterpolation interpolation :
       {PathInterpolation::Centripetal, PathInterpolation::Linear}) {
    CameraPath p = unevenPath();
    p.interpolation = interpolation;
    p.keys[2].time = 2.5;  // uneven times too
    p.keys[1].fovYDegrees = 25.0;
    for (const CameraKey& k : p.keys) {
      const pbpr::Camera c = p.cameraAt(k.time);
      EXPECT_EQ(c.eye, k.eye) << k.time;
      EXPECT_EQ(c.target, k.target) << k.time;
      EXPECT_FLOAT_EQ(c.fovYDegrees, static_cast<float>(k.fovYDegrees));
    }
  }
}

TEST(CameraPath, CentripetalMakesNoLoopWhereUniformCatmullRomDoes) {
  const CameraPath p = unevenPath();
  std::vector<glm::dvec3> centripetal, uniform;
  const auto& k = p.keys;
  for (int i = 0; i <= 200; ++i) {
    const double u = i / 200.0;
    centripetal.push_back(p.cameraAt(1.0 + u).eye);  // the short segment, keys 1 to 2
    uniform.push_back(uniformCatmullRom(k[0].eye, k[1].eye, k[2].eye, k[3].eye, u));
  }
  EXPECT_FALSE(movesForward(uniform)) << "the control should loop on these keys";
  EXPECT_TRUE(movesForward(centripetal));
  // Nor does it bulge out: it stays within the short segment's length of it.
  const double chord = glm::length(k[2].eye - k[1].eye);
  for (const glm::dvec3& e : centripetal) {
    EXPECT_LT(glm::length(e - k[1].eye), 1.5 * chord);
  }
}

TEST(CameraPath, TwoKeysAreAStraightDollyAndOneKeyAStill) {
  CameraPath p;
  p.keys = {key(0, {0, 1, 10}), key(4, {0, 1, 2})};
  for (int i = 0; i <= 40; ++i) {
    const pbpr::Camera c = p.cameraAt(i / 10.0);
    EXPECT_NEAR(c.eye.x, 0.0, 1e-12);
    EXPECT_NEAR(c.eye.y, 1.0, 1e-12);
    EXPECT_NEAR(c.eye.z, 10.0 - 2.0 * (i / 10.0), 1e-9);
  }
  CameraPath still;
  still.keys = {key(0, {1, 2, 3})};
  EXPECT_EQ(still.duration(), 0.0);
  EXPECT_EQ(still.frameCount(24.0), 1);
  EXPECT_EQ(still.cameraAt(7.0).eye, glm::dvec3(1, 2, 3));
}

TEST(CameraPath, ConstantSpeedSpacesFramesEvenlyAlongTheEyesArc) {
  CameraPath p = unevenPath();
  p.keys[1].time = 0.1;  // keyed, the first long segment would rush
  p.speed = PathSpeed::Constant;
  p.easeIn = p.easeOut = 0.0;
  const int frames = 61;
  // The eye's arc between consecutive frames, summed over small steps.
  const auto arc = [&p](double a, double b) {
    double length = 0.0;
    for (int i = 0; i < 32; ++i) {
      length += glm::length(p.cameraAt(a + (b - a) * (i + 1) / 32.0).eye -
                            p.cameraAt(a + (b - a) * i / 32.0).eye);
    }
    return length;
  };
  std::vector<double> steps;
  for (int f = 1; f < frames; ++f) {
    steps.push_back(arc(p.frameTime(f - 1, frames), p.frameTime(f, frames)));
  }
  const double first = steps.front();
  for (double s : steps) EXPECT_NEAR(s, first, 0.005 * first);
  // Keyed, the same path is far from even.
  p.speed = PathSpeed::Keyed;
  const double keyedFirst = glm::length(p.cameraAt(p.frameTime(1, frames)).eye - p.keys[0].eye);
  EXPECT_GT(keyedFirst, 3.0 * first);
}

TEST(CameraPath, ConstantSpeedEasesInAndOut) {
  CameraPath p;
  p.keys = {key(0, {0, 0, 0}), key(10, {10, 0, 0})};
  p.speed = PathSpeed::Constant;
  p.easeIn = p.easeOut = 0.25;
  // At the ends the speed starts from 0; in the middle it is constant at
  // 1 / (1 - 0.25) of the mean.
  EXPECT_NEAR(p.cameraAt(0.1).eye.x, 0.1 * 0.1 / (2 * 2.5) / 0.75, 1e-4);
  EXPECT_NEAR(p.cameraAt(5.0).eye.x, 5.0, 1e-4);
  EXPECT_NEAR(p.cameraAt(6.0).eye.x - p.cameraAt(5.0).eye.x, 1.0 / 0.75, 1e-4);
  EXPECT_NEAR(p.cameraAt(10.0 - 0.1).eye.x, 10.0 - 0.1 * 0.1 / (2 * 2.5) / 0.75, 1e-4);
  double last = 0.0;
  for (int i = 1; i <= 100; ++i) {
    const double x = p.cameraAt(i / 10.0).eye.x;
    EXPECT_GT(x, last);
    last = x;
  }
}

TEST(CameraPath, FovChangesEvenlyInImageScaleAndUpStaysUsable) {
  CameraPath p;
  p.keys = {key(0, {0, 0, 5}, {0, 0, 0}), key(2, {0, 5, 0.001}, {0, 0, 0})};
  p.keys[0].fovYDegrees = 20.0;
  p.keys[1].fovYDegrees = 60.0;
  p.keys[1].up = {0, 0, -1};
  const double mid = 0.5 * (std::tan(glm::radians(10.0)) + std::tan(glm::radians(30.0)));
  EXPECT_NEAR(p.cameraAt(1.0).fovYDegrees, glm::degrees(2.0 * std::atan(mid)), 1e-4);
  for (int i = 0; i <= 20; ++i) {
    EXPECT_NO_THROW(p.cameraAt(i / 10.0).validate()) << i;  // up never parallel to the view
  }
}

TEST(CameraPath, RoundTripsThroughJson) {
  CameraPath p = unevenPath();
  p.speed = PathSpeed::Constant;
  p.easeIn = 0.1;
  p.easeOut = 0.3;
  p.interpolation = PathInterpolation::Linear;
  p.keys[2].up = {0, 0.8, 0.6};
  p.keys[3].fovYDegrees = 55.5;
  p.styleName = "watercolour";
  const CameraPath q = CameraPath::fromJson(p.toJson(), "round trip");
  ASSERT_EQ(q.keys.size(), p.keys.size());
  for (std::size_t i = 0; i < p.keys.size(); ++i) {
    EXPECT_EQ(q.keys[i].time, p.keys[i].time);
    EXPECT_EQ(q.keys[i].eye, p.keys[i].eye);
    EXPECT_EQ(q.keys[i].target, p.keys[i].target);
    EXPECT_EQ(q.keys[i].up, p.keys[i].up);
    EXPECT_EQ(q.keys[i].fovYDegrees, p.keys[i].fovYDegrees);
  }
  EXPECT_EQ(q.speed, p.speed);
  EXPECT_EQ(q.interpolation, p.interpolation);
  EXPECT_EQ(q.easeIn, 0.1);
  EXPECT_EQ(q.easeOut, 0.3);
  EXPECT_EQ(q.styleName, "watercolour");
  EXPECT_EQ(q.toJson(), p.toJson());
}

TEST(CameraPath, TimesLeftOutAreSpreadEvenly) {
  const CameraPath p = CameraPath::fromJson(R"({"duration": 6, "keys": [
      {"eye": [0, 0, 5], "target": [0, 0, 0]}, {"eye": [1, 0, 5], "target": [0, 0, 0]},
      {"eye": [2, 0, 5], "target": [0, 0, 0], "time": 4}, {"eye": [3, 0, 5], "target": [0, 0, 0]},
      {"eye": [4, 0, 5], "target": [0, 0, 0]}]})",
                                            "times");
  const std::vector<double> expected = {0, 2, 4, 5, 6};
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_EQ(p.keys[i].time, expected[i]) << i;
  const CameraPath noTimes = CameraPath::fromJson(
      R"({"keys": [{"eye": [0, 0, 5], "target": [0, 0, 0]}, {"eye": [1, 0, 5], "target": [0, 0, 0]},
                  {"eye": [2, 0, 5], "target": [0, 0, 0]}]})",
      "no times");
  EXPECT_EQ(noTimes.keys[2].time, 2.0);
  EXPECT_EQ(noTimes.duration(), 2.0);
}

// The message of reading `text` as a path, which must be refused.
std::string refusal(const std::string& text) {
  try {
    CameraPath::fromJson(text, "bad.json");
  } catch (const pbpr::UsageError& e) {
    return std::string("a UsageError (exit 2) from a file: ") + e.what();
  } catch (const pbpr::Error& e) {
    return e.what();
  }
  return "accepted";
}

TEST(CameraPath, RefusesBadPathsNamingTheKey) {
  const std::string ok = R"("target": [0, 0, 0])";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"({"keys": []})", "bad.json: keys: a camera path needs at least one key"},
      {R"({"speed": "constant"})", "bad.json: no \"keys\""},
      {R"({"keys": [{"time": 0, "eye": [0,0,5], )" + ok + R"(}, {"time": 1, "eye": [0,0,4], )" +
           ok + R"(}, {"time": 1, "eye": [0,0,3], )" + ok + "}]}",
       "bad.json: key 2: its time (1.000000 s) must be after key 1's"},
      {R"({"keys": [{"eye": [0,0,5], )" + ok + R"(}, {"eye": [0,"NaN",4], )" + ok + "}]}",
       "bad.json: key 1: eye must be a number, got \"NaN\""},
      {R"({"keys": [{"eye": [0,0,5], )" + ok + R"(}, {"eye": [0,1e999,4], )" + ok + "}]}",
       "bad.json: not JSON"},
      {R"({"keys": [{"eye": [0,0,0], )" + ok + "}]}",
       "bad.json: key 0: eye and target are the same point"},
      {R"({"keys": [{"eye": [0,0,5], )" + ok + R"(}, {"eye": [0,3,0], "up": [0,2,0], )" + ok +
           "}]}",
       "bad.json: key 1: up must not be zero or parallel to the view direction"},
      {R"({"keys": [{"eye": [0,0,5], "fov": 180, )" + ok + "}]}",
       "bad.json: key 0: vertical field of view must be in (0, 180) degrees"},
      {R"({"keys": [{"eye": [0,0,5], "tiem": 0, )" + ok + "}]}",
       "bad.json: key 0: unknown member 'tiem'"},
      {R"({"keys": [{"eye": [0,0], )" + ok + "}]}",
       "bad.json: key 0: eye must be an array of 3 numbers"},
      {R"({"keys": [{"eye": [0,0,5], )" + ok + R"(}], "interpolation": "cubic"})",
       "bad.json: interpolation must be one of centripetal, linear, got \"cubic\""},
      {R"({"keys": [{"eye": [0,0,5], )" + ok + R"(}], "speed": "fast"})",
       "bad.json: speed must be one of keyed, constant"},
      {R"({"keys": [{"eye": [0,0,5], )" + ok + R"(}], "ease": 0.2})",
       "bad.json: ease applies to speed \"constant\" only"},
      {R"({"keys": [{"eye": [0,0,5], )" + ok + R"(}], "speed": "constant", "ease": 0.7})",
       "bad.json: ease: in and out must each be in [0, 1] and together at most 1"},
      {R"({"keys": [{"eye": [0,0,5], )" + ok + R"(}], "version": 2})",
       "bad.json: version 2 is not known"},
      {R"({"keys": [{"eye": [0,0,5], )" + ok + R"(}], "loop": true})",
       "bad.json: unknown member 'loop'"},
      {R"({"keys": [{"eye": [0,0,5], )" + ok + R"(}], "style": {"painterly": {"layerz": 2}}})",
       "bad.json: style"},
      {R"({"keys": [)", "bad.json: not JSON"},
  };
  for (const auto& [text, expected] : cases) {
    const std::string message = refusal(text);
    EXPECT_EQ(message.rfind(expected, 0), 0u) << text << "\n  gave: " << message;
  }
}

TEST(CameraPath, ValidateRefusesKeysBuiltInCode) {
  CameraPath p;
  EXPECT_THROW(p.validate(), pbpr::UsageError);
  p.keys = {key(0, {0, 0, 5}), key(1, {0, 0, std::nan("")})};
  try {
    p.validate();
    ADD_FAILURE() << "a NaN eye was accepted";
  } catch (const pbpr::UsageError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("key 1: ", 0), 0u) << e.what();
  }
}

// The ```json blocks of docs/camera-paths.md load; the ```json refused
// blocks are refused.
TEST(CameraPath, EveryExampleOfTheDocReadsAsTheDocSays) {
  std::ifstream in(std::string(PBPR_DOCS_DIR) + "/camera-paths.md");
  ASSERT_TRUE(in) << "docs/camera-paths.md";
  std::string line, block, kind;
  int valid = 0, refused = 0;
  bool inBlock = false;
  while (std::getline(in, line)) {
    if (!inBlock && line.rfind("```json", 0) == 0) {
      inBlock = true;
      kind = line.substr(7);
      block.clear();
    } else if (inBlock && line.rfind("```", 0) == 0) {
      inBlock = false;
      const std::string message = refusal(block);
      if (kind == " refused") {
        EXPECT_NE(message, "accepted") << block;
        ++refused;
      } else {
        EXPECT_EQ(message, "accepted") << block;
        ++valid;
      }
    } else if (inBlock) {
      block += line + "\n";
    }
  }
  EXPECT_GE(valid, 4);
  EXPECT_GE(refused, 2);
}

}  // namespace
