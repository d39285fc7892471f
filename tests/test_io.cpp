// Loading scans: readers, .conf alignment, merging, origin precision,
// sampling interval and denoising; real data when PBPR_DATA_DIR is there.
#include <gtest/gtest.h>
#include <pbpr/builtin.h>
#include <pbpr/denoise.h>
#include <pbpr/error.h>
#include <pbpr/io.h>
#include <pbpr/world_points.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "image_compare.h"

using namespace pbpr;
namespace fs = std::filesystem;

namespace {

fs::path dir() {
  return pbpr::test::scratchDir("io");
}

std::string write(const std::string& name, const std::string& bytes) {
  return pbpr::test::writeScratchFile("io", name, bytes);
}

std::string asciiPly(const std::vector<glm::dvec3>& pts) {
  std::ostringstream s;
  s.precision(17);
  s << "ply\nformat ascii 1.0\nelement vertex " << pts.size()
    << "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  for (const auto& p : pts) s << p.x << " " << p.y << " " << p.z << "\n";
  return s.str();
}

std::string data(const std::string& rel) {
  const std::string d = test::dataDir();
  return d.empty() ? std::string() : (fs::path(d) / rel).string();
}

#define REQUIRE_DATA(path)                          \
  if (test::dataDir().empty() || !fs::exists(path)) \
  GTEST_SKIP() << "real data not found (PBPR_DATA_DIR=" PBPR_TEST_DATA_DIR "): " << (path)

// A square grid of points on z = 0, spacing h, with optional noise in z.
std::vector<glm::dvec3> plane(int n, double h, double noise = 0.0, std::uint32_t seed = 1) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, noise > 0 ? noise : 1.0);
  std::vector<glm::dvec3> pts;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) pts.emplace_back(i * h, j * h, noise > 0 ? g(rng) : 0.0);
  }
  return pts;
}

}  // namespace

TEST(TextReader, XyzRgbAndIntensityColumns) {
  const PointCloud a = loadInput(write("a.xyz", "# x y z\n0 0 0\n1,0,0\n0\t1\t0\n"));
  EXPECT_EQ(a.size(), 3u);
  EXPECT_FALSE(a.hasColor());
  const PointCloud b = loadInput(write("b.txt", "0 0 0 255 0 10\n1 0 0 0 128 0\n"));
  ASSERT_TRUE(b.hasColor());
  EXPECT_EQ(b.colors[0], glm::u8vec3(255, 0, 10));
  const PointCloud c = loadInput(write("c.pts", "0 0 0 1.0 0.5 0\n1 0 0 0 0 0.25\n"));
  ASSERT_TRUE(c.hasColor());
  EXPECT_EQ(c.colors[0], glm::u8vec3(255, 128, 0));  // 0-1 floats scale to 0-255
  const PointCloud d = loadInput(write("d.xyz", "0 0 0 7.5\n1 0 0 2\n"));
  ASSERT_TRUE(d.hasIntensity());
  EXPECT_FLOAT_EQ(d.intensities[0], 7.5f);
}

TEST(TextReader, ErrorsNameFileAndLine) {
  const std::string p = write("bad.xyz", "0 0 0\n0 0 0\n1 2 x\n");
  try {
    loadInput(p);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.xyz:3"), std::string::npos) << e.what();
  }
}

TEST(Loader, NanPointsAreDroppedAndCounted) {
  LoadReport report;
  const PointCloud c =
      loadInputs({write("somenan.xyz", "0 0 0\nnan 0 0\n1 0 0\n0 1 0\ninf 1 1\n")}, {}, &report);
  EXPECT_EQ(c.size(), 3u);
  ASSERT_EQ(report.inputs.size(), 1u);
  EXPECT_EQ(report.inputs[0].droppedNonFinite, 2u);
}

