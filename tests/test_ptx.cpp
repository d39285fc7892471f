// The PTX reader on files written here from known data: two scans with
// different registrations (a known rotation, so that the matrix's
// transposed layout is read the right way round), missing returns as empty
// grid cells, intensity and colour kept, the grid's rows and columns, and
// `pbpr-batch info` on them.
#include <gtest/gtest.h>
#include <pbpr/error.h>
#include <pbpr/io.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "image_compare.h"
#include "run_process.h"

using namespace pbpr;

namespace {

// One scan as its scanner saw it: local points on a grid, column by column.
struct PtxScan {
  int columns = 0;
  int rows = 0;
  glm::dmat3 rotation{1.0};  ///< world = rotation * local + translation
  glm::dvec3 translation{0.0};
  bool color = false;

  glm::dvec3 local(int col, int row) const {
    return {1.0 + 0.01 * col, 0.5 - 0.02 * row, 2.0 + 0.001 * col * row};
  }
  // Every seventh cell has no return.
  bool missing(int col, int row) const { return (col * rows + row) % 7 == 3; }
  float intensity(int col, int row) const { return static_cast<float>((col + row) % 10) / 10.0f; }
  glm::ivec3 rgb(int col, int row) const { return {col % 256, row % 256, 200}; }
};

std::string ptxText(const std::vector<PtxScan>& scans) {
  std::string out;
  char line[256];
  for (const PtxScan& s : scans) {
    out += std::to_string(s.columns) + "\n" + std::to_string(s.rows) + "\n";
    const glm::dvec3& t = s.translation;
    std::snprintf(line, sizeof line, "%.17g %.17g %.17g\n", t.x, t.y, t.z);
    out += line;  // the scanner's position
    for (int k = 0; k < 3; ++k) {
      const glm::dvec3 axis = s.rotation[k];
      std::snprintf(line, sizeof line, "%.17g %.17g %.17g\n", axis.x, axis.y, axis.z);
      out += line;
    }
    // The registration's rows: the rotation's columns (glm's m[k] is column k), then t.
    for (int k = 0; k < 3; ++k) {
      const glm::dvec3 c = s.rotation[k];
      std::snprintf(line, sizeof line, "%.17g %.17g %.17g 0\n", c.x, c.y, c.z);
      out += line;
    }
    std::snprintf(line, sizeof line, "%.17g %.17g %.17g 1\n", t.x, t.y, t.z);
    out += line;
    for (int col = 0; col < s.columns; ++col) {
      for (int row = 0; row < s.rows; ++row) {
        const glm::dvec3 p = s.missing(col, row) ? glm::dvec3(0.0) : s.local(col, row);
        std::snprintf(line, sizeof line, "%.9f %.9f %.9f %g", p.x, p.y, p.z,
                      s.missing(col, row) ? 0.5f : s.intensity(col, row));
        out += line;
        if (s.color) {
          const glm::ivec3 c = s.missing(col, row) ? glm::ivec3(0) : s.rgb(col, row);
          std::snprintf(line, sizeof line, " %d %d %d", c.r, c.g, c.b);
          out += line;
        }
        out += "\n";
      }
    }
  }
  return out;
}

std::string write(const std::string& name, const std::string& text) {
  return test::writeScratchFile("ptx", name, text);
}

PointCloud loadPtx(const std::string& path, LoadReport* report = nullptr) {
  LoadOptions options;
  options.computeSamplingInterval = false;
  return loadInputs({path}, options, report);
}

// A rotation of `degrees` about the unit axis.
glm::dmat3 rotation(double degrees, glm::dvec3 axis) {
  axis = glm::normalize(axis);
  const double a = degrees * 3.14159265358979323846 / 180.0, c = std::cos(a), s = std::sin(a);
  const glm::dmat3 k(0.0, axis.z, -axis.y, -axis.z, 0.0, axis.x, axis.y, -axis.x, 0.0);
  return glm::dmat3(1.0) + s * k + (1.0 - c) * k * k;
}

std::vector<PtxScan> twoScans() {
  PtxScan a;
  a.columns = 12;
  a.rows = 9;
  a.rotation = rotation(90.0, {0, 0, 1});
  a.translation = {10.0, 20.0, 1.5};
  a.color = true;
  PtxScan b;
  b.columns = 7;
  b.rows = 15;
  b.rotation = rotation(-35.0, {1, 2, 0.5});
  b.translation = {-4.0, 3.0, 0.25};
  return {a, b};
}

}  // namespace

