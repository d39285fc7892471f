// Gaussian splat captures read as points (the 3DGS PLY through the fast PLY
// reader, .splat records): every Gaussian's colour by the degree-0
// spherical-harmonic formula, opacity, scales and rotation against the
// generated scene's own numbers (tools/splat_scene), normals against the
// surfaces the Gaussians were made from, properties in any order, and the
// PLY rule that normals which are all zero are none.
#include <gtest/gtest.h>
#include <pbpr/error.h>
#include <pbpr/io.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "fast_readers_common.h"
#include "splat_scene.h"

namespace pbpr {
namespace {

namespace gen = splatgen;
using test::readers::Format;
using test::readers::ply;
using test::readers::Prop;

struct Read {
  PointCloud cloud;
  LoadReport report;
};

Read read(const std::string& path, const std::string& reader = "auto") {
  LoadOptions options;
  options.reader = reader;
  options.computeSamplingInterval = false;
  Read r;
  r.cloud = loadInputs({path}, options, &r.report);
  return r;
}

gen::Scene smallScene(int shDegree = 3) {
  gen::SceneOptions o;
  o.surfaceGaussians = 3000;
  o.transparentGaussians = 150;
  o.floaters = 10;
  o.shDegree = shDegree;
  return gen::makeScene(o);
}

std::string writePly(const std::string& name, const gen::Scene& scene,
                     const gen::PlyOptions& options = {}) {
  return test::readers::write(name, gen::write3dgsPly(scene, options));
}

// The formula's channel in 0..255 before rounding: 255 clamp(0.5 + C0 f_dc, 0, 1).
double formulaChannel(float fdc) {
  return 255.0 * std::clamp(0.5 + gen::kShC0 * static_cast<double>(fdc), 0.0, 1.0);
}

// The angle between two axes in degrees, either sign of either.
double axisAngleDegrees(const glm::vec3& a, const glm::vec3& b) {
  const double c = std::abs(glm::dot(glm::normalize(glm::dvec3(a)), glm::normalize(glm::dvec3(b))));
  return std::acos(std::min(1.0, c)) * 180.0 / 3.14159265358979;
}

TEST(SplatReader, TheGaussiansOfA3dgsPlyFollowTheFormulas) {
  const gen::Scene scene = smallScene();
  const Read r = read(writePly("scene.ply", scene));
  const PointCloud& c = r.cloud;
  ASSERT_EQ(c.size(), scene.gaussians.size());
  ASSERT_TRUE(c.hasColor() && c.hasOpacity() && c.hasSplats() && c.hasNormals());
  EXPECT_EQ(r.report.inputs.at(0).metadata.at("splat.sh_degree"), "3");
  EXPECT_EQ(r.report.inputs.at(0).metadata.at("splat.sh_rest"), "45");
  double worstColour = 0.0, worstOpacity = 0.0, worstScale = 0.0, worstRotation = 0.0;
  std::size_t clamped = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const gen::Gaussian& g = scene.gaussians[i];
    EXPECT_EQ(c.world(i), glm::dvec3(g.position)) << i;
    for (int k = 0; k < 3; ++k) {
      const double want = formulaChannel(g.fdc[k]);
      if (want == 0.0 || want == 255.0) ++clamped;
      worstColour = std::max(worstColour, std::abs(c.colors[i][k] - want));
      const double scale = std::exp(static_cast<double>(g.logScale[k]));
      worstScale = std::max(worstScale, std::abs(c.splatScales[i][k] - scale) / scale);
    }
    const double alpha = 1.0 / (1.0 + std::exp(-static_cast<double>(g.opacityLogit)));
    worstOpacity = std::max(worstOpacity, std::abs(c.opacities[i] - alpha));
    // q and -q are one rotation; the file's is of any length.
    const glm::dvec4 want = glm::normalize(glm::dvec4(g.rot));
    const glm::quat& q = c.splatRotations[i];
    const double dot = std::abs(want.x * q.w + want.y * q.x + want.z * q.y + want.w * q.z);
    worstRotation = std::max(worstRotation, 1.0 - dot);
  }
  EXPECT_LE(worstColour, 0.5 + 1e-6) << "rounded to the nearest of 255 steps";
  EXPECT_GT(clamped, 0u) << "the scene has channels beyond [0, 1], which the formula clamps";
  EXPECT_LT(worstOpacity, 1e-6);
  EXPECT_LT(worstScale, 1e-6);
  EXPECT_LT(worstRotation, 1e-6);
}

TEST(SplatReader, NormalsAreTheSurfacesWithinTwoDegrees) {
  const gen::Scene scene = smallScene();
  const PointCloud c = read(writePly("normals.ply", scene)).cloud;
  ASSERT_EQ(c.normals.size(), scene.gaussians.size());
  double worst = 0.0;
  std::size_t surface = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (scene.gaussians[i].kind != gen::Kind::Surface) continue;
    ++surface;
    ASSERT_NEAR(glm::length(c.normals[i]), 1.0f, 1e-5f) << i;
    worst = std::max(worst, axisAngleDegrees(c.normals[i], scene.gaussians[i].surfaceNormal));
  }
  EXPECT_EQ(surface, 3000u);
  EXPECT_LE(worst, 2.0);
  std::cout << "3DGS PLY: the worst normal is " << worst << " degrees from its surface\n";
}

