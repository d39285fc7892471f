// Gaussian splat scenes through the programs: what `pbpr-batch info` says of
// one (text and --json), of a PLY whose normals are all zero, and `convert`
// of splats to PLY (a 3DGS PLY again: the Gaussians read back as they were)
// and to LAZ (points and colours).
#include <gtest/gtest.h>
#include <pbpr/io.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "image_compare.h"
#include "run_process.h"
#include "splat_scene.h"

using namespace pbpr;

namespace {

std::string write(const std::string& name, const std::string& bytes) {
  return test::writeScratchFile("splat_cli", name, bytes);
}

std::string scratch(const std::string& name) {
  return (std::filesystem::path(test::scratchDir("splat_cli")) / name).string();
}

test::ProcessResult batch(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {PBPR_BATCH_EXE};
  argv.insert(argv.end(), args.begin(), args.end());
  return test::runProcess(argv, {}, 60.0);
}

splatgen::Scene scene() {
  splatgen::SceneOptions o;
  o.surfaceGaussians = 2000;
  o.transparentGaussians = 100;
  o.floaters = 8;
  return splatgen::makeScene(o);
}

PointCloud load(const std::string& path) {
  LoadOptions o;
  o.computeSamplingInterval = false;
  return loadInputs({path}, o);
}

}  // namespace

TEST(SplatCli, InfoDescribesTheScene) {
  const splatgen::Scene s = scene();
  const std::string path = write("scene.ply", splatgen::write3dgsPly(s));
  const test::ProcessResult text = batch({"info", path});
  ASSERT_EQ(text.exitCode, 0) << text.err;
  EXPECT_NE(text.out.find("colour: yes, intensity: no, normals: yes"), std::string::npos)
      << text.out;
  EXPECT_NE(text.out.find("Gaussian splats: 2108, opacity "), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("3DGS PLY " + path + ": spherical harmonics of degree 3 (45 f_rest_*"),
            std::string::npos)
      << text.out;

  const test::ProcessResult r = batch({"info", "--json", path});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["has_splats"], true);
  EXPECT_EQ(j["splats"]["count"], 2108);
  float lo = 1.0f, hi = 0.0f, smallest = 1e30f, largest = 0.0f;
  for (const splatgen::Gaussian& g : s.gaussians) {
    lo = std::min(lo, g.opacity());
    hi = std::max(hi, g.opacity());
    const glm::vec3 sc = g.scale();
    smallest = std::min({smallest, sc.x, sc.y, sc.z});
    largest = std::max({largest, sc.x, sc.y, sc.z});
  }
  EXPECT_NEAR(j["splats"]["opacity"]["min"].get<double>(), lo, 1e-6);
  EXPECT_NEAR(j["splats"]["opacity"]["max"].get<double>(), hi, 1e-6);
  EXPECT_NEAR(j["splats"]["scale"]["min"].get<double>(), smallest, 1e-6 * smallest);
  EXPECT_NEAR(j["splats"]["scale"]["max"].get<double>(), largest, 1e-6 * largest);
  EXPECT_EQ(j["inputs"][0]["splat"]["format"], "3DGS PLY");
  EXPECT_EQ(j["inputs"][0]["splat"]["sh_degree"], 3);
  EXPECT_EQ(j["inputs"][0]["splat"]["sh_rest"], 45);
}

TEST(SplatCli, InfoSaysAPlyOfZeroNormalsHasNone) {
  std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nproperty float nx\nproperty float ny\nproperty float nz\nend_header\n";
  ply += "0 0 0 0 0 0\n1 0 0 0 0 0\n0 1 0 0 0 0\n";
  const std::string path = write("zero_normals.ply", ply);
  const test::ProcessResult text = batch({"info", path});
  ASSERT_EQ(text.exitCode, 0) << text.err;
  EXPECT_NE(text.out.find("normals: no"), std::string::npos) << text.out;
  EXPECT_EQ(text.out.find("Gaussian"), std::string::npos) << text.out;
  const test::ProcessResult r = batch({"info", "--json", path});
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["has_normals"], false);
  EXPECT_FALSE(j.contains("has_splats")) << "a cloud without Gaussians is described as before";
}

TEST(SplatCli, ConvertToPlyKeepsTheGaussiansAndToLazThePoints) {
  const std::string splat = write("scene.splat", splatgen::writeSplat(scene()));
  const std::string ply = scratch("converted.ply");
  const std::string laz = scratch("converted.laz");
  for (const std::string& out : {ply, laz}) {
    const test::ProcessResult r = batch({"convert", splat, "-o", out});
    ASSERT_EQ(r.exitCode, 0) << r.err;
  }
  const PointCloud a = load(splat);
  const PointCloud b = load(ply);
  ASSERT_EQ(b.size(), a.size());
  EXPECT_EQ(b.positions, a.positions);
  EXPECT_EQ(b.colors, a.colors);
  ASSERT_TRUE(b.hasOpacity() && b.hasSplats() && b.hasNormals());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_NEAR(b.opacities[i], a.opacities[i], 1e-6f) << i;
    for (int k = 0; k < 3; ++k) {
      ASSERT_NEAR(b.splatScales[i][k], a.splatScales[i][k], 1e-6f * a.splatScales[i][k]) << i;
      ASSERT_NEAR(b.normals[i][k], a.normals[i][k], 1e-5f) << i;
    }
    // Renormalised on reading: the last bit may differ.
    for (int k = 0; k < 4; ++k) ASSERT_NEAR(b.splatRotations[i][k], a.splatRotations[i][k], 1e-6f);
  }
  const PointCloud c = load(laz);
  ASSERT_EQ(c.size(), a.size());
  EXPECT_EQ(c.colors, a.colors);
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
    worst = std::max(worst, glm::length(c.world(i) - a.world(i)));
  EXPECT_LT(worst, 1e-3) << "LAS coordinates are quantised";
}
