// The bad-input catalogue, part two (test_bad_input.cpp is part one): files
// that hold garbage a permissive reader would take with exit 0, on the fast
// readers' paths and on PCL's, and the .conf mistakes. Each must fail in its
// own `pbpr-batch info` process with exit 1 and one error naming the file
// (and the line, for text). Beside them, the near misses that must stay
// accepted: trailing whitespace, PCL's zero padding, a UTF-8 byte order
// mark, a quoted .conf name with a space.
#include <gtest/gtest.h>

#include <pbpr/error.h>
#include <pbpr/io.h>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "bad_input.h"
#include "image_compare.h"
#include "run_process.h"

namespace fs = std::filesystem;
using pbpr::test::ProcessResult;
using pbpr::test::runProcess;

namespace {

std::string write(const std::string& name, const std::string& bytes) {
  return pbpr::test::writeScratchFile("bad_input_formats", name, bytes);
}

std::string floats(std::initializer_list<float> v) {
  return pbpr::test::floatBytes(v);
}

const std::string kBom = "\xEF\xBB\xBF";

std::string plyHeader(const std::string& format, int vertices, const std::string& more = "") {
  return "ply\nformat " + format + " 1.0\nelement vertex " + std::to_string(vertices) +
         "\nproperty float x\nproperty float y\nproperty float z\n" + more + "end_header\n";
}

// 7 lines of header: the first data line is line 8.
const std::string kAscii3 = plyHeader("ascii", 3);
// A face element sends an ASCII PLY to PCL's reader (9 header lines).
const std::string kAsciiFace =
    plyHeader("ascii", 3, "element face 1\nproperty list uchar int vertex_indices\n");
const std::string kBinary3 = plyHeader("binary_little_endian", 3);
const std::string kXyz3 = floats({0, 0, 0, 1, 0, 0, 0, 1, 0});
// Integer coordinates send a binary PLY to PCL's reader; the fast one
// reads no element after the vertices, so only PCL's path walks the faces.
const std::string kIntFace =
    "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty int x\nproperty int y\n"
    "property int z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
std::string intXyz3() {
  std::string s;
  for (std::int32_t v : {0, 0, 0, 1, 0, 0, 0, 1, 0}) s.append(reinterpret_cast<const char*>(&v), 4);
  return s;
}

std::string binaryFace() {
  std::string face(1, '\3');
  for (std::int32_t i : {0, 1, 2}) face.append(reinterpret_cast<const char*>(&i), 4);
  return face;
}

// 11 header lines: the first data line is line 12.
std::string pcdHeader(const std::string& data, int points = 3,
                      const std::string& viewpoint = "0 0 0 1 0 0 0") {
  return "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " +
         std::to_string(points) + "\nHEIGHT 1\nVIEWPOINT " + viewpoint + "\nPOINTS " +
         std::to_string(points) + "\nDATA " + data + "\n";
}

// Lines of numbers, 2,000 points' worth: what a text body under a binary
// header looked like (2,000 points of about 1e-33).
std::string textBody(int points) {
  std::string s;
  for (int i = 0; i < points; ++i)
    s += std::to_string(i % 10) + ".25 -" + std::to_string(i % 7) + ".5 1e-3\n";
  return s;
}

using Case = pbpr::test::BadInput;

// A word among the numbers, on PCL's path (the fast reader's is in part one).
void wordsAmongTheNumbers(std::vector<Case>& c) {
  c.push_back({"ASCII PLY with a face element and a word among the numbers",
               write("garbage_face.ply", kAsciiFace + "0 0 0\n0 garbage 1\n0 1 0\n3 0 1 2\n"),
               "garbage_face.ply:11: 'garbage' is not a number"});
  c.push_back({"ASCII PLY with a face index that is not a whole number",
               write("half_index.ply", kAsciiFace + "0 0 0\n1 0 0\n0 1 0\n3 0 1.5 2\n"),
               "half_index.ply:13: '1.5' is not int"});
  c.push_back(
      {"ASCII PLY with a line beyond its elements, PCL's path",
       write("extra_face.ply", kAsciiFace + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 2 1 0\n"),
       "extra_face.ply:14: more lines than the header's element counts (3 vertex, 1 face)"});
  c.push_back({"range-grid PLY with a word among the numbers",
               write("garbage_grid.ply",
                     "ply\nformat ascii 1.0\nobj_info num_cols 2\nobj_info num_rows 1\n" +
                         plyHeader("ascii", 2,
                                   "element range_grid 2\nproperty list uchar int "
                                   "vertex_indices\n")
                             .substr(std::string("ply\nformat ascii 1.0\n").size()) +
                         "0 0 0\n1 x 0\n1 0\n1 1\n"),
               "garbage_grid.ply:13: 'x' is not a number"});
}

// A text body under a binary header.
void textBodiesUnderBinaryHeaders(std::vector<Case>& c) {
  c.push_back({"binary PLY header over an ASCII body",
               write("text_body.ply", plyHeader("binary_little_endian", 2000) + textBody(2000)),
               "the header says binary but the body is text"});
  c.push_back({"binary PLY header with a face element over an ASCII body",
               write("text_body_face.ply",
                     plyHeader("binary_little_endian", 200,
                               "element face 1\nproperty list uchar int vertex_indices\n") +
                         textBody(600)),
               "the header says binary but the body is text"});
  c.push_back({"binary PCD header over an ASCII body",
               write("text_body.pcd", pcdHeader("binary", 200) + textBody(400)),
               "the header says binary but the body is text"});
}

// Data after the last element.
void dataAfterTheLastElement(std::vector<Case>& c) {
  c.push_back({"ASCII vertex PLY with more lines than its vertex count",
               write("extra_lines.ply", kAscii3 + "0 0 0\n1 0 0\n0 1 0\n\n2 2 2\n"),
               "extra_lines.ply:12: more lines than the header's vertex count (3)"});
  c.push_back({"binary PLY with bytes after its vertices",
               write("trailing.ply", kBinary3 + kXyz3 + "garbage"),
               "7 bytes after the last element"});
  c.push_back({"binary PLY with a vertex more than its count",
               write("extra_vertex.ply", kBinary3 + kXyz3 + floats({1, 1, 1})),
               "12 bytes after the last element"});
  c.push_back({"binary PLY with a face element and bytes after it (PCL's path)",
               write("trailing_face.ply", kIntFace + intXyz3() + binaryFace() + "xyz"),
               "3 bytes after the last element"});
  c.push_back({"binary PLY whose face element is cut short (PCL's path)",
               write("cut_face.ply", kIntFace + intXyz3() + binaryFace().substr(0, 6)),
               "truncated: the file ends at byte"});
  c.push_back({"binary PCD with bytes after its points",
               write("trailing.pcd", pcdHeader("binary") + kXyz3 + "more"),
               "4 bytes after the last element"});
  c.push_back({"ascii PCD with more lines than POINTS",
               write("extra_lines.pcd", pcdHeader("ascii") + "0 0 0\n1 0 0\n0 1 0\n5 5 5\n"),
               "extra_lines.pcd:15: more lines than the header's POINTS (3)"});
  c.push_back({"ascii PCD with a word among the numbers",
               write("garbage.pcd", pcdHeader("ascii") + "0 0 0\n1 zero 0\n0 1 0\n"),
               "garbage.pcd:13: 'zero' is not a number (field y"});
  c.push_back({"ascii PCD with a short line",
               write("short_line.pcd", pcdHeader("ascii") + "0.5 0.5 0.5\n1.5 0.5\n0.5 1.5 0.5\n"),
               "short_line.pcd:13: 2 values, the fields need 3"});
}

// A header line twice.
void headerLinesTwice(std::vector<Case>& c) {
  std::string twoFields = pcdHeader("ascii");
  twoFields.insert(twoFields.find("SIZE"), "FIELDS a b c\n");
  c.push_back({"PCD with two FIELDS lines",
               write("two_fields.pcd", twoFields + "0 0 0\n1 0 0\n0 1 0\n"),
               "line 4: a second FIELDS line (the first is line 3)"});
  std::string twoPoints = pcdHeader("ascii");
  twoPoints.insert(twoPoints.find("DATA"), "POINTS 3\n");
  c.push_back({"PCD with two POINTS lines",
               write("two_points.pcd", twoPoints + "0 0 0\n1 0 0\n0 1 0\n"),
               "line 11: a second POINTS line (the first is line 10)"});
  std::string columns = pcdHeader("ascii");
  columns.insert(columns.find("SIZE"), "COLUMNS x y z\n");
  c.push_back({"PCD with FIELDS and COLUMNS",
               write("columns.pcd", columns + "0 0 0\n1 0 0\n0 1 0\n"), "a second COLUMNS line"});
}

// A VIEWPOINT that is not 7 numbers.
void viewpointGarbage(std::vector<Case>& c) {
  c.push_back({"PCD whose VIEWPOINT holds a word",
               write("viewpoint_word.pcd",
                     pcdHeader("ascii", 3, "0 0 zero 1 0 0 0") + "0 0 0\n1 0 0\n0 1 0\n"),
               "VIEWPOINT on line 9 needs 7 numbers"});
  c.push_back({"PCD whose VIEWPOINT has 6 numbers",
               write("viewpoint_six.pcd", pcdHeader("binary", 3, "0 0 0 1 0 0") + kXyz3),
               "VIEWPOINT on line 9 needs 7 numbers"});
}

// .conf mistakes.
void confMistakes(std::vector<Case>& c) {
  write("one.ply", kAscii3 + "0 0 0\n1 0 0\n0 1 0\n");
  write("inner.conf", "bmesh one.ply 0 0 0 0 0 0 1\n");
  c.push_back({".conf naming another .conf",
               write("outer.conf", "# scans\nbmesh inner.conf 0 0 0 0 0 0 1\n"),
               "outer.conf:2: bmesh inner.conf is a .conf"});
  c.push_back({".conf with an unclosed quote",
               write("open_quote.conf", "bmesh \"one.ply 0 0 0 0 0 0 1\n"),
               "open_quote.conf:1: a quoted name without its closing"});
  c.push_back({".conf with a name with a space, unquoted",
               write("unquoted.conf", "bmesh my scan.ply 0 0 0 0 0 0 1\n"),
               "unquoted.conf:1: 'scan.ply' is not a number (a file name with spaces goes in "
               "double quotes"});
}

std::vector<Case> catalogue() {
  std::vector<Case> c;
  wordsAmongTheNumbers(c);
  textBodiesUnderBinaryHeaders(c);
  dataAfterTheLastElement(c);
  headerLinesTwice(c);
  viewpointGarbage(c);
  confMistakes(c);
  return c;
}

// A clean refusal (support/bad_input.h) with no warning beside the error.
void expectRefusedWithoutWarning(const Case& c, const ProcessResult& r) {
  pbpr::test::expectCleanFailure(c, r);
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << c.what << ": " << r.err;
}

// `info --json` of `path`: exit 0 and the JSON.
nlohmann::json infoOf(const std::string& path) {
  const ProcessResult r = runProcess({PBPR_BATCH_EXE, "info", path, "--json"}, {}, 60.0);
  EXPECT_EQ(r.exitCode, 0) << path << "\n" << r.err;
  if (r.exitCode != 0) return nlohmann::json::object({{"points", -1}, {"warnings", {}}});
  return nlohmann::json::parse(r.out);
}

}  // namespace

TEST(BadInputFormats, EveryFileOfTheCatalogueFailsCleanly) {
  for (const Case& c : catalogue()) {
    SCOPED_TRACE(c.what);
    expectRefusedWithoutWarning(c, runProcess({PBPR_BATCH_EXE, "info", c.path}, {}, 60.0));
  }
}

TEST(BadInputFormats, TrailingWhitespaceAndZeroPaddingStayAccepted) {
  const std::vector<std::string> files = {
      write("newline.ply", kBinary3 + kXyz3 + "\n"),
      write("zeros.ply", kBinary3 + kXyz3 + std::string(100, '\0')),
      write("newline_face.ply", kIntFace + intXyz3() + binaryFace() + "\r\n"),
      write("blank_lines.ply", kAscii3 + "0 0 0\n1 0 0\n0 1 0\n\n  \n"),
      write("blank_lines_face.ply", kAsciiFace + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n\n"),
      write("newline.pcd", pcdHeader("binary") + kXyz3 + "\n"),
      write("blank_lines.pcd", pcdHeader("ascii") + "0 0 0\n1 0 0\n0 1 0\n\n"),
      write("nan_words.pcd", pcdHeader("ascii", 4) + "0 0 0\n1 0 0\nnan nan nan\n0 1 0\n"),
  };
  for (const std::string& path : files) {
    SCOPED_TRACE(path);
    const nlohmann::json j = infoOf(path);
    EXPECT_GE(j.at("points").get<int>(), 2);
    EXPECT_TRUE(j.at("warnings").empty()) << j.at("warnings");
  }
}

TEST(BadInputFormats, AUtf8ByteOrderMarkIsAcceptedByEveryTextFormat) {
  // Editors on Windows write one; every text reader takes it as OBJ's does.
  const std::string ascii = "0 0 0\n1 0 0\n0 1 0\n";
  const std::vector<std::pair<std::string, std::string>> files = {
      {"bom.xyz", kBom + ascii},
      {"bom_ascii.ply", kBom + kAscii3 + ascii},
      {"bom_face.ply", kBom + kAsciiFace + ascii + "3 0 1 2\n"},
      {"bom_binary.ply", kBom + kBinary3 + kXyz3},
      {"bom_ascii.pcd", kBom + pcdHeader("ascii") + ascii},
      {"bom_binary.pcd", kBom + pcdHeader("binary") + kXyz3},
      {"bom.obj", kBom + "v 0 0 0\nv 1 0 0\nv 0 1 0\n"},
  };
  for (const auto& [name, bytes] : files) {
    SCOPED_TRACE(name);
    const nlohmann::json j = infoOf(write(name, bytes));
    EXPECT_EQ(j.at("points").get<int>(), 3);  // OBJ lost its first vertex to the mark
  }
  write("plain.xyz", ascii);
  const nlohmann::json conf = infoOf(write("bom.conf", kBom + "bmesh plain.xyz 0 0 0 0 0 0 1\n"));
  EXPECT_EQ(conf.at("points").get<int>(), 3);
}

TEST(BadInputFormats, AUtf8ByteOrderMarkIsAcceptedByEachReaderOfEachTextFormat) {
  // Each reader of the format's row (LoadOptions::reader), not only the one
  // "auto" picks: the fast PLY and PCD readers and PCL's.
  const std::string ascii = "0 0 0\n1 0 0\n0 1 0\n";
  write("plain3.xyz", ascii);
  const std::vector<std::pair<std::string, std::string>> files = {
      {"each_bom.xyz", kBom + ascii},
      {"each_bom.csv", kBom + "0,0,0\n1,0,0\n0,1,0\n"},
      {"each_bom_ascii.ply", kBom + kAscii3 + ascii},
      {"each_bom_binary.ply", kBom + kBinary3 + kXyz3},
      {"each_bom_ascii.pcd", kBom + pcdHeader("ascii") + ascii},
      {"each_bom_binary.pcd", kBom + pcdHeader("binary") + kXyz3},
      {"each_bom.obj", kBom + "v 0 0 0\nv 1 0 0\nv 0 1 0\n"},
      {"each_bom.ptx", kBom + "1\n3\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 0 0 0\n0 1 0 0\n0 0 1 0\n"
                              "0 0 0 1\n0.5 0 0 1\n1 0 0 1\n0 1 0 1\n"},
      {"each_bom.conf", kBom + "bmesh plain3.xyz 0 0 0 0 0 0 1\n"},
  };
  std::set<std::string> read;  // "format/reader (what the load report calls it)"
  for (const auto& [name, bytes] : files) {
    const std::string path = write(name, bytes);
    const std::string format = pbpr::formatOf(path);
    for (const pbpr::FormatInfo& f : pbpr::formats()) {
      if (f.name != format) continue;
      for (const std::string& reader : f.readers) {
        SCOPED_TRACE(name + " through " + reader);
        pbpr::LoadOptions options;
        options.reader = reader;
        options.computeSamplingInterval = false;
        pbpr::LoadReport report;
        try {
          EXPECT_EQ(pbpr::loadInputs({path}, options, &report).size(), 3u);
          EXPECT_TRUE(report.warnings.empty()) << report.warnings.at(0);
          read.insert(format + "/" + report.inputs.at(0).reader);
        } catch (const pbpr::Error& e) {
          // A fast reader may leave a file to the next reader ("auto").
          EXPECT_NE(std::string(e.what()).find("does not take this file"), std::string::npos)
              << e.what();
        }
      }
    }
  }
  for (const char* wanted :
       {"text/text", "ply/fast ASCII PLY", "ply/fast binary PLY", "ply/PCL PLYReader",
        "pcd/fast binary PCD", "pcd/PCL PCDReader", "obj/OBJ", "ptx/PTX", "conf/text"})
    EXPECT_EQ(read.count(wanted), 1u) << wanted << " did not read a file with a mark";
}

TEST(BadInputFormats, AQuotedConfNameMayHoldSpaces) {
  write("my scan.xyz", "0 0 0\n1 0 0\n0 1 0\n0 0 1\n");
  const nlohmann::json j =
      infoOf(write("quoted.conf",
                   "camera 0 0 0 0 0 0 1\nbmesh \"my scan.xyz\" 1 0 0 0 0 0 1\n"
                   "mesh \"never distributed.ply\"\n"));
  EXPECT_EQ(j.at("points").get<int>(), 4);
  EXPECT_EQ(j.at("bounds").at("min")[0].get<double>(), 1.0);  // placed by its line
  ASSERT_EQ(j.at("warnings").size(), 1u);
  EXPECT_NE(j["warnings"][0].get<std::string>().find("never distributed.ply"), std::string::npos)
      << j["warnings"][0];
}

TEST(BadInputFormats, AConfScanThatFailsTheCloudsChecksNamesTheConfLineAndTheScan) {
  // The checks after reading (one position, beyond 1e9 once merged, an origin
  // past a double's range) name the .conf's line and the scan's file.
  const std::string near = write("near.xyz", "0 0 0\n1 0 0\n0 1 0\n");
  const std::string huge = write("huge.xyz", "1.5e308 0 0\n1.6e308 0 0\n1.7e308 1 0\n");
  write("one_place.xyz", "1 1 1\n1 1 1\n1 1 1\n");
  const struct {
    std::string conf;
    std::string mentions[2];
  } cases[] = {
      {write("one_place.conf", "camera 0 0 0 0 0 0 1\nbmesh one_place.xyz 0 0 0 0 0 0 1\n"),
       {"all 3 points of its 1 scan (", "one_place.conf:2: bmesh one_place.xyz) are at the same"}},
      {write("far.conf", "bmesh near.xyz 0 0 0 0 0 0 1\nbmesh near.xyz 5e9 0 0 0 0 0 1\n"),
       {"far.conf:2: " + near + ": point 3 lies at (5e+09, 0, 0)", "beyond the 1e+09"}},
      {write("past_double.conf", "bmesh huge.xyz 1e308 0 0 0 0 0 1\n"),
       {"past_double.conf:1: " + huge + ": ", "not finite"}},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.conf);
    const ProcessResult r = runProcess({PBPR_BATCH_EXE, "info", c.conf});
    EXPECT_EQ(r.exitCode, 1) << r.err;
    for (const std::string& m : c.mentions) EXPECT_NE(r.err.find(m), std::string::npos) << r.err;
  }
}