TEST(SplatReader, PropertiesInAnyOrderAndAsciiReadTheSame) {
  const gen::Scene scene = smallScene(2);
  gen::PlyOptions inria;
  inria.shuffleRest = false;
  gen::PlyOptions shuffled;
  shuffled.shuffleAll = true;
  shuffled.zeroNormals = false;
  gen::PlyOptions ascii;
  ascii.ascii = true;
  const PointCloud a = read(writePly("inria.ply", scene, inria)).cloud;
  const Read b = read(writePly("shuffled.ply", scene, shuffled));
  const PointCloud c = read(writePly("ascii.ply", scene, ascii)).cloud;
  EXPECT_EQ(b.report.inputs.at(0).metadata.at("splat.sh_degree"), "2");
  for (const PointCloud* other : {&b.cloud, &c}) {
    EXPECT_EQ(a.positions, other->positions);
    EXPECT_EQ(a.colors, other->colors);
    EXPECT_EQ(a.opacities, other->opacities);
    EXPECT_EQ(a.splatScales, other->splatScales);
    EXPECT_EQ(a.splatRotations, other->splatRotations);
    EXPECT_EQ(a.normals, other->normals);
  }
}

TEST(SplatReader, SplatRecordsFollowTheFormulasWithinTheirBytes) {
  const gen::Scene scene = smallScene(0);
  const std::string path = test::readers::write("scene.splat", gen::writeSplat(scene));
  const Read r = read(path);
  const PointCloud& c = r.cloud;
  const std::vector<std::size_t> order = gen::splatOrder(scene);
  ASSERT_EQ(c.size(), order.size());
  EXPECT_EQ(r.report.inputs.at(0).reader, ".splat records");
  double worstColour = 0.0, worstOpacity = 0.0, worstNormal = 0.0;
  std::vector<double> normalErrors;
  for (std::size_t k = 0; k < c.size(); ++k) {
    const gen::Gaussian& g = scene.gaussians[order[k]];
    EXPECT_EQ(c.world(k), glm::dvec3(g.position)) << k;
    for (int j = 0; j < 3; ++j)
      worstColour = std::max(worstColour, std::abs(c.colors[k][j] - formulaChannel(g.fdc[j])));
    worstOpacity = std::max(worstOpacity, std::abs(double(c.opacities[k]) - g.opacity()));
    EXPECT_NEAR(c.splatScales[k].x, g.scale().x, 1e-6f * g.scale().x);
    if (g.kind == gen::Kind::Surface)
      normalErrors.push_back(axisAngleDegrees(c.normals[k], g.surfaceNormal));
  }
  // The bytes hold 255 (color * 255) truncated: within one step of the formula.
  EXPECT_LT(worstColour, 1.0);
  EXPECT_LT(worstOpacity, 1.0 / 255.0);
  // Eight bits per quaternion component, cut by the writer: read at the
  // middle of each byte's bin the axes are within a degree (the median 0.2;
  // reading the bytes' own values gives 0.75 and up to 1.6).
  std::sort(normalErrors.begin(), normalErrors.end());
  worstNormal = normalErrors.back();
  EXPECT_LE(worstNormal, 2.0);
  EXPECT_LT(normalErrors[normalErrors.size() / 2], 0.4);
  std::cout << ".splat: normals from 8-bit rotations, median "
            << normalErrors[normalErrors.size() / 2] << ", worst " << worstNormal
            << " degrees from their surfaces\n";
}

