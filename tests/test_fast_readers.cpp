// The fast readers (binary and vertex-only ASCII PLY, binary PCD) against
// what PCL's path makes of the same file and against the values written:
// files generated here, in the build tree, plus PCL's own plain-binary test
// clouds when PBPR_DATA_DIR is there. Also the files they must decline,
// their errors, warnings, progress and the memory check's arithmetic.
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

#include "image_compare.h"

using namespace pbpr;
namespace fs = std::filesystem;

namespace {

std::string write(const std::string& name, const std::string& bytes) {
  return pbpr::test::writeScratchFile("fast_readers", name, bytes);
}

// --- PLY writing ---------------------------------------------------------------

enum class Format { Ascii, LittleEndian, BigEndian };

struct Prop {
  std::string type;  ///< PLY spelling: float, double, uchar, ushort, short, int, ...
  std::string name;
};

template <typename T>
void appendValue(std::string& out, T v, bool bigEndian) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &v, sizeof v);
  if (bigEndian) std::reverse(bytes, bytes + sizeof v);
  out.append(bytes, sizeof v);
}

void appendBinary(std::string& out, const std::string& type, double v, bool bigEndian) {
  if (type == "float") return appendValue(out, static_cast<float>(v), bigEndian);
  if (type == "double") return appendValue(out, v, bigEndian);
  if (type == "uchar") return appendValue(out, static_cast<std::uint8_t>(v), bigEndian);
  if (type == "char") return appendValue(out, static_cast<std::int8_t>(v), bigEndian);
  if (type == "ushort") return appendValue(out, static_cast<std::uint16_t>(v), bigEndian);
  if (type == "short") return appendValue(out, static_cast<std::int16_t>(v), bigEndian);
  if (type == "uint") return appendValue(out, static_cast<std::uint32_t>(v), bigEndian);
  if (type == "int") return appendValue(out, static_cast<std::int32_t>(v), bigEndian);
  ADD_FAILURE() << "no writer for type " << type;
}

std::string plyHeader(Format format, const std::vector<Prop>& props, std::size_t count,
                      const std::string& moreElements = "") {
  std::ostringstream h;
  h << "ply\nformat "
    << (format == Format::Ascii          ? "ascii"
        : format == Format::LittleEndian ? "binary_little_endian"
                                         : "binary_big_endian")
    << " 1.0\ncomment written by test_fast_readers\nelement vertex " << count << "\n";
  for (const Prop& p : props) h << "property " << p.type << " " << p.name << "\n";
  h << moreElements << "end_header\n";
  return h.str();
}

// A PLY file of `rows` (one value per property, in the properties' order).
std::string ply(Format format, const std::vector<Prop>& props,
                const std::vector<std::vector<double>>& rows, const std::string& moreElements = "",
                const std::string& moreData = "") {
  std::string out = plyHeader(format, props, rows.size(), moreElements);
  for (const auto& row : rows) {
    if (format == Format::Ascii) {
      std::ostringstream line;
      for (std::size_t k = 0; k < props.size(); ++k) {
        line.precision(props[k].type == "double" ? 17 : 9);
        line << (k ? " " : "") << row[k];
      }
      out += line.str() + "\n";
    } else {
      for (std::size_t k = 0; k < props.size(); ++k)
        appendBinary(out, props[k].type, row[k], format == Format::BigEndian);
    }
  }
  return out + moreData;
}

// Points in -5..5 (and values for the other properties: colours 0..255,
// intensities 0..1000), reproducibly.
std::vector<std::vector<double>> rowsFor(const std::vector<Prop>& props, std::size_t n,
                                         std::uint32_t seed = 1) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> coord(-5.0, 5.0);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<std::vector<double>> rows(n);
  for (auto& row : rows) {
    for (const Prop& p : props) {
      if (p.type == "float" || p.type == "double") {
        const double v =
            p.name == "x" || p.name == "y" || p.name == "z" ? coord(rng) : unit(rng) * 1000.0;
        // A float property holds a float: written as text it reads back exactly.
        row.push_back(p.type == "float" ? double(float(v)) : v);
      } else if (p.type == "ushort") {
        row.push_back(byte(rng) * 257.0);
      } else {
        row.push_back(byte(rng) % (p.type == "char" ? 128 : 256));
      }
    }
  }
  return rows;
}

std::size_t column(const std::vector<Prop>& props, const std::string& name) {
  for (std::size_t k = 0; k < props.size(); ++k)
    if (props[k].name == name) return k;
  ADD_FAILURE() << "no property " << name;
  return 0;
}

// --- loading -------------------------------------------------------------------

struct Loaded {
  PointCloud cloud;
  LoadReport report;
};

