// The fast binary PCD reader against PCL's path, on files generated here
// and on PCL's own plain-binary test clouds when PBPR_DATA_DIR is there;
// its errors. Also the loaders' progress reports and the refusal of a cloud
// too big for the machine's memory.
#include <gtest/gtest.h>
#include <pbpr/error.h>
#include <pbpr/io.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include "fast_readers_common.h"
#include "image_compare.h"
#include "sparse_cloud.h"

using namespace pbpr;
using namespace pbpr::test::readers;
namespace fs = std::filesystem;

// --- binary PCD ----------------------------------------------------------------

namespace {

struct PcdField {
  std::string name;
  char type;
  int size;
};

std::string pcd(const std::vector<PcdField>& fields, int width, int height,
                const std::vector<std::vector<double>>& rows) {
  std::ostringstream h;
  h << "# .PCD v0.7\nVERSION 0.7\nFIELDS";
  for (const auto& f : fields) h << " " << f.name;
  h << "\nSIZE";
  for (const auto& f : fields) h << " " << f.size;
  h << "\nTYPE";
  for (const auto& f : fields) h << " " << f.type;
  h << "\nCOUNT";
  for (std::size_t k = 0; k < fields.size(); ++k) h << " 1";
  h << "\nWIDTH " << width << "\nHEIGHT " << height << "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS "
    << width * height << "\nDATA binary\n";
  std::string out = h.str();
  for (const auto& row : rows) {
    for (std::size_t k = 0; k < fields.size(); ++k) {
      const PcdField& f = fields[k];
      if (f.name == "rgb" || f.name == "rgba") {
        const auto packed = static_cast<std::uint32_t>(row[k]);
        if (f.type == 'F') {
          float bits;
          std::memcpy(&bits, &packed, 4);
          appendValue(out, bits, false);
        } else {
          appendValue(out, packed, false);
        }
      } else if (f.type == 'F') {
        if (f.size == 4) appendValue(out, static_cast<float>(row[k]), false);
        if (f.size == 8) appendValue(out, row[k], false);
      } else if (f.size == 1) {
        appendValue(out, static_cast<std::uint8_t>(row[k]), false);
      } else if (f.size == 2) {
        appendValue(out, static_cast<std::uint16_t>(row[k]), false);
      } else {
        appendValue(out, static_cast<std::uint32_t>(row[k]), false);
      }
    }
  }
  return out;
}

std::vector<std::vector<double>> pcdRows(const std::vector<PcdField>& fields, std::size_t n,
                                         std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> coord(-3.0, 3.0);
  std::vector<std::vector<double>> rows(n);
  for (auto& row : rows) {
    for (const auto& f : fields) {
      if (f.name == "rgb" || f.name == "rgba") {
        row.push_back(double(rng() & 0xffffffffu));
      } else if (f.type == 'F') {
        row.push_back(coord(rng));
      } else {
        row.push_back(double(rng() % 200));
      }
    }
  }
  return rows;
}

}  // namespace