TEST(Loader, LargeCoordinatesKeepTheirPrecision) {
  // UTM-like coordinates: a float could not hold 1 mm at 4,000,000.
  std::ostringstream s;
  s.precision(17);
  for (int i = 0; i < 10; ++i)
    s << 500000.0 + 0.001 * i << " " << 4000000.0 + 0.002 * i << " " << 100.0 << "\n";
  const PointCloud c = loadInput(write("utm.xyz", s.str()));
  ASSERT_EQ(c.size(), 10u);
  EXPECT_GT(glm::length(c.origin), 1e6);
  for (int i = 0; i < 10; ++i) {
    const glm::dvec3 w = c.world(static_cast<std::size_t>(i));
    EXPECT_NEAR(w.x, 500000.0 + 0.001 * i, 1e-6);
    EXPECT_NEAR(w.y, 4000000.0 + 0.002 * i, 1e-6);
  }
  // Small coordinates stay in their own frame.
  EXPECT_EQ(loadInput(write("small.xyz", "0 0 0\n1 0 0\n")).origin, glm::dvec3(0.0));
}

// The readers and the Python module's arrays make clouds through
// cloudFromWorld: a file's points and the same points in memory get the
// same origin and positions, and an overflow names the point.
TEST(Loader, AFilesPointsAndTheSamePointsInMemoryGetTheSameCloud) {
  std::vector<glm::dvec3> world;
  std::ostringstream s;
  s.precision(17);
  for (int i = 0; i < 10; ++i) {
    world.emplace_back(500000.0 + 0.001 * i, 4000000.0 + 0.002 * i, 100.0 - 0.5 * i);
    s << world.back().x << " " << world.back().y << " " << world.back().z << "\n";
  }
  const PointCloud file = loadInput(write("same.xyz", s.str()));
  const PointCloud memory = cloudFromWorld(world, "memory");
  EXPECT_EQ(memory.origin, chooseOrigin(glm::dvec3(500000.0, 4000000.0, 95.5),
                                        glm::dvec3(500000.009, 4000000.018, 100.0)));
  EXPECT_EQ(file.origin, memory.origin);
  EXPECT_EQ(file.positions, memory.positions);
  EXPECT_EQ(memory.name, "memory");
  try {
    cloudFromWorld({{0.0, 0.0, 0.0}, {0.0, 1e300, 0.0}, {1.0, 0.0, 0.0}}, "far");
    FAIL() << "a position beyond a float was taken";
  } catch (const PositionOverflowError& e) {
    EXPECT_EQ(e.index, 1u);
    EXPECT_EQ(e.local, glm::dvec3(0.0, 1e300, 0.0));
    EXPECT_NE(std::string(e.what()).find("far: point 1 lies at (0, 1e+300, 0) from the cloud's "
                                         "origin, which overflows 32-bit positions"),
              std::string::npos)
        << e.what();
  }
}

TEST(Loader, SeveralInputsAreMergedEachFileAScan) {
  const std::string a = write("m1.ply", asciiPly({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}));
  const std::string b = write("m2.xyz", "5 5 5 10 20 30\n6 5 5 10 20 30\n");
  const PointCloud c = loadInputs({a, b});
  EXPECT_EQ(c.size(), 5u);
  ASSERT_EQ(c.scanCount(), 2u);
  EXPECT_EQ(c.scans[0].points, 3u);
  EXPECT_EQ(c.scans[1].points, 2u);
  ASSERT_EQ(c.scanIds.size(), 5u);
  EXPECT_EQ(c.scanIds[0], 0);
  EXPECT_EQ(c.scanIds[4], 1);
  ASSERT_TRUE(c.hasColor());  // the coloured file's colours survive the merge
  EXPECT_EQ(c.colors[4], glm::u8vec3(10, 20, 30));
  EXPECT_NO_THROW(c.validate());
}

TEST(Loader, PcdAsciiWithPackedRgb) {
  std::uint32_t packed = (200u << 16) | (100u << 8) | 50u;
  float f;
  std::memcpy(&f, &packed, 4);
  std::ostringstream s;
  s.precision(9);
  s << "VERSION 0.7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\nWIDTH 2\nHEIGHT "
       "1\n"
       "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n0 0 0 "
    << f << "\n1 2 3 " << f << "\n";
  const PointCloud c = loadInput(write("rgb.pcd", s.str()));
  ASSERT_EQ(c.size(), 2u);
  ASSERT_TRUE(c.hasColor());
  EXPECT_EQ(c.colors[1], glm::u8vec3(200, 100, 50));
  EXPECT_FLOAT_EQ(c.positions[1].z, 3.0f);
}