Loaded load(const std::string& path, bool fast) {
  LoadOptions o;
  o.fastReaders = fast;
  o.computeSamplingInterval = false;
  Loaded l;
  l.cloud = loadInputs({path}, o, &l.report);
  return l;
}

std::string errorOf(const std::string& path) {
  try {
    load(path, true);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

// Every per-point array, the origin and the scan's grid, exactly.
void expectSameCloud(const PointCloud& fast, const PointCloud& pcl) {
  ASSERT_EQ(fast.size(), pcl.size());
  EXPECT_EQ(fast.origin, pcl.origin);
  std::size_t differing = 0;
  for (std::size_t i = 0; i < fast.size(); ++i) {
    if (fast.positions[i] != pcl.positions[i] && differing++ == 0) {
      ADD_FAILURE() << "point " << i << ": fast (" << fast.positions[i].x << ", "
                    << fast.positions[i].y << ", " << fast.positions[i].z << "), PCL ("
                    << pcl.positions[i].x << ", " << pcl.positions[i].y << ", "
                    << pcl.positions[i].z << ")";
    }
  }
  EXPECT_EQ(differing, 0u) << "positions differ";
  EXPECT_EQ(fast.colors, pcl.colors);
  EXPECT_EQ(fast.intensities, pcl.intensities);
  EXPECT_EQ(fast.gridRows, pcl.gridRows);
  EXPECT_EQ(fast.gridCols, pcl.gridCols);
  ASSERT_EQ(fast.scans.size(), pcl.scans.size());
  EXPECT_EQ(fast.scans[0].gridWidth, pcl.scans[0].gridWidth);
  EXPECT_EQ(fast.scans[0].gridHeight, pcl.scans[0].gridHeight);
  EXPECT_EQ(fast.scans[0].points, pcl.scans[0].points);
}

// Reads `path` both ways; the fast one must have been used, and agree.
Loaded expectFastEqualsPcl(const std::string& path) {
  Loaded fast = load(path, true);
  const Loaded pcl = load(path, false);
  EXPECT_NE(fast.report.inputs.at(0).reader.find("fast"), std::string::npos)
      << path << " was read by " << fast.report.inputs.at(0).reader;
  EXPECT_NE(pcl.report.inputs.at(0).reader.find("PCL"), std::string::npos);
  EXPECT_EQ(fast.report.inputs.at(0).droppedNonFinite, pcl.report.inputs.at(0).droppedNonFinite);
  expectSameCloud(fast.cloud, pcl.cloud);
  return fast;
}

const char* formatName(Format f) {
  return f == Format::Ascii ? "ascii" : f == Format::LittleEndian ? "le" : "be";
}

}  // namespace

// --- binary PLY ----------------------------------------------------------------

TEST(FastPly, BinaryFilesEqualPclAndTheValuesWritten) {
  const std::string face =
      "element face 2\nproperty list uchar int vertex_indices\nproperty uchar flags\n";
  std::string faceData;
  for (Format f : {Format::LittleEndian, Format::BigEndian}) {
    for (const std::string coord : {"float", "double"}) {
      // Plain; colour and intensity; other properties around x y z in an odd
      // order, then a face element the reader must not need.
      const std::vector<std::vector<Prop>> layouts = {
          {{coord, "x"}, {coord, "y"}, {coord, "z"}},
          {{coord, "x"},
           {coord, "y"},
           {coord, "z"},
           {"uchar", "red"},
           {"uchar", "green"},
           {"uchar", "blue"},
           {"float", "intensity"}},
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
      for (std::size_t l = 0; l < layouts.size(); ++l) {
        const auto& props = layouts[l];
        const auto rows = rowsFor(props, 2000, static_cast<std::uint32_t>(l + 1));
        const bool withFace = l == 2;
        std::string faces;
        if (withFace) {
          for (int k = 0; k < 2; ++k) {
            faces += '\3';
            for (std::int32_t v : {0, 1, 2}) appendValue(faces, v, f == Format::BigEndian);
            faces += '\0';
          }
        }
        const std::string name =
            std::string("bin_") + formatName(f) + "_" + coord + "_" + std::to_string(l) + ".ply";
        SCOPED_TRACE(name);
        const std::string path =
            write(name, ply(f, props, rows, withFace ? face : std::string(), faces));
        const Loaded fast = expectFastEqualsPcl(path);
        EXPECT_TRUE(fast.report.warnings.empty()) << fast.report.warnings.at(0);
        // And the values written.
        ASSERT_EQ(fast.cloud.size(), rows.size());
        const std::size_t cx = column(props, "x"), cy = column(props, "y"), cz = column(props, "z");
        for (std::size_t i = 0; i < rows.size(); ++i) {
          ASSERT_EQ(fast.cloud.positions[i],
                    glm::vec3(float(rows[i][cx]), float(rows[i][cy]), float(rows[i][cz])));
        }
        if (l > 0) {
          ASSERT_TRUE(fast.cloud.hasColor());
          ASSERT_TRUE(fast.cloud.hasIntensity());
          const std::size_t cr = column(props, "red"), ci = column(props, "intensity");
          EXPECT_EQ(fast.cloud.colors[7].r, rows[7][cr]);
          EXPECT_EQ(fast.cloud.intensities[7], float(rows[7][ci]));
        } else {
          EXPECT_FALSE(fast.cloud.hasColor());
          EXPECT_FALSE(fast.cloud.hasIntensity());
        }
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

TEST(FastPly, TrailingBytesAreAWarningNamingThem) {
  const std::vector<Prop> props = {{"float", "x"}, {"float", "y"}, {"float", "z"}};
  const std::string path =
      write("trailing.ply", ply(Format::LittleEndian, props, rowsFor(props, 10), "", "garbage"));
  const Loaded l = load(path, true);
  EXPECT_EQ(l.cloud.size(), 10u);
  ASSERT_EQ(l.report.warnings.size(), 1u);
  EXPECT_NE(l.report.warnings[0].find("trailing.ply"), std::string::npos) << l.report.warnings[0];
  EXPECT_NE(l.report.warnings[0].find("7 bytes"), std::string::npos) << l.report.warnings[0];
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
  const std::vector<Prop> props = {{"float", "x"},         {"float", "y"},       {"float", "z"},
                                   {"uchar", "red"},       {"uchar", "green"},   {"uchar", "blue"},
                                   {"float", "intensity"}, {"double", "quality"}};
  const auto rows = rowsFor(props, 3000, 5);
  const std::string path = write("ascii.ply", ply(Format::Ascii, props, rows));
  const Loaded fast = expectFastEqualsPcl(path);
  EXPECT_EQ(fast.report.inputs[0].reader, "fast ASCII PLY");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    ASSERT_EQ(fast.cloud.positions[i],
              glm::vec3(float(rows[i][0]), float(rows[i][1]), float(rows[i][2])));
  }
  EXPECT_EQ(fast.cloud.colors[11], glm::u8vec3(rows[11][3], rows[11][4], rows[11][5]));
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

TEST(AsciiPly, MoreLinesThanTheHeaderDeclaresAreAWarningNamingTheLine) {
  const std::string header =
      plyHeader(Format::Ascii, {{"float", "x"}, {"float", "y"}, {"float", "z"}}, 2);  // 8 lines
  const Loaded l = load(write("extra.ply", header + "0 0 0\n1 1 1\n2 2 2\n3 3 3\n"), true);
  EXPECT_EQ(l.cloud.size(), 2u);
  ASSERT_EQ(l.report.warnings.size(), 1u);
  EXPECT_NE(l.report.warnings[0].find("extra.ply:11: 2 more lines"), std::string::npos)
      << l.report.warnings[0];
}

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
  o.fastReaders = false;
  loadInputs({path}, o);
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0].fraction, 0.0);
  EXPECT_EQ(seen[1].stage, "done");
}

TEST(LoadMemory, ACloudTooBigForTheMachineIsRefusedWithItsSizes) {
  // A sparse file whose header promises twice the memory there is: the
  // error must come before any allocation (a bad_alloc or an OOM kill
  // otherwise), naming the file, the count and both sizes.
  std::uint64_t availableKb = 0;
  {
    std::ifstream meminfo("/proc/meminfo");
    std::string key;
    while (meminfo >> key) {
      if (key == "MemAvailable:") {
        meminfo >> availableKb;
        break;
      }
      meminfo.ignore(1 << 10, '\n');
    }
  }
  if (availableKb == 0) GTEST_SKIP() << "no MemAvailable in /proc/meminfo";
  // 24 bytes a point (12 for the cloud, 12 for its GPU copy): 4x the points
  // that fit, so that even a broken check would fail to allocate, not swap.
  const std::uint64_t points = 4 * availableKb * 1024 / 24;
  const std::string path = write(
      "too_big.ply",
      plyHeader(Format::LittleEndian, {{"float", "x"}, {"float", "y"}, {"float", "z"}}, points));
  std::error_code ec;
  fs::resize_file(path, fs::file_size(path) + points * 12, ec);
  if (ec) GTEST_SKIP() << "cannot make a sparse file here: " << ec.message();
  const std::string e = errorOf(path);
  fs::remove(path);
  EXPECT_NE(e.find("too_big.ply"), std::string::npos) << e;
  EXPECT_NE(e.find(std::to_string(points) + " points need"), std::string::npos) << e;
  EXPECT_NE(e.find(std::to_string(points * 24) + " bytes"), std::string::npos) << e;
  EXPECT_NE(e.find("available"), std::string::npos) << e;
}