TEST(SplatReader, AllZeroNormalsAreNoNormalsWhateverReadsThePly) {
  const std::vector<Prop> props{{"float", "x"},  {"float", "y"},  {"float", "z"},
                                {"float", "nx"}, {"float", "ny"}, {"float", "nz"}};
  std::vector<std::vector<double>> rows;
  for (int i = 0; i < 40; ++i) rows.push_back({0.1 * i, 0.2 * (i % 7), 0.3 * (i % 5), 0, 0, 0});
  for (Format f : {Format::Ascii, Format::LittleEndian}) {
    const std::string zero = test::readers::write(
        std::string("zero_normals_") + test::readers::formatName(f) + ".ply", ply(f, props, rows));
    rows[3][4] = 1.0;  // one real normal: the file has normals
    const std::string one = test::readers::write(
        std::string("one_normal_") + test::readers::formatName(f) + ".ply", ply(f, props, rows));
    rows[3][4] = 0.0;
    for (const char* reader : {"pbpr", "pcl"}) {
      SCOPED_TRACE(std::string(reader) + " " + test::readers::formatName(f));
      EXPECT_FALSE(read(zero, reader).cloud.hasNormals());
      const PointCloud withOne = read(one, reader).cloud;
      ASSERT_TRUE(withOne.hasNormals());
      EXPECT_EQ(withOne.normals[3], glm::vec3(0, 1, 0));
      EXPECT_EQ(withOne.normals[4], glm::vec3(0, 0, 0));
    }
  }
}

TEST(SplatReader, SomeOfAGaussiansPropertiesAreAWarningAndPlainPoints) {
  const std::vector<Prop> props{{"float", "x"},       {"float", "y"},      {"float", "z"},
                                {"float", "f_dc_0"},  {"float", "f_dc_1"}, {"float", "f_dc_2"},
                                {"float", "opacity"}, {"float", "rot_0"}};
  std::vector<std::vector<double>> rows;
  for (int i = 0; i < 20; ++i)
    rows.push_back({0.1 * i, 0.3 * (i % 3), 0.2 * (i % 4), 1, 2, 3, 0, 1});
  const std::string path =
      test::readers::write("partial_gaussians.ply", ply(Format::LittleEndian, props, rows));
  const Read r = read(path);
  EXPECT_FALSE(r.cloud.hasSplats());
  EXPECT_FALSE(r.cloud.hasColor());
  ASSERT_EQ(r.report.warnings.size(), 1u);
  EXPECT_NE(r.report.warnings[0].find(path), std::string::npos) << r.report.warnings[0];
  EXPECT_NE(r.report.warnings[0].find("scale_0 scale_1 scale_2 rot_1 rot_2 rot_3"),
            std::string::npos)
      << r.report.warnings[0];
}

TEST(SplatReader, AnUnknownCountOfHigherCoefficientsIsAWarning) {
  std::vector<Prop> props{{"float", "x"}, {"float", "y"}, {"float", "z"}};
  for (const char* n : {"f_dc_0", "f_dc_1", "f_dc_2", "f_rest_0", "f_rest_1", "opacity", "scale_0",
                        "scale_1", "scale_2", "rot_0", "rot_1", "rot_2", "rot_3"})
    props.push_back({"float", n});
  std::vector<std::vector<double>> rows;
  for (int i = 0; i < 10; ++i)
    rows.push_back({0.1 * i, 0.2 * (i % 3), 0.1, 0, 0, 0, 0, 0, 0, -3, -3, -5, 1, 0, 0, 0});
  const Read r = read(test::readers::write("odd_rest.ply", ply(Format::LittleEndian, props, rows)));
  EXPECT_TRUE(r.cloud.hasSplats());
  EXPECT_EQ(r.report.inputs.at(0).metadata.at("splat.sh_degree"), "unknown");
  ASSERT_EQ(r.report.warnings.size(), 1u);
  EXPECT_NE(r.report.warnings[0].find("2 f_rest_*"), std::string::npos) << r.report.warnings[0];
  // f_dc 0: grey; scales e^-3, e^-3, e^-5: the third axis (z, identity) is the normal.
  EXPECT_EQ(r.cloud.colors[0], glm::u8vec3(128));
  EXPECT_NEAR(r.cloud.opacities[0], 0.5f, 1e-7f);
  EXPECT_EQ(r.cloud.normals[0], glm::vec3(0, 0, 1));
}