TEST(Loader, PcdBinary) {
  std::string body;
  for (float v : {0.f, 0.f, 0.f, 1.f, 2.f, 3.f}) body.append(reinterpret_cast<const char*>(&v), 4);
  const PointCloud c = loadInput(
      write("bin.pcd",
            "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\n"
            "POINTS 2\nDATA binary\n" +
                body));
  ASSERT_EQ(c.size(), 2u);
  EXPECT_FLOAT_EQ(c.positions[1].y, 2.0f);
}

TEST(Loader, ObjVertices) {
  const PointCloud c = loadInput(write("tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"));
  EXPECT_EQ(c.size(), 3u);
}

TEST(Conf, TransformIsRTransposePPlusT) {
  write("conf_scan.ply", asciiPly({{1, 0, 0}, {0, 2, 0}, {0, 0, 3}}));
  // q = 90 degrees about z: (0, 0, sin 45, cos 45). R^T rotates by -90 degrees.
  const double s = std::sqrt(0.5);
  std::ostringstream conf;
  conf.precision(17);
  conf << "camera 0 0 0 0 0 0 1\n"
       << "mesh never_distributed.ply 0 0 0 0 0 0 1\n"
       << "bmesh conf_scan.ply 10 20 30 0 0 " << s << " " << s << "\n";
  LoadReport report;
  const PointCloud c = loadInputs({write("t.conf", conf.str())}, {}, &report);
  ASSERT_EQ(c.size(), 3u);
  // R(90 about z) maps x -> y; R^T maps (1,0,0) -> (0,-1,0) and (0,2,0) -> (2,0,0).
  EXPECT_NEAR(c.world(0).x, 10.0, 1e-6);
  EXPECT_NEAR(c.world(0).y, 19.0, 1e-6);
  EXPECT_NEAR(c.world(1).x, 12.0, 1e-6);
  EXPECT_NEAR(c.world(1).y, 20.0, 1e-6);
  EXPECT_NEAR(c.world(2).z, 33.0, 1e-6);
  ASSERT_EQ(report.warnings.size(), 1u);  // the 'mesh' line
  EXPECT_NE(report.warnings[0].find("t.conf:2"), std::string::npos) << report.warnings[0];
}

TEST(SamplingInterval, GridSpacingIsFound) {
  std::ostringstream s;
  for (const auto& p : plane(60, 0.01)) s << p.x << " " << p.y << " " << p.z << "\n";
  const PointCloud c = loadInputs({write("grid.xyz", s.str())});
  EXPECT_NEAR(c.samplingInterval, 0.01, 1e-6);
  EXPECT_NEAR(c.scans.at(0).samplingInterval, 0.01, 1e-6);
}

namespace {
// A noisy plane (z noise sd 0.2 h) with far outliers, coloured by index.
PointCloud noisyPlaneWithOutliers(std::size_t& outliers) {
  std::ostringstream s;
  s.precision(9);
  const double h = 0.01;
  for (const auto& p : plane(80, h, 0.2 * h))
    s << p.x << " " << p.y << " " << p.z << " 100 150 200\n";
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 0.8);
  outliers = 40;
  for (std::size_t i = 0; i < outliers; ++i)
    s << u(rng) << " " << u(rng) << " " << 0.1 + u(rng) << " 255 0 0\n";
  return loadInputs({write("noisy.xyz", s.str())});
}
double rmsZ(const PointCloud& c) {
  double sum = 0;
  for (const auto& p : c.positions) sum += double(p.z) * p.z;
  return std::sqrt(sum / double(c.size()));
}
}  // namespace

TEST(Denoise, OutlierFiltersRemoveTheOutliersAndKeepAttributes) {
  std::size_t outliers = 0;
  for (const char* step : {"sor", "ror"}) {
    PointCloud c = noisyPlaneWithOutliers(outliers);
    const std::size_t before = c.size();
    const auto reports = denoise(c, DenoiseOptions::parse(step));
    ASSERT_EQ(reports.size(), 1u);
    EXPECT_EQ(reports[0].step, step);
    EXPECT_EQ(reports[0].pointsBefore, before);
    EXPECT_EQ(reports[0].pointsAfter, c.size());
    // All the outliers (the red points, far above the plane) are gone, and
    // few plane points with them.
    for (std::size_t i = 0; i < c.size(); ++i) {
      ASSERT_LT(c.positions[i].z, 0.05f) << step;
      ASSERT_EQ(c.colors[i], glm::u8vec3(100, 150, 200)) << step << ": colours follow their points";
    }
    EXPECT_GE(c.size(), before - outliers - before / 50) << step;
  }
}

