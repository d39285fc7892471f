// The fast PLY readers (binary, and vertex-only ASCII) against what PCL's
// path makes of the same file and against the values written: files
// generated here, in the build tree (fast_readers_common.h). Also the files
// they must leave to PCL, and their errors and warnings.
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

using namespace pbpr;
using namespace pbpr::test::readers;
namespace fs = std::filesystem;

// --- binary PLY ----------------------------------------------------------------

namespace {

// Plain; colour, intensity and normals; other properties around x y z in an
// odd order (nx alone is no normal), then a face element the reader must not
// need.
std::vector<std::vector<Prop>> binaryLayouts(const std::string& coord) {
  return {
      {{coord, "x"}, {coord, "y"}, {coord, "z"}},
      {{coord, "x"},
       {coord, "y"},
       {coord, "z"},
       {"uchar", "red"},
       {"uchar", "green"},
       {"uchar", "blue"},
       {"float", "intensity"},
       {"float", "nx"},
       {"double", "ny"},
       {"float", "nz"}},
      {{"uchar", "flags"},
       {coord, "z"},
       {"float", "nx"},
       {coord, "x"},
       {"short", "s"},
       {"uchar", "red"},
       {"uchar", "green"},
       {"uchar", "blue"},
       {"uchar", "alpha"},
       {"double", "confidence"},
       {coord, "y"},
       {"uchar", "intensity"}},
  };
}

// Two triangles in the file's byte order.
std::string binaryFaces(Format f) {
  std::string faces;
  for (int k = 0; k < 2; ++k) {
    faces += '\3';
    for (std::int32_t v : {0, 1, 2}) appendValue(faces, v, f == Format::BigEndian);
    faces += '\0';
  }
  return faces;
}

// The cloud holds the values written in layout `l` of binaryLayouts.
void expectValuesWritten(const PointCloud& cloud, const std::vector<Prop>& props,
                         const std::vector<std::vector<double>>& rows, std::size_t l) {
  ASSERT_EQ(cloud.size(), rows.size());
  const std::size_t cx = column(props, "x"), cy = column(props, "y"), cz = column(props, "z");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    ASSERT_EQ(cloud.positions[i],
              glm::vec3(float(rows[i][cx]), float(rows[i][cy]), float(rows[i][cz])));
  }
  if (l > 0) {
    ASSERT_TRUE(cloud.hasColor());
    ASSERT_TRUE(cloud.hasIntensity());
    const std::size_t cr = column(props, "red"), ci = column(props, "intensity");
    EXPECT_EQ(cloud.colors[7].r, rows[7][cr]);
    EXPECT_EQ(cloud.intensities[7], float(rows[7][ci]));
  } else {
    EXPECT_FALSE(cloud.hasColor());
    EXPECT_FALSE(cloud.hasIntensity());
  }
  if (l == 1) {
    ASSERT_TRUE(cloud.hasNormals());
    const std::size_t nx = column(props, "nx"), ny = column(props, "ny"), nz = column(props, "nz");
    EXPECT_EQ(cloud.normals[7],
              glm::vec3(float(rows[7][nx]), float(rows[7][ny]), float(rows[7][nz])));
  } else {
    EXPECT_FALSE(cloud.hasNormals());  // none, or nx alone
  }
}

}  // namespace

TEST(FastPly, BinaryFilesEqualPclAndTheValuesWritten) {
  const std::string face =
      "element face 2\nproperty list uchar int vertex_indices\nproperty uchar flags\n";
  for (Format f : {Format::LittleEndian, Format::BigEndian}) {
    for (const std::string coord : {"float", "double"}) {
      const std::vector<std::vector<Prop>> layouts = binaryLayouts(coord);
      for (std::size_t l = 0; l < layouts.size(); ++l) {
        const auto& props = layouts[l];
        const auto rows = rowsFor(props, 2000, static_cast<std::uint32_t>(l + 1));
        const bool withFace = l == 2;
        const std::string name =
            std::string("bin_") + formatName(f) + "_" + coord + "_" + std::to_string(l) + ".ply";
        SCOPED_TRACE(name);
        const std::string path = write(name, ply(f, props, rows, withFace ? face : std::string(),
                                                 withFace ? binaryFaces(f) : std::string()));
        const Loaded fast = expectFastEqualsPcl(path);
        EXPECT_TRUE(fast.report.warnings.empty()) << fast.report.warnings.at(0);
        expectValuesWritten(fast.cloud, props, rows, l);
      }
    }
  }
}