TEST(Ptx, AKnownRotationPlacesThePointWhereItBelongs) {
  // 90 degrees about z takes local x to world y: (1, 0, 0) + t -> t + (0, 1, 0).
  // Written as PTX writes it, the first matrix row is R's first column.
  const std::string text =
      "1\n1\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
      "0 1 0 0\n-1 0 0 0\n0 0 1 0\n5 6 7 1\n"
      "1 0 0 0.25\n"
      "1\n1\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
      "1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n"
      "0 2 0 0.75\n";
  const PointCloud c = loadPtx(write("known.ptx", text));
  ASSERT_EQ(c.size(), 2u);
  const glm::dvec3 p = c.world(0);
  EXPECT_NEAR(p.x, 5.0, 1e-6);
  EXPECT_NEAR(p.y, 7.0, 1e-6);
  EXPECT_NEAR(p.z, 7.0, 1e-6);
  EXPECT_NEAR(c.world(1).y, 2.0, 1e-6);
  EXPECT_EQ(c.intensities, (std::vector<float>{0.25f, 0.75f}));
}

TEST(Ptx, TwoScansRegisteredWithTheirGridsAndMissingReturns) {
  const std::vector<PtxScan> scans = twoScans();
  const std::string path = write("two.ptx", ptxText(scans));
  LoadReport report;
  const PointCloud c = loadPtx(path, &report);
  ASSERT_EQ(c.scans.size(), 2u);
  EXPECT_EQ(report.inputs[0].reader, "PTX");
  EXPECT_EQ(report.inputs[0].droppedNonFinite, 0u) << "missing returns are empty cells";
  EXPECT_TRUE(c.hasGrid());
  EXPECT_TRUE(c.hasIntensity());
  EXPECT_TRUE(c.hasColor());  // the first scan's; the second's are black
  std::size_t i = 0;
  for (std::size_t s = 0; s < scans.size(); ++s) {
    const PtxScan& scan = scans[s];
    EXPECT_EQ(c.scans[s].gridWidth, scan.columns);
    EXPECT_EQ(c.scans[s].gridHeight, scan.rows);
    EXPECT_EQ(c.scans[s].source, path + "#" + std::to_string(s));
    std::size_t expected = 0;
    for (int col = 0; col < scan.columns; ++col) {
      for (int row = 0; row < scan.rows; ++row) {
        if (scan.missing(col, row)) continue;
        ++expected;
        ASSERT_LT(i, c.size());
        SCOPED_TRACE("scan " + std::to_string(s) + ", column " + std::to_string(col) + ", row " +
                     std::to_string(row));
        const glm::dvec3 world = scan.rotation * scan.local(col, row) + scan.translation;
        const glm::dvec3 d = glm::abs(c.world(i) - world);
        ASSERT_LT(std::max({d.x, d.y, d.z}), 1e-5);
        ASSERT_EQ(c.scanIds[i], s);
        ASSERT_EQ(c.gridCols[i], col);
        ASSERT_EQ(c.gridRows[i], row);
        ASSERT_EQ(c.intensities[i], scan.intensity(col, row));
        const glm::ivec3 rgb = scan.color ? scan.rgb(col, row) : glm::ivec3(0);
        ASSERT_EQ(glm::ivec3(c.colors[i]), rgb);
        ++i;
      }
    }
    EXPECT_EQ(c.scans[s].points, expected);
    EXPECT_LT(expected, static_cast<std::size_t>(scan.columns * scan.rows));
  }
  EXPECT_EQ(i, c.size());
}