TEST(FastPcd, BinaryFilesEqualPcl) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    std::string name;
    std::vector<PcdField> fields;
    int width, height;
  };
  const std::vector<Case> cases = {
      {"xyz", {{"x", 'F', 4}, {"y", 'F', 4}, {"z", 'F', 4}}, 1500, 1},
      {"xyz_rgb_intensity",
       {{"x", 'F', 4}, {"y", 'F', 4}, {"z", 'F', 4}, {"rgb", 'F', 4}, {"intensity", 'F', 4}},
       1500,
       1},
      {"rgba_uint_extra_fields",
       {{"normal_x", 'F', 4},
        {"x", 'F', 4},
        {"label", 'U', 2},
        {"y", 'F', 4},
        {"z", 'F', 4},
        {"rgba", 'U', 4},
        {"intensity", 'U', 1},
        {"curvature", 'F', 8}},
       1500,
       1},
      {"double_xyz", {{"x", 'F', 8}, {"y", 'F', 8}, {"z", 'F', 8}, {"rgb", 'U', 4}}, 1500, 1},
      {"normals",
       {{"x", 'F', 4},
        {"y", 'F', 4},
        {"z", 'F', 4},
        {"normal_x", 'F', 4},
        {"normal_y", 'F', 4},
        {"normal_z", 'F', 8},
        {"curvature", 'F', 4}},
       1500,
       1},
      {"organized",
       {{"x", 'F', 4}, {"y", 'F', 4}, {"z", 'F', 4}, {"rgb", 'F', 4}, {"intensity", 'F', 4}},
       64,
       48},
      {"organized_one_column", {{"x", 'F', 4}, {"y", 'F', 4}, {"z", 'F', 4}}, 1, 300},
  };
  for (std::size_t c = 0; c < cases.size(); ++c) {
    SCOPED_TRACE(cases[c].name);
    auto rows = pcdRows(cases[c].fields, std::size_t(cases[c].width) * cases[c].height,
                        static_cast<std::uint32_t>(c + 10));
    // NaN points: empty cells of an organized cloud, dropped points otherwise.
    std::size_t cx = 0;
    for (std::size_t k = 0; k < cases[c].fields.size(); ++k)
      if (cases[c].fields[k].name == "x") cx = k;
    for (std::size_t i = 3; i < rows.size(); i += 7) rows[i][cx] = nan;
    const std::string path =
        write(cases[c].name + ".pcd", pcd(cases[c].fields, cases[c].width, cases[c].height, rows));
    const Loaded fast = expectFastEqualsPcl(path);
    EXPECT_EQ(fast.report.inputs[0].reader, "fast binary PCD");
    EXPECT_EQ(fast.cloud.hasGrid(), cases[c].height > 1);
    // normal_x alone (rgba_uint_extra_fields) is no normal.
    ASSERT_EQ(fast.cloud.hasNormals(), cases[c].name == "normals");
    if (fast.cloud.hasNormals()) {
      const std::size_t i = 5;              // a finite point: the file's row 5
      EXPECT_EQ(fast.cloud.normals[i - 1],  // row 3 was NaN, dropped
                glm::vec3(float(rows[i][3]), float(rows[i][4]), float(rows[i][5])));
    }
  }
}

TEST(FastPcd, PclsOwnPlainBinaryCloudsEqualPcl) {
  const std::string dir = test::dataDir();
  if (dir.empty() || !fs::is_directory(fs::path(dir) / "pcl"))
    GTEST_SKIP() << "real data not found (PBPR_DATA_DIR=" PBPR_TEST_DATA_DIR ")";
  int binary = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(dir) / "pcl")) {
    if (entry.path().extension() != ".pcd") continue;
    std::ifstream in(entry.path());
    std::string line, data;
    while (data.empty() && std::getline(in, line))
      if (line.rfind("DATA ", 0) == 0) data = line.substr(5);
    if (data != "binary") {
      // ascii and binary_compressed stay with PCL.
      EXPECT_EQ(load(entry.path().string(), true).report.inputs[0].reader, "PCL PCDReader")
          << entry.path();
      continue;
    }
    SCOPED_TRACE(entry.path().string());
    ++binary;
    expectFastEqualsPcl(entry.path().string());
  }
  EXPECT_GE(binary, 1) << "colored_cloud.pcd is DATA binary";
}

// normal_x normal_y normal_z as PCL writes them: colored_cloud.pcd (binary,
// the fast reader) and bun0.pcd (ascii, PCL's path).
TEST(FastPcd, PclsCloudsWithNormalsKeepThem) {
  const std::string dir = test::dataDir();
  if (dir.empty() || !fs::is_directory(fs::path(dir) / "pcl"))
    GTEST_SKIP() << "real data not found (PBPR_DATA_DIR=" PBPR_TEST_DATA_DIR ")";
  for (const char* name : {"colored_cloud.pcd", "bun0.pcd"}) {
    SCOPED_TRACE(name);
    const Loaded l = load((fs::path(dir) / "pcl" / name).string(), true);
    ASSERT_TRUE(l.cloud.hasNormals());
    ASSERT_EQ(l.cloud.normals.size(), l.cloud.size());
    std::size_t unit = 0;
    for (const glm::vec3& n : l.cloud.normals) unit += std::abs(glm::length(n) - 1.0f) < 1e-3f;
    EXPECT_GT(unit, l.cloud.size() * 9 / 10) << "unit normals, as PCL estimates them";
  }
}