TEST(Denoise, VoxelGridThinsAndMlsSmooths) {
  std::size_t outliers = 0;
  PointCloud v = noisyPlaneWithOutliers(outliers);
  DenoiseOptions o = DenoiseOptions::parse("voxel");
  o.voxelSize = 2.0;  // two sampling intervals: about a quarter of the points remain
  const std::size_t before = v.size();
  const double intervalBefore = v.samplingInterval;
  const auto vr = denoise(v, o);
  ASSERT_EQ(vr.size(), 1u);
  // 2 x 2 cells in the plane; the plane's noise straddles the z = 0 cell
  // boundary, so some columns split in two: well under half remain.
  EXPECT_LT(v.size(), before / 2);
  EXPECT_GT(vr[0].moved, 0u);
  EXPECT_NE(v.samplingInterval, intervalBefore) << "recomputed after thinning";

  PointCloud m = noisyPlaneWithOutliers(outliers);
  m.keep([&] {
    std::vector<std::size_t> planeOnly;
    for (std::size_t i = 0; i < m.size(); ++i)
      if (m.positions[i].z < 0.05f) planeOnly.push_back(i);
    return planeOnly;
  }());
  const double noisy = rmsZ(m);
  const auto mr = denoise(m, DenoiseOptions::parse("mls"));
  ASSERT_EQ(mr.size(), 1u);
  EXPECT_GT(mr[0].moved, m.size() / 2);
  EXPECT_LT(rmsZ(m), 0.6 * noisy) << "MLS should pull noisy points toward the plane";
}

TEST(Denoise, OptionsParseAndValidate) {
  EXPECT_FALSE(DenoiseOptions::parse("none").any());
  EXPECT_EQ(DenoiseOptions::parse("light").describe(), "sor");
  EXPECT_EQ(DenoiseOptions::parse("strong").describe(), "sor,ror,mls");
  EXPECT_EQ(DenoiseOptions::parse("voxel,sor").describe(), "sor,voxel");
  EXPECT_THROW(DenoiseOptions::parse("blur"), UsageError);
  DenoiseOptions o;
  o.rorRadius = -1;
  EXPECT_THROW(o.validate(), UsageError);
}

// --- real data -------------------------------------------------------------

TEST(RealData, BunnyConfLoadsTenAlignedScans) {
  const std::string conf = data("bunny_scans/bun.conf");
  REQUIRE_DATA(conf);
  LoadReport report;
  const PointCloud c = loadInputs({conf}, {}, &report);
  EXPECT_EQ(c.size(), 362272u);
  ASSERT_EQ(c.scanCount(), 10u);
  for (const ScanInfo& s : c.scans) {
    EXPECT_EQ(s.gridWidth, 512) << s.source;
    EXPECT_GT(s.samplingInterval, 0.0004) << s.source;  // data/README: 0.51-0.56 mm
    EXPECT_LT(s.samplingInterval, 0.0006) << s.source;
  }
  EXPECT_GT(c.samplingInterval, 0.0005);
  EXPECT_LT(c.samplingInterval, 0.00058);
  EXPECT_TRUE(c.hasGrid());
  std::cout << "bun.conf: " << c.size() << " points, " << c.scanCount() << " scans, load "
            << report.totalMilliseconds << " ms (sampling interval " << report.samplingMilliseconds
            << " ms), sampling interval " << c.samplingInterval << "\n";
}