TEST(Ptx, GeoReferencedScansKeepTheirMillimetres) {
  std::vector<PtxScan> scans = twoScans();
  scans[0].translation = {512000.25, 5400000.5, 120.0};
  scans[1].translation = {512030.75, 5400010.0, 121.0};
  const PointCloud c = loadPtx(write("utm.ptx", ptxText(scans)));
  EXPECT_GT(glm::length(c.origin), 5e6);
  std::size_t i = 0;
  for (const PtxScan& scan : scans) {
    for (int col = 0; col < scan.columns; ++col) {
      for (int row = 0; row < scan.rows; ++row) {
        if (scan.missing(col, row)) continue;
        const glm::dvec3 world = scan.rotation * scan.local(col, row) + scan.translation;
        const glm::dvec3 d = glm::abs(c.world(i++) - world);
        ASSERT_LT(std::max({d.x, d.y, d.z}), 1e-4);
      }
    }
  }
}

TEST(Ptx, OneScanIsNamedAfterTheFileAndAConfCanPlaceIt) {
  std::vector<PtxScan> scans = twoScans();
  scans.resize(1);
  const std::string path = write("one.ptx", ptxText(scans));
  const PointCloud c = loadPtx(path);
  ASSERT_EQ(c.scans.size(), 1u);
  EXPECT_EQ(c.scans[0].source, path);
  const std::string conf = write("one.conf", "bmesh one.ptx 0 0 100 0 0 0 1\n");
  const PointCloud placed = loadPtx(conf);
  ASSERT_EQ(placed.size(), c.size());
  EXPECT_NEAR(placed.world(0).z, c.world(0).z + 100.0, 1e-5);
  EXPECT_TRUE(placed.hasGrid());
  // Two scans are the file's own registration: a .conf cannot place them.
  write("two_for_conf.ptx", ptxText(twoScans()));
  const std::string conf2 = write("two.conf", "bmesh two_for_conf.ptx 0 0 0 0 0 0 1\n");
  try {
    loadPtx(conf2);
    ADD_FAILURE() << "a .conf placed a two-scan PTX";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("2 scans"), std::string::npos) << e.what();
  }
}

TEST(Ptx, BadFilesNameTheLine) {
  const std::string header =
      "2\n2\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n";
  const struct {
    const char* name;
    std::string text;
    const char* mention;
  } cases[] = {
      {"few.ptx", header + "1 1 1 0.5\n1 2 1 0.5\n1 1 2 0.5\n", "truncated"},
      {"many.ptx", header + "1 1 1 0.5\n1 2 1 0.5\n1 1 2 0.5\n2 2 2 0.5\n3 3 3 0.5\n",
       "more point lines"},
      {"short.ptx", header + "1 1 1 0.5\n1 2\n1 1 2 0.5\n2 2 2 0.5\n",
       "short.ptx:12: a short line"},
      {"mixed.ptx", header + "1 1 1 0.5\n1 2 1 0.5 1 2 3\n1 1 2 0.5\n2 2 2 0.5\n", "earlier"},
      {"word.ptx", header + "1 1 1 0.5\n1 x 1 0.5\n1 1 2 0.5\n2 2 2 0.5\n", "'x' is not a number"},
      {"matrix3.ptx",
       "1\n1\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n1 1 1 1\n",
       "row 1 of the registration matrix"},
      {"matrix_column.ptx",
       "1\n1\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 2\n1 1 1 1\n",
       "0 0 0 1"},
      {"matrix_scaled.ptx",
       "1\n1\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n2 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n1 1 1 1\n",
       "rotation"},
      {"counts.ptx", "2 2\n2\n", "column count"},
      {"zero.ptx", "0\n2\n", "whole number"},
      {"huge.ptx",
       "100000\n100000\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n",
       "truncated"},
      {"colour.ptx",
       header + "1 1 1 0.5 300 0 0\n1 2 1 0.5 0 0 0\n1 1 2 0.5 0 0 0\n2 2 2 .5 0 0 0\n",
       "colour 300"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = write(c.name, c.text);
    try {
      loadPtx(path);
      ADD_FAILURE() << "no error";
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(c.name), std::string::npos) << what;
      EXPECT_NE(what.find(c.mention), std::string::npos) << what;
    }
  }
}