TEST(FastPly, ColourEncodingsAndScalarIntensity) {
  // PCL's path knows only uchar red/green/blue; these come from the values.
  struct Encoding {
    std::vector<Prop> colour;
    std::vector<double> values;  ///< r g b as written
    glm::u8vec3 expected;
  };
  const std::vector<Encoding> encodings = {
      {{{"uchar", "r"}, {"uchar", "g"}, {"uchar", "b"}}, {10, 20, 30}, {10, 20, 30}},
      {{{"ushort", "red"}, {"ushort", "green"}, {"ushort", "blue"}},
       {65535, 32896, 0},
       {255, 128, 0}},
      {{{"float", "red"}, {"float", "green"}, {"float", "blue"}}, {1.0, 0.5, -0.2}, {255, 128, 0}},
      {{{"uchar", "blue"}, {"uchar", "red"}, {"uchar", "green"}}, {3, 1, 2}, {1, 2, 3}},
  };
  for (std::size_t e = 0; e < encodings.size(); ++e) {
    std::vector<Prop> props = {{"float", "x"}, {"float", "y"}, {"float", "z"}};
    props.insert(props.end(), encodings[e].colour.begin(), encodings[e].colour.end());
    props.push_back({"int", "scalar_intensity"});
    std::vector<std::vector<double>> rows;
    for (int i = 0; i < 3; ++i) {
      std::vector<double> row = {double(i), double(i * i), 1.0};
      row.insert(row.end(), encodings[e].values.begin(), encodings[e].values.end());
      row.push_back(-7 + i);
      rows.push_back(row);
    }
    for (Format f : {Format::LittleEndian, Format::BigEndian, Format::Ascii}) {
      const std::string name = "colour_" + std::to_string(e) + "_" + formatName(f) + ".ply";
      SCOPED_TRACE(name);
      const Loaded l = load(write(name, ply(f, props, rows)), true);
      EXPECT_NE(l.report.inputs[0].reader.find("fast"), std::string::npos);
      ASSERT_TRUE(l.cloud.hasColor());
      EXPECT_EQ(l.cloud.colors[2], encodings[e].expected);
      ASSERT_TRUE(l.cloud.hasIntensity());
      EXPECT_EQ(l.cloud.intensities[2], -5.0f);
    }
  }
}

TEST(FastPly, NonFinitePointsAreDroppedAndCounted) {
  const std::vector<Prop> props = {{"float", "x"},   {"float", "y"},     {"float", "z"},
                                   {"uchar", "red"}, {"uchar", "green"}, {"uchar", "blue"}};
  auto rows = rowsFor(props, 100);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  rows[0][0] = nan;
  rows[17][1] = inf;
  rows[18][2] = -inf;
  rows[99][0] = rows[99][1] = rows[99][2] = nan;
  for (Format f : {Format::LittleEndian, Format::BigEndian}) {
    SCOPED_TRACE(formatName(f));
    const std::string path =
        write(std::string("nan_") + formatName(f) + ".ply", ply(f, props, rows));
    const Loaded fast = expectFastEqualsPcl(path);
    EXPECT_EQ(fast.cloud.size(), 96u);
    EXPECT_EQ(fast.report.inputs[0].droppedNonFinite, 4u);
    EXPECT_EQ(fast.cloud.colors[0].r, rows[1][3]) << "colours stay with their points";
  }
}

TEST(FastPly, LargeCoordinatesGetTheSameOriginAsPclsPath) {
  // UTM-like: the origin moves to the centre. Floats are re-expressed in
  // place, doubles need a second pass; both must equal PCL's path exactly.
  for (const std::string coord : {"float", "double"}) {
    SCOPED_TRACE(coord);
    const std::vector<Prop> props = {{coord, "x"}, {coord, "y"}, {coord, "z"}};
    std::vector<std::vector<double>> rows;
    for (int i = 0; i < 500; ++i)
      rows.push_back({500000.0 + 0.001 * i, 4000000.0 + 0.002 * (i % 37), 100.0 + 0.01 * i});
    const std::string path = write("utm_" + coord + ".ply", ply(Format::LittleEndian, props, rows));
    const Loaded fast = expectFastEqualsPcl(path);
    EXPECT_GT(glm::length(fast.cloud.origin), 1e6);
    if (coord == "double") {
      EXPECT_NEAR(fast.cloud.world(123).x, 500000.123, 1e-6) << "millimetres survive";
    }
  }
}