TEST(RealData, BunnyScansAreAligned) {
  const std::string conf = data("bunny_scans/bun.conf");
  REQUIRE_DATA(conf);
  PointCloud c = loadInputs({conf});
  // bun045 is scan 1 in bun.conf. For each of its points: is a point of
  // another scan within 0.001 (two sampling intervals)? A grid of 0.001
  // cells over the other scans answers it without a kd-tree.
  std::size_t idx045 = 99;
  for (std::size_t s = 0; s < c.scans.size(); ++s)
    if (c.scans[s].source.find("bun045") != std::string::npos) idx045 = s;
  ASSERT_NE(idx045, 99u);
  const double r = 0.001;
  std::unordered_map<long long, std::vector<glm::vec3>> cells;
  auto key = [&](int x, int y, int z) {
    return (long long)(x + 1000) * 4000000LL + (long long)(y + 1000) * 2000LL + (z + 1000);
  };
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (c.scanIds[i] == idx045) continue;
    const glm::vec3 p = c.positions[i];
    cells[key(int(std::floor(p.x / r)), int(std::floor(p.y / r)), int(std::floor(p.z / r)))]
        .push_back(p);
  }
  std::size_t total = 0, close = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (c.scanIds[i] != idx045) continue;
    ++total;
    const glm::vec3 p = c.positions[i];
    const int cx = int(std::floor(p.x / r)), cy = int(std::floor(p.y / r)),
              cz = int(std::floor(p.z / r));
    bool found = false;
    for (int dx = -1; dx <= 1 && !found; ++dx)
      for (int dy = -1; dy <= 1 && !found; ++dy)
        for (int dz = -1; dz <= 1 && !found; ++dz) {
          auto it = cells.find(key(cx + dx, cy + dy, cz + dz));
          if (it == cells.end()) continue;
          for (const glm::vec3& q : it->second)
            if (glm::length(q - p) < r) {
              found = true;
              break;
            }
        }
    close += found ? 1 : 0;
  }
  const double fraction = double(close) / double(total);
  std::cout << "bun045: " << fraction * 100.0 << "% of " << total
            << " points within 0.001 of another scan\n";
  EXPECT_GE(fraction, 0.85);
}

TEST(RealData, PclCloudsColourAndOrganizedNaNs) {
  const std::string milk = data("pcl/milk_color.pcd");
  REQUIRE_DATA(milk);
  const PointCloud m = loadInput(milk);
  EXPECT_EQ(m.size(), 13704u);
  EXPECT_TRUE(m.hasColor());
  bool varied = false;
  for (const auto& col : m.colors) varied = varied || col != m.colors[0];
  EXPECT_TRUE(varied) << "colours should vary";

  const PointCloud t = loadInput(data("pcl/table_scene_mug_stereo_textured.pcd"));
  EXPECT_EQ(t.size(), 209280u);
  EXPECT_TRUE(t.hasColor());
  EXPECT_EQ(t.scans.at(0).gridWidth, 640);
  EXPECT_EQ(t.scans.at(0).gridHeight, 480);

  const PointCloud turtle = loadInput(data("pcl/cturtle.pcd"));
  EXPECT_EQ(turtle.size(), 167198u);
  EXPECT_TRUE(turtle.hasIntensity());
  EXPECT_EQ(loadInput(data("pcl/bunny.pcd")).size(), 397u);
}

TEST(RealData, MeshVerticesOfTheReconstruction) {
  const std::string mesh = data("bunny_mesh/bun_zipper.ply");
  REQUIRE_DATA(mesh);
  EXPECT_EQ(loadInput(mesh).size(), 35947u);
}

TEST(RealData, DenoisingRemovesTheBunnysScannerOutliers) {
  const std::string conf = data("bunny_scans/bun.conf");
  REQUIRE_DATA(conf);
  // data/README: points with x < -0.095 lie outside the reconstruction's box.
  LoadOptions o;
  o.denoise = DenoiseOptions::parse("ror");
  LoadReport report;
  const PointCloud c = loadInputs({conf}, o, &report);
  ASSERT_EQ(report.denoise.size(), 1u);
  std::size_t outside = 0;
  for (std::size_t i = 0; i < c.size(); ++i) outside += c.world(i).x < -0.0953 ? 1 : 0;
  EXPECT_EQ(outside, 0u);
  EXPECT_GT(c.size(), 362272u * 99 / 100) << "and keeps the surface";
}

// ------------------------------------------------------------ PLY writer --