TEST(Ptx, InfoShowsTheScansAndTheirGrids) {
  const std::string path = write("info.ptx", ptxText(twoScans()));
  const test::ProcessResult r = test::runProcess({PBPR_BATCH_EXE, "info", "--json", path});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["scans"], 2);
  EXPECT_EQ(j["has_grid"], true);
  EXPECT_EQ(j["inputs"][0]["reader"], "PTX");
  EXPECT_EQ(j["scan_details"][0]["grid"], nlohmann::json::array({12, 9}));
  EXPECT_EQ(j["scan_details"][1]["grid"], nlohmann::json::array({7, 15}));
}

namespace {

// One 2 x 2 scan at the identity, its point lines given.
std::string identityScan(const std::string& pointLines) {
  return "2\n2\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n" + pointLines;
}

const std::string kFourPoints = "1 1 1 0.5\n1 2 1 0.25\n1 1 2 0.75\n2 2 2 1\n";

std::string loadError(const std::string& path) {
  try {
    loadPtx(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(Ptx, AUtf8ByteOrderMarkIsAccepted) {
  // An editor on Windows writes one before the column count.
  const PointCloud c = loadPtx(write("bom.ptx", "\xEF\xBB\xBF" + identityScan(kFourPoints)));
  ASSERT_EQ(c.size(), 4u);
  EXPECT_EQ(c.scans.at(0).gridWidth, 2);
  EXPECT_EQ(c.intensities, (std::vector<float>{0.5f, 0.25f, 0.75f, 1.0f}));
}

TEST(Ptx, ANumberThatUnderflowsADoubleReadsAsZero) {
  // 1e-400 is a number (strtod gives ERANGE and 0): no "is not a number".
  const PointCloud c = loadPtx(
      write("underflow.ptx", identityScan("1e-400 1 1 0.5\n1 2 1 -1e-400\n1 1 2 0.75\n2 2 2 1\n")));
  ASSERT_EQ(c.size(), 4u);
  EXPECT_EQ(c.world(0).x, 0.0);
  EXPECT_EQ(c.intensities[1], 0.0f);
  const std::string tooLarge =
      loadError(write("overflow.ptx", identityScan("1e400 1 1 0.5\n1 2 1 0\n1 1 2 0\n2 2 2 1\n")));
  EXPECT_NE(tooLarge.find("overflow.ptx:11: '1e400' is a number too large for a double"),
            std::string::npos)
      << tooLarge;
}

TEST(Ptx, AFiniteXBeyondAFloatSaysItOverflows32BitPositions) {
  // 1e39 is a finite double, beyond a float's 3.4e38: not "not finite".
  const std::string what = loadError(
      write("float_overflow.ptx", identityScan("1e39 1 1 0.5\n1 2 1 0\n1 1 2 0\n2 2 2 1\n")));
  EXPECT_NE(what.find("float_overflow.ptx"), std::string::npos) << what;
  EXPECT_NE(what.find("point 0 lies at (1e+39, 1, 1)"), std::string::npos) << what;
  EXPECT_NE(what.find("overflows 32-bit positions"), std::string::npos) << what;
  EXPECT_EQ(what.find("not finite"), std::string::npos) << what;
}

TEST(Ptx, NanIntensitiesAreMissingAndSaidOnce) {
  LoadReport report;
  const PointCloud c = loadPtx(
      write("nan_intensity.ptx", identityScan("1 1 1 nan\n1 2 1 0.25\n1 1 2 NaN\n2 2 2 1\n")),
      &report);
  ASSERT_EQ(c.size(), 4u);  // the points stay: only their intensity is missing
  EXPECT_TRUE(std::isnan(c.intensities[0]));
  ASSERT_EQ(report.warnings.size(), 1u);
  const std::string& w = report.warnings[0];
  EXPECT_NE(w.find("nan_intensity.ptx: 2 of its 4 points have a NaN intensity"), std::string::npos)
      << w;
  // Under --strict (LoadOptions::strict) the warning is the error.
  LoadOptions strict;
  strict.computeSamplingInterval = false;
  strict.strict = true;
  try {
    loadInputs({write("nan_strict.ptx", identityScan("1 1 1 nan\n1 2 1 0\n1 1 2 0\n2 2 2 1\n"))},
               strict);
    ADD_FAILURE() << "no error under strict loading";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("nan_strict.ptx: 1 of its 4 points have a NaN"),
              std::string::npos)
        << e.what();
  }
}