TEST(SplatReader, ValuesNoGaussianHasAreReadAsUnknown) {
  std::vector<Prop> props{{"float", "x"}, {"float", "y"}, {"float", "z"}};
  for (const char* n : {"f_dc_0", "f_dc_1", "f_dc_2", "opacity", "scale_0", "scale_1", "scale_2",
                        "rot_0", "rot_1", "rot_2", "rot_3"})
    props.push_back({"float", n});
  const double nan = std::nan("");
  const std::vector<std::vector<double>> rows = {
      {0, 0, 0, nan, 40, -40, nan, -2, -2, -2, 1, 0, 0, 0},  // round: no axis
      {1, 0, 0, 0, 0, 0, 0, 200, -2, -4, 1, 0, 0, 0},        // a scale beyond float
      {0, 1, 0, 0, 0, 0, 0, -2, -3, -4, 0, 0, 0, 0},         // a rotation of length 0
      {0, 0, 1, 0, 0, 0, 0, -2, -3, -4, nan, 0, 0, 0},       // a rotation not finite
      {nan, 0, 1, 0, 0, 0, 0, -2, -3, -4, 1, 0, 0, 0},       // no position: dropped
      {1, 1, 1, 0, 0, 0, 50, -4, -2, -3, 0, 0, 0, 2}};       // x shortest, turned about z
  const Read r = read(test::readers::write("odd_values.ply", ply(Format::Ascii, props, rows)));
  const PointCloud& c = r.cloud;
  ASSERT_EQ(c.size(), 5u);
  EXPECT_EQ(r.report.inputs.at(0).droppedNonFinite, 1u);
  EXPECT_EQ(c.colors[0], glm::u8vec3(128, 255, 0)) << "NaN is 0, the rest clamped";
  EXPECT_EQ(c.opacities[0], 0.0f);
  EXPECT_EQ(c.normals[0], glm::vec3(0.0f));
  EXPECT_EQ(c.splatScales[1], glm::vec3(0.0f));
  EXPECT_EQ(c.normals[1], glm::vec3(0.0f));
  EXPECT_EQ(c.splatRotations[2], glm::quat(1, 0, 0, 0));
  EXPECT_EQ(c.normals[2], glm::vec3(0.0f));
  EXPECT_EQ(c.splatRotations[3], glm::quat(1, 0, 0, 0));
  EXPECT_EQ(c.opacities[4], 1.0f);
  // Half a turn about z: the x axis points along -x.
  EXPECT_NEAR(c.normals[4].x, -1.0f, 1e-6f);
  EXPECT_NEAR(c.splatRotations[4].z, 1.0f, 1e-7f);
  EXPECT_NO_THROW(c.validate());
}

TEST(SplatReader, ASplatFileOfPartRecordsIsRefusedNamingTheFile) {
  std::string bytes = gen::writeSplat(smallScene(0));
  bytes.resize(32 * 5 + 7);
  const std::string path = test::readers::write("cut.splat", bytes);
  try {
    read(path);
    FAIL() << "read a .splat of 5 records and 7 bytes";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path), std::string::npos) << m;
    EXPECT_NE(m.find("5 records and 7 bytes"), std::string::npos) << m;
  }
}