TEST(FastPly, ConfScansAreReadFastInDoubleAndAgreeWithPcl) {
  // A .conf transforms each scan in double before the origin is chosen:
  // the fast reader fills a RawScan there, and must agree with PCL's.
  const std::vector<Prop> props = {{"double", "x"},  {"double", "y"},    {"double", "z"},
                                   {"uchar", "red"}, {"uchar", "green"}, {"uchar", "blue"}};
  write("conf_a.ply", ply(Format::BigEndian, props, rowsFor(props, 700, 3)));
  write("conf_b.ply", ply(Format::LittleEndian, props, rowsFor(props, 500, 4)));
  const std::string conf = write("scans.conf",
                                 "bmesh conf_a.ply 1000 2000 3000 0 0 0.3826834 0.9238795\n"
                                 "bmesh conf_b.ply 1000.5 2000 3000 0.5 0.5 0.5 0.5\n");
  const Loaded fast = load(conf, true);
  const Loaded pcl = load(conf, false);
  EXPECT_EQ(fast.report.inputs[0].reader, "fast binary PLY (big endian), fast binary PLY");
  EXPECT_EQ(pcl.report.inputs[0].reader, "PCL PLYReader");
  ASSERT_EQ(fast.cloud.scanCount(), 2u);
  EXPECT_EQ(fast.cloud.origin, pcl.cloud.origin);
  EXPECT_EQ(fast.cloud.positions, pcl.cloud.positions);
  EXPECT_EQ(fast.cloud.colors, pcl.cloud.colors);
  EXPECT_EQ(fast.cloud.scanIds, pcl.cloud.scanIds);
}

TEST(FastPly, TrailingBytesAreAnErrorNamingThemAndWhitespaceIsNot) {
  // Bytes after the last element are not a PLY file's: an error, not a warning.
  const std::vector<Prop> props = {{"float", "x"}, {"float", "y"}, {"float", "z"}};
  const std::string e = errorOf(
      write("trailing.ply", ply(Format::LittleEndian, props, rowsFor(props, 10), "", "garbage")));
  EXPECT_NE(e.find("trailing.ply"), std::string::npos) << e;
  EXPECT_NE(e.find("7 bytes after the last element"), std::string::npos) << e;
  const Loaded l = load(
      write("trailing_newline.ply", ply(Format::LittleEndian, props, rowsFor(props, 10), "", "\n")),
      true);
  EXPECT_EQ(l.cloud.size(), 10u);
  EXPECT_TRUE(l.report.warnings.empty());
}

TEST(FastPly, ElementsAfterTheVerticesAreNotRead) {
  // The face data is cut short: the reader stops after the vertices.
  const std::vector<Prop> props = {{"float", "x"}, {"float", "y"}, {"float", "z"}};
  const std::string path = write(
      "faces_cut.ply", ply(Format::LittleEndian, props, rowsFor(props, 10),
                           "element face 1000\nproperty list uchar int vertex_indices\n", "\3\1"));
  const Loaded l = load(path, true);
  EXPECT_EQ(l.cloud.size(), 10u);
  EXPECT_EQ(l.report.inputs[0].reader, "fast binary PLY");
  EXPECT_TRUE(l.report.warnings.empty());
}