TEST(FastPcd, BrokenFilesAreErrorsNamingFileAndSizes) {
  const std::vector<PcdField> xyz = {{"x", 'F', 4}, {"y", 'F', 4}, {"z", 'F', 4}};
  std::string cut = pcd(xyz, 10, 1, pcdRows(xyz, 10, 3));
  cut.resize(cut.size() - 1);
  std::string e = errorOf(write("cut.pcd", cut));
  EXPECT_NE(e.find("cut.pcd"), std::string::npos) << e;
  EXPECT_NE(e.find("truncated: 10 points of 12 bytes need 120 bytes, the file has 119"),
            std::string::npos)
      << e;
  const std::string huge =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 100000000000\n"
      "HEIGHT 1\nPOINTS 100000000000\nDATA binary\n";
  e = errorOf(write("huge.pcd", huge + std::string(1000, '\0')));
  EXPECT_NE(e.find("huge.pcd"), std::string::npos) << e;
  EXPECT_NE(e.find("truncated"), std::string::npos) << e;
}

// --- progress and memory ------------------------------------------------------

TEST(LoadProgress, ReportedPerBlockThenDone) {
  // 3,000,000 points of 12 bytes: two blocks of the reader.
  const std::size_t n = 3000000;
  std::string file =
      plyHeader(Format::LittleEndian, {{"float", "x"}, {"float", "y"}, {"float", "z"}}, n);
  const std::size_t header = file.size();
  file.reserve(header + n * 12);
  for (std::size_t i = 0; i < n; ++i) {
    const float v[3] = {float(i % 1000), float(i / 1000), 0.5f * float(i % 7)};
    file.append(reinterpret_cast<const char*>(v), 12);
  }
  const std::string path = write("progress.ply", file);
  file = std::string();
  std::vector<LoadProgress> seen;
  LoadOptions o;
  o.computeSamplingInterval = false;
  o.progress = [&](const LoadProgress& p) { seen.push_back(p); };
  LoadReport report;
  const PointCloud c = loadInputs({path}, o, &report);
  EXPECT_EQ(c.size(), n);
  ASSERT_GE(seen.size(), 4u) << "start, two blocks, done";
  EXPECT_EQ(seen.back().stage, "done");
  EXPECT_EQ(seen.back().fraction, 1.0);
  EXPECT_EQ(seen.back().bytesTotal, header + n * 12);
  for (std::size_t k = 0; k < seen.size(); ++k) {
    EXPECT_EQ(seen[k].input, path);
    EXPECT_EQ(seen[k].bytesTotal, header + n * 12);
    if (k > 0) {
      EXPECT_GE(seen[k].bytesDone, seen[k - 1].bytesDone);
      EXPECT_GE(seen[k].elapsedSeconds, seen[k - 1].elapsedSeconds);
    }
  }
  // PCL's path reports its start and its end.
  seen.clear();
  o.reader = "pcl";
  loadInputs({path}, o);
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0].fraction, 0.0);
  EXPECT_EQ(seen[1].stage, "done");
}

TEST(LoadMemory, ACloudTooBigForTheMachineIsRefusedWithItsSizes) {
  // A sparse file whose header promises 4x the points memory holds: the
  // error must come before any allocation (a bad_alloc or an OOM kill
  // otherwise), naming the file, the count and both sizes.
  const test::SparseCloud big = test::writeCloudBeyondMemory("fast_readers", "too_big.ply");
  if (big.path.empty()) GTEST_SKIP() << big.whyNot;
  const std::string e = errorOf(big.path);
  fs::remove(big.path);
  EXPECT_NE(e.find("too_big.ply"), std::string::npos) << e;
  EXPECT_NE(e.find(std::to_string(big.points) + " points need"), std::string::npos) << e;
  EXPECT_NE(e.find(std::to_string(big.points * 24) + " bytes"), std::string::npos) << e;
  EXPECT_NE(e.find("available"), std::string::npos) << e;
}
