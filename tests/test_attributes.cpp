// Per-point attributes without a GL context: the file's normals kept through
// keep(), append(), validate(), the level of detail's reordering, a .conf's
// rotation and the PLY writer.
#include <gtest/gtest.h>
#include <pbpr/error.h>
#include <pbpr/io.h>
#include <pbpr/renderer.h>

#include <cmath>
#include <glm/gtc/constants.hpp>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "image_compare.h"

using namespace pbpr;

namespace {

// A small grid on z = 0 whose normal of point i encodes i: (1, i, 0) normalised.
PointCloud gridWithNormals(int n, const std::string& name) {
  PointCloud c;
  c.name = name;
  for (int i = 0; i < n; ++i) {
    c.positions.emplace_back(static_cast<float>(i % 50) * 0.01f, static_cast<float>(i / 50) * 0.01f,
                             0.0f);
    c.normals.push_back(glm::normalize(glm::vec3(1.0f, static_cast<float>(i), 0.0f)));
  }
  c.scans.push_back({name, c.size(), 0, 0, 0.0});
  return c;
}

}  // namespace

TEST(PointCloudNormals, KeptByKeepAppendAndValidate) {
  PointCloud a = gridWithNormals(10, "a");
  a.keep({1, 4, 9});
  ASSERT_EQ(a.normals.size(), 3u);
  EXPECT_EQ(a.normals[1], glm::normalize(glm::vec3(1.0f, 4.0f, 0.0f)));

  // Merged with a cloud without normals: (0, 0, 0) there, which adds
  // nothing to pass one's average.
  PointCloud plain;
  plain.name = "plain";
  plain.positions = {glm::vec3(1.0f), glm::vec3(2.0f)};
  PointCloud merged = plain;
  merged.append(a);
  ASSERT_EQ(merged.normals.size(), 5u);
  EXPECT_EQ(merged.normals[0], glm::vec3(0.0f));
  EXPECT_EQ(merged.normals[3], a.normals[1]);

  merged.normals.pop_back();
  EXPECT_THROW(merged.validate(), Error);
}

TEST(PointCloudNormals, StayWithTheirPointsThroughTheLevelOfDetail) {
  PointCloud c = gridWithNormals(5000, "grid");
  std::map<std::tuple<float, float>, glm::vec3> byPosition;
  for (std::size_t i = 0; i < c.size(); ++i)
    byPosition[{c.positions[i].x, c.positions[i].y}] = c.normals[i];
  const PreparedCloud prepared(std::move(c));
  const PointCloud& reordered = prepared.cloud();
  ASSERT_EQ(reordered.normals.size(), reordered.size());
  std::size_t moved = 0;
  for (std::size_t i = 0; i < reordered.size(); ++i) {
    const glm::vec3& p = reordered.positions[i];
    ASSERT_EQ(reordered.normals[i], (byPosition[{p.x, p.y}])) << "point " << i;
    moved += glm::normalize(glm::vec3(1.0f, static_cast<float>(i), 0.0f)) != reordered.normals[i];
  }
  EXPECT_GT(moved, reordered.size() / 2) << "the level of detail reorders the points";
}

TEST(PointCloudNormals, WrittenToPlyReadBackAndTurnedByAConf) {
  const std::string dir = test::scratchDir("attribute_normals");
  PointCloud c = gridWithNormals(200, "grid");
  writePointCloudPly(dir + "/grid.ply", c);
  const PointCloud back = loadInput(dir + "/grid.ply");
  ASSERT_TRUE(back.hasNormals());
  EXPECT_EQ(back.normals, c.normals);

  // A .conf's rotation turns the normals with the points: 90 degrees about
  // z (q = (0, 0, sin 45, cos 45)), world = R^T p + t, so (1, 0, 0) -> (0, -1, 0).
  const std::string conf = test::writeScratchFile(
      "attribute_normals", "turned.conf", "bmesh grid.ply 5 0 0 0 0 0.70710678 0.70710678\n");
  const PointCloud turned = loadInput(conf);
  ASSERT_TRUE(turned.hasNormals());
  EXPECT_NEAR(turned.normals[0].x, 0.0f, 1e-6f);
  EXPECT_NEAR(turned.normals[0].y, -1.0f, 1e-6f);
  const glm::vec3 n1 = turned.normals[1], want = glm::normalize(glm::vec3(1.0f, -1.0f, 0.0f));
  EXPECT_NEAR(glm::length(n1 - want), 0.0f, 1e-6f) << n1.x << " " << n1.y;
}