TEST(FastPly, FilesForPclStayWithPcl) {
  const std::vector<Prop> xyz = {{"float", "x"}, {"float", "y"}, {"float", "z"}};
  auto readerOf = [](const std::string& path) { return load(path, true).report.inputs[0].reader; };
  // A range grid (Stanford's scans): an organized cloud, through PCL.
  {
    std::string grid = ply(Format::LittleEndian, xyz, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}},
                           "element range_grid 4\nproperty list uchar int vertex_indices\n");
    for (int cell : {0, 1, -1, 2}) {
      if (cell < 0) {
        grid += '\0';
      } else {
        grid += '\1';
        appendValue(grid, std::int32_t(cell), false);
      }
    }
    grid.insert(grid.find("element"), "obj_info num_cols 2\nobj_info num_rows 2\n");
    const std::string path = write("grid.ply", grid);
    EXPECT_EQ(readerOf(path), "PCL PLYReader");
    EXPECT_TRUE(load(path, true).cloud.hasGrid());
  }
  // A list in the vertex element; integer coordinates in a binary file;
  // obj_info grid dimensions; ASCII with a face element; short colour.
  std::string list =
      plyHeader(Format::LittleEndian,
                {{"float", "x"}, {"float", "y"}, {"float", "z"}, {"list", "uint float extra"}}, 2);
  for (int i = 0; i < 2; ++i) {
    for (float v : {float(i), 1.0f - i, 2.0f}) appendValue(list, v, false);
    appendValue(list, std::uint32_t(1), false);
    appendValue(list, 5.0f, false);
  }
  EXPECT_EQ(readerOf(write("vertex_list.ply", list)), "PCL PLYReader");
  EXPECT_EQ(readerOf(write("int_xyz.ply",
                           ply(Format::LittleEndian, {{"int", "x"}, {"int", "y"}, {"int", "z"}},
                               {{0, 0, 0}, {1, 2, 3}}))),
            "PCL PLYReader");
  std::string objInfo = ply(Format::Ascii, xyz, {{0, 0, 0}, {1, 2, 3}});
  objInfo.insert(objInfo.find("element"), "obj_info num_cols 2\nobj_info num_rows 1\n");
  EXPECT_EQ(readerOf(write("obj_info.ply", objInfo)), "PCL PLYReader");
  EXPECT_EQ(
      readerOf(write("ascii_face.ply",
                     ply(Format::Ascii, xyz, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}},
                         "element face 1\nproperty list uchar int vertex_indices\n", "3 0 1 2\n"))),
      "PCL PLYReader");
  EXPECT_EQ(readerOf(write("short_colour.ply", ply(Format::LittleEndian,
                                                   {{"float", "x"},
                                                    {"float", "y"},
                                                    {"float", "z"},
                                                    {"short", "red"},
                                                    {"short", "green"},
                                                    {"short", "blue"}},
                                                   {{0, 0, 0, 1, 2, 3}, {1, 2, 3, 4, 5, 6}}))),
            "PCL PLYReader");
}