namespace {

std::string fileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace

TEST(PlyWriter, RoundTripThroughTheLoaderGivesTheSamePoints) {
  DenseSurfaceOptions o;
  o.points = 3000;
  PointCloud cloud = makeDenseSurface(o);
  for (std::size_t i = 0; i < cloud.size(); ++i)
    cloud.intensities.push_back(static_cast<float>(i % 97) / 97.0f);
  const std::string path = (dir() / "roundtrip.ply").string();
  writePointCloudPly(path, cloud);

  const std::string bytes = fileBytes(path);
  EXPECT_EQ(bytes.rfind("ply\nformat binary_little_endian 1.0\n", 0), 0u);
  EXPECT_NE(bytes.find("property float x\n"), std::string::npos);
  EXPECT_NE(bytes.find("property uchar red\n"), std::string::npos);
  EXPECT_NE(bytes.find("property float intensity\n"), std::string::npos);
  const std::size_t header = bytes.find("end_header\n") + 11;
  EXPECT_EQ(bytes.size() - header, cloud.size() * (12 + 3 + 4)) << "fixed-size records";

  const PointCloud back = loadInput(path);
  ASSERT_EQ(back.size(), cloud.size());
  EXPECT_EQ(back.origin, glm::dvec3(0.0));
  ASSERT_TRUE(back.hasColor());
  ASSERT_TRUE(back.hasIntensity());
  std::size_t different = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    // Floats written and read as floats: bit for bit.
    different += back.positions[i] != cloud.positions[i] || back.colors[i] != cloud.colors[i] ||
                 back.intensities[i] != cloud.intensities[i];
  }
  EXPECT_EQ(different, 0u);
}

TEST(PlyWriter, WithoutColourOrIntensityOnlyCoordinatesAreWritten) {
  PointCloud cloud;
  cloud.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0.5f}};
  const std::string path = (dir() / "plain.ply").string();
  writePointCloudPly(path, cloud);
  const std::string bytes = fileBytes(path);
  EXPECT_EQ(bytes.find("red"), std::string::npos);
  EXPECT_EQ(bytes.find("intensity"), std::string::npos);
  const PointCloud back = loadInput(path);
  ASSERT_EQ(back.size(), 3u);
  EXPECT_FALSE(back.hasColor());
  EXPECT_EQ(back.positions[2], glm::vec3(0, 1, 0.5f));
}

TEST(PlyWriter, GeoReferencedCloudsAreWrittenInDoubleWorldCoordinates) {
  PointCloud cloud;
  cloud.origin = glm::dvec3(500000.0, 4000000.0, 100.0);
  for (int i = 0; i < 10; ++i)
    cloud.positions.emplace_back(0.001f * static_cast<float>(i), 0.002f * static_cast<float>(i),
                                 0.0f);
  const std::string path = (dir() / "utm.ply").string();
  writePointCloudPly(path, cloud);
  EXPECT_NE(fileBytes(path).find("property double x\n"), std::string::npos);
  const PointCloud back = loadInput(path);
  ASSERT_EQ(back.size(), cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const glm::dvec3 a = cloud.world(i), b = back.world(i);
    EXPECT_NEAR(a.x, b.x, 1e-6);
    EXPECT_NEAR(a.y, b.y, 1e-6);
    EXPECT_NEAR(a.z, b.z, 1e-6);
  }
}

TEST(PlyWriter, ReplacesTheFileWholeAndLeavesNoTemporary) {
  const fs::path folder = dir() / "replace";
  fs::create_directories(folder);
  const std::string path = (folder / "cloud.ply").string();
  PointCloud first;
  first.positions = {{0, 0, 0}, {1, 1, 1}};
  writePointCloudPly(path, first);
  PointCloud second;
  second.positions = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}};
  writePointCloudPly(path, second);
  EXPECT_EQ(loadInput(path).size(), 3u);
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(folder)) names.push_back(e.path().filename());
  EXPECT_EQ(names, std::vector<std::string>{"cloud.ply"});
}

TEST(PlyWriter, ErrorsNameTheFile) {
  PointCloud cloud;
  cloud.positions = {{0, 0, 0}, {1, 0, 0}};
  for (const std::string& bad : {std::string("/no/such/folder/x.ply"), dir().string()}) {
    try {
      writePointCloudPly(bad, cloud);
      ADD_FAILURE() << bad << " was written";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
}