TEST(SplatReader, ACompressedSplatPlyIsRefusedSayingWhatItIs) {
  std::string bytes =
      "ply\nformat binary_little_endian 1.0\nelement chunk 1\nproperty float min_x\n"
      "element vertex 2\nproperty uint packed_position\nproperty uint packed_rotation\n"
      "end_header\n";
  bytes += std::string(4 + 2 * 8, '\0');
  const std::string path = test::readers::write("capture.compressed.ply", bytes);
  try {
    read(path);
    FAIL() << "read a compressed splat PLY";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path), std::string::npos) << m;
    EXPECT_NE(m.find("compressed Gaussian splat PLY"), std::string::npos) << m;
  }
}

TEST(SplatReader, TheSplatArraysGoThroughKeepAppendAndValidate) {
  PointCloud a;
  a.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  a.opacities = {0.1f, 0.2f, 0.3f};
  a.splatScales = {{1, 2, 3}, {4, 5, 6}, {7, 8, 9}};
  a.splatRotations = {glm::quat(1, 0, 0, 0), glm::quat(0, 1, 0, 0), glm::quat(0, 0, 1, 0)};
  a.name = "a";
  a.keep({0, 2});
  EXPECT_EQ(a.opacities, (std::vector<float>{0.1f, 0.3f}));
  EXPECT_EQ(a.splatScales[1], glm::vec3(7, 8, 9));
  EXPECT_EQ(a.splatRotations[1], glm::quat(0, 0, 1, 0));
  PointCloud b;
  b.positions = {{5, 5, 5}};
  b.name = "b";
  a.append(b);
  ASSERT_EQ(a.size(), 3u);
  EXPECT_EQ(a.opacities[2], 1.0f) << "a scan without Gaussians: opaque";
  EXPECT_EQ(a.splatScales[2], glm::vec3(0.0f)) << "of unknown shape";
  EXPECT_EQ(a.splatRotations[2], glm::quat(1, 0, 0, 0));
  b.append(a);
  EXPECT_EQ(b.opacities, (std::vector<float>{1.0f, 0.1f, 0.3f, 1.0f}));
  EXPECT_NO_THROW(a.validate());
  a.splatRotations.pop_back();
  EXPECT_THROW(a.validate(), Error);
  a.splatRotations.push_back(glm::quat(1, 0, 0, 0));
  a.opacities.pop_back();
  EXPECT_THROW(a.validate(), Error);
}

}  // namespace
}  // namespace pbpr

namespace pbpr {
namespace {

TEST(SplatReader, AConfTurnsTheGaussiansWithTheirNormals) {
  gen::SceneOptions o;
  o.surfaceGaussians = 500;
  o.transparentGaussians = 0;
  o.floaters = 0;
  const gen::Scene scene = gen::makeScene(o);
  test::readers::write("placed.ply", gen::write3dgsPly(scene));
  // world = R(q)^T p + t, q = (x, y, z, w): a third of a turn about (1, 1, 1).
  const std::string conf =
      test::readers::write("placed.conf", "bmesh placed.ply 1 2 3 0.5 0.5 0.5 0.5\n");
  const PointCloud alone = read(test::readers::write("alone.ply", gen::write3dgsPly(scene))).cloud;
  const PointCloud placed = read(conf).cloud;
  ASSERT_EQ(placed.size(), alone.size());
  ASSERT_TRUE(placed.hasSplats() && placed.hasNormals());
  const glm::mat3 turn = glm::transpose(glm::mat3_cast(glm::quat(0.5f, 0.5f, 0.5f, 0.5f)));
  double worstTurned = 0.0, worstAxis = 0.0;
  for (std::size_t i = 0; i < placed.size(); ++i) {
    worstTurned =
        std::max(worstTurned, axisAngleDegrees(placed.normals[i], turn * alone.normals[i]));
    // The placed Gaussian's own shortest axis is still its normal.
    const glm::vec3& s = placed.splatScales[i];
    const int k = s.x < s.y ? (s.x < s.z ? 0 : 2) : (s.y < s.z ? 1 : 2);
    const glm::vec3 axis = glm::mat3_cast(placed.splatRotations[i])[k];
    worstAxis = std::max(worstAxis, axisAngleDegrees(placed.normals[i], axis));
  }
  EXPECT_LT(worstTurned, 1e-3);
  EXPECT_LT(worstAxis, 1e-3);
}

}  // namespace
}  // namespace pbpr