TEST(FastPly, BrokenFilesAreErrorsNamingFileAndSizes) {
  const std::vector<Prop> xyz = {{"float", "x"}, {"float", "y"}, {"float", "z"}};
  // A body shorter than the header promises: the byte counts.
  std::string cut = ply(Format::BigEndian, xyz, rowsFor(xyz, 10));
  cut.resize(cut.size() - 5);
  std::string e = errorOf(write("cut.ply", cut));
  EXPECT_NE(e.find("cut.ply"), std::string::npos) << e;
  EXPECT_NE(e.find("truncated"), std::string::npos) << e;
  EXPECT_NE(e.find("120 bytes"), std::string::npos) << e;
  EXPECT_NE(e.find("has 115"), std::string::npos) << e;
  // A count no file could hold: "truncated", never an allocation of it.
  e = errorOf(write("huge_count.ply", plyHeader(Format::LittleEndian, xyz, 999999999999ull) +
                                          std::string(1024, '\0')));
  EXPECT_NE(e.find("huge_count.ply"), std::string::npos) << e;
  EXPECT_NE(e.find("truncated"), std::string::npos) << e;
  // A type the reader does not know.
  e = errorOf(write("int128.ply", plyHeader(Format::LittleEndian,
                                            {{"float", "x"}, {"int128", "y"}, {"float", "z"}}, 1) +
                                      std::string(24, '\0')));
  EXPECT_NE(e.find("int128.ply"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown property type 'int128'"), std::string::npos) << e;
}

// --- ASCII PLY -----------------------------------------------------------------

TEST(AsciiPly, VertexOnlyFilesEqualPclAndTheValuesWritten) {
  const std::vector<Prop> props = {{"float", "x"},         {"float", "y"},        {"float", "z"},
                                   {"uchar", "red"},       {"uchar", "green"},    {"uchar", "blue"},
                                   {"float", "intensity"}, {"double", "quality"}, {"float", "nx"},
                                   {"float", "ny"},        {"float", "nz"}};
  const auto rows = rowsFor(props, 3000, 5);
  const std::string path = write("ascii.ply", ply(Format::Ascii, props, rows));
  const Loaded fast = expectFastEqualsPcl(path);
  EXPECT_EQ(fast.report.inputs[0].reader, "fast ASCII PLY");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    ASSERT_EQ(fast.cloud.positions[i],
              glm::vec3(float(rows[i][0]), float(rows[i][1]), float(rows[i][2])));
  }
  EXPECT_EQ(fast.cloud.colors[11], glm::u8vec3(rows[11][3], rows[11][4], rows[11][5]));
  ASSERT_TRUE(fast.cloud.hasNormals());
  EXPECT_EQ(fast.cloud.normals[11],
            glm::vec3(float(rows[11][8]), float(rows[11][9]), float(rows[11][10])));
  // Double coordinates, CRLF lines, blank lines, tabs, '+' signs and NaN.
  const std::string odd =
      plyHeader(Format::Ascii, {{"double", "x"}, {"double", "y"}, {"double", "z"}}, 4) +
      "1 2 3\r\n\n+4\t5 6\r\nnan 0 0\n  7 8 9.5  \n";
  const Loaded l = load(write("ascii_odd.ply", odd), true);
  ASSERT_EQ(l.cloud.size(), 3u);
  EXPECT_EQ(l.cloud.positions[1], glm::vec3(4, 5, 6));
  EXPECT_EQ(l.cloud.positions[2], glm::vec3(7, 8, 9.5f));
  EXPECT_EQ(l.report.inputs[0].droppedNonFinite, 1u);
}

TEST(AsciiPly, ErrorsNameTheLineAndTheToken) {
  const std::string header =
      plyHeader(Format::Ascii, {{"float", "x"}, {"float", "y"}, {"float", "z"}}, 3);  // 8 lines
  std::string e = errorOf(write("garbage.ply", header + "0 0 0\n0 garbage 1\n1 1 1\n"));
  EXPECT_NE(e.find("garbage.ply:10"), std::string::npos) << e;
  EXPECT_NE(e.find("'garbage' is not a number (property y)"), std::string::npos) << e;
  e = errorOf(write("few.ply", header + "0 0 0\n1 1\n1 1 1\n"));
  EXPECT_NE(e.find("few.ply:10: 2 values"), std::string::npos) << e;
  e = errorOf(write("many.ply", header + "0 0 0\n1 1 1\n1 1 1 1\n"));
  EXPECT_NE(e.find("many.ply:11: 4 values"), std::string::npos) << e;
  e = errorOf(write("glued.ply", header + "0 0 0\n1 1 1x\n1 1 1\n"));
  EXPECT_NE(e.find("glued.ply:10: '1x'"), std::string::npos) << e;
  e = errorOf(write("short_ascii.ply", header + "0 0 0\n1 1 1\n"));
  EXPECT_NE(e.find("short_ascii.ply"), std::string::npos) << e;
  EXPECT_NE(e.find("truncated: the header promises 3 data lines"), std::string::npos) << e;
  const std::string coloured = plyHeader(Format::Ascii,
                                         {{"float", "x"},
                                          {"float", "y"},
                                          {"float", "z"},
                                          {"uchar", "red"},
                                          {"uchar", "green"},
                                          {"uchar", "blue"}},
                                         1);
  e = errorOf(write("red300.ply", coloured + "0 0 0 300 0 0\n"));
  EXPECT_NE(e.find("red300.ply:12: red 300 is not an integer in 0..255"), std::string::npos) << e;
}

TEST(AsciiPly, MoreLinesThanTheHeaderDeclaresAreAnErrorNamingTheLine) {
  const std::string header =
      plyHeader(Format::Ascii, {{"float", "x"}, {"float", "y"}, {"float", "z"}}, 2);  // 8 lines
  const std::string e = errorOf(write("extra.ply", header + "0 0 0\n1 1 1\n2 2 2\n3 3 3\n"));
  EXPECT_NE(e.find("extra.ply:11: more lines than the header's vertex count (2)"),
            std::string::npos)
      << e;
  const Loaded l = load(write("blank_tail.ply", header + "0 0 0\n1 1 1\n\n \t\n"), true);
  EXPECT_EQ(l.cloud.size(), 2u);
  EXPECT_TRUE(l.report.warnings.empty());
}
