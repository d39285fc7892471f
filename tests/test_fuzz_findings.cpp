// Malformed files that crash, misread or hang PCL's readers (docs/testing.md
// "Fuzzing"), generated here and run through `pbpr-batch` in a process of
// their own: each must fail as the bad-input catalogue's files do (exit 1,
// one error naming the file, nothing on stdout). (A --set value of 100,000
// nested brackets is in test_style.cpp: a command line cannot carry it, an
// argument is at most 128 KiB.) Such inputs are in tests/fuzz-regressions/
// too, replayed by the fuzz_* cases.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <string>
#include <vector>

#include <pbpr/error.h>
#include <pbpr/io.h>

#include "bad_input.h"
#include "image_compare.h"
#include "io/raw_scan.h"
#include "run_process.h"

namespace fs = std::filesystem;
using pbpr::test::ProcessResult;
using pbpr::test::runProcess;

namespace {

std::string write(const std::string& name, const std::string& bytes) {
  return pbpr::test::writeScratchFile("fuzz_findings", name, bytes);
}

/// `what`: what the input does to a reader that does not check it.
using Finding = pbpr::test::BadInput;

// An ASCII PLY of two vertices with the given vertex properties and a face
// element: a file PCL's reader reads (the fast reader takes no faces in ASCII).
std::string plyWithFaces(const std::string& properties, const std::string& body) {
  return "ply\nformat ascii 1.0\nelement vertex 2\n" + properties +
         "element face 0\nproperty list uchar int vertex_indices\nend_header\n" + body;
}

const std::string kXyz = "property float x\nproperty float y\nproperty float z\n";
const std::string kTetraObj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n";

// PLY files that PCL's reader misreads or aborts on.
void addPlyFindings(std::vector<Finding>& f) {
  const std::string layout = "red, green and blue, one after another in that order";
  // PCL's reader writes uchar colour where red opened it.
  f.push_back(
      {"green and blue without red: x reads as 3.6e-43, exit 0",
       write("green_blue.ply", plyWithFaces(kXyz + "property uchar green\nproperty uchar blue\n",
                                            "0 0 0 1 2\n1 1 1 3 4\n")),
       layout});
  f.push_back(
      {"blue before red: PCL's assertion, SIGABRT",
       write("blue_first.ply", plyWithFaces(kXyz + "property uchar blue\nproperty uchar red\n"
                                                   "property uchar green\n",
                                            "0 0 0 1 2 3\n1 1 1 3 4 5\n")),
       layout});
  f.push_back(
      {"a property between red and blue: written over",
       write("split_colour.ply", plyWithFaces(kXyz + "property uchar red\nproperty float w\n"
                                                     "property uchar green\nproperty uchar blue\n",
                                              "0 0 0 1 9 2 3\n1 1 1 3 9 4 5\n")),
       layout});
  f.push_back(
      {"alpha without colour: PCL's assertion, SIGABRT",
       write("alpha_only.ply", plyWithFaces(kXyz + "property uchar alpha\n", "0 0 0 1\n1 1 1 3\n")),
       layout});
  // PCL sizes an obj_info cloud by its grid.
  const std::string grid = "ply\nformat ascii 1.0\nobj_info num_cols 2\nobj_info num_rows ";
  const std::string fourVertices =
      "element vertex 4\n" + kXyz + "end_header\n1 1 1\n2 1 1\n1 2 1\n1 1 2\n";
  f.push_back({"an obj_info grid of 2 cells for 4 vertices: PCL's assertion, SIGABRT",
               write("grid_too_small.ply", grid + "1\n" + fourVertices),
               "4 vertices, but obj_info gives a grid of 2 x 1 = 2"});
  f.push_back({"an obj_info grid of 6 cells, 4 vertices, no range_grid: 2 points at the origin",
               write("grid_no_range_grid.ply", grid + "3\n" + fourVertices),
               "no range_grid element"});
  f.push_back({"obj_info num_cols after the vertex element: PCL's assertion, SIGABRT",
               write("grid_after_element.ply",
                     "ply\nformat ascii 1.0\nobj_info num_rows 3\nelement vertex 4\n"
                     "obj_info num_cols 2\n" +
                         kXyz +
                         "element range_grid 6\n"
                         "property list uchar int vertex_indices\nend_header\n"
                         "1 1 1\n2 1 1\n1 2 1\n1 1 2\n1 0\n1 1\n1 2\n1 3\n0\n0\n"),
               "header line 5: obj_info num_cols after 'element vertex'"});
  // PCL makes room for a vertex list from the first vertex's.
  const std::string listHeader = "element vertex 3\n" + kXyz +
                                 "property list uchar float extra\nelement face 0\n"
                                 "property list uchar int vertex_indices\nend_header\n";
  f.push_back({"ASCII vertex lists of 1 then 3 items: PCL's assertion, SIGABRT",
               write("vertex_lists.ply", "ply\nformat ascii 1.0\n" + listHeader +
                                             "0 0 0 1 5\n1 0 0 1 5\n0 1 0 3 5 6 7\n"),
               "vertex 2's list 'extra' has 3 items, the first vertex's 1"});
  std::string binary = "ply\nformat binary_little_endian 1.0\n" + listHeader;
  for (int v = 0; v < 3; ++v) {
    const float xyz[3] = {float(v == 1), float(v == 2), 0.0f};
    binary.append(reinterpret_cast<const char*>(xyz), sizeof xyz);
    const unsigned char n = v == 1 ? 2 : 1;
    binary += static_cast<char>(n);
    for (int k = 0; k < n; ++k) binary.append("\0\0\xa0\x40", 4);  // 5.0f
  }
  f.push_back({"binary vertex lists of 1, 2, 1 items: written over, or SIGABRT",
               write("vertex_lists_binary.ply", binary),
               "vertex 1's list 'extra' has 2 items, the first vertex's 1"});
}

// PCD and OBJ files that PCL's readers crash on.
void addPcdAndObjFindings(std::vector<Finding>& f) {
  // PCL's header parser stops at a line of white space alone, then reads the file without
  // its fields (SIGSEGV).
  const std::string pcdFields =
      "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 2 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\n";
  f.push_back({"a blank CRLF line before an ascii PCD header: SIGSEGV",
               write("blank_line.pcd", "\r\n# .PCD v0.7\nVERSION 0.7\n" + pcdFields +
                                           "DATA ascii\n0 0 0 0\n1 1 1 1\n"),
               "line 1 of the header is white space alone"});
  f.push_back({"a line of spaces inside a PCD header",
               write("spaces_line.pcd", "VERSION 0.7\n" + pcdFields + "   \nDATA ascii\n0 0 0 0\n"),
               "line 9 of the header is white space alone"});
  // PCL's OBJReader indexes a line's words without counting them (SIGSEGV); the points
  // have a reader of their own.
  f.push_back({"a vertex of two numbers: read past the line's words, SIGSEGV",
               write("short_vertex.obj", "o tetra\nv 0 0\nvt 0 0\nf 1 2 3\n"),
               "short_vertex.obj:2: a vertex needs three numbers, the line has 2"});
  f.push_back({"a normal of one number: read past the line's words",
               write("short_normal.obj", kTetraObj + "vn 1\n"),
               "short_normal.obj:5: a normal needs three numbers, the line has 1"});
  f.push_back({"a vertex that is not a number", write("word_vertex.obj", "v 0 zero 0\n"),
               "word_vertex.obj:1: 'zero' is not a number"});
}

std::vector<Finding> findings() {
  std::vector<Finding> f;
  addPlyFindings(f);
  addPcdAndObjFindings(f);
  return f;
}

}  // namespace

TEST(FuzzFindings, EachInputFailsCleanly) {
  pbpr::test::expectEachRefusedByInfo(PBPR_BATCH_EXE, findings());
}

// The OBJ point reader: blank CRLF lines (undefined behaviour in PCL's reader, a crash),
// 'v' and a tab (written past PCL's cloud) and normals paired in order read as written; an
// mtllib is not opened at all (a FIFO blocks PCL's reader).
TEST(FuzzFindings, ObjPointsReadTheLinesPclMisread) {
  const std::string fifo =
      (fs::path(pbpr::test::scratchDir("fuzz_findings")) / "fifo.mtl").string();
  fs::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string path = write("crlf.obj",
                                 "mtllib fifo.mtl\r\n\r\n# tetra\r\nv\t0 0 0\r\n \r\nv 1 0 0\r\n"
                                 "v 0 1 0\r\nvn 0 0 1\r\nvn 1 0 0\r\n\t\r\nf 1 2 3\r\n");
  const ProcessResult r = runProcess({PBPR_BATCH_EXE, "info", path, "--json"}, {}, 60.0);
  EXPECT_FALSE(r.timedOut);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("\"points\": 3"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"has_normals\": true"), std::string::npos) << r.out;
  pbpr::io::RawScan scan = pbpr::io::readObj(path);
  ASSERT_EQ(scan.xyz.size(), 3u);
  EXPECT_EQ(scan.xyz[0], glm::dvec3(0, 0, 0));
  EXPECT_EQ(scan.xyz[2], glm::dvec3(0, 1, 0));
  ASSERT_EQ(scan.normals.size(), 3u);
  EXPECT_EQ(scan.normals[1], glm::vec3(1, 0, 0));
  EXPECT_EQ(scan.normals[2], glm::vec3(0, 0, 0));  // past the normals, as through PCL
}

// Meshes go through PCL's OBJReader (loadMesh): the file and its MTL are checked first.
TEST(FuzzFindings, ObjMeshesAreCheckedBeforePcl) {
  const auto message = [](const std::string& path) {
    try {
      pbpr::loadMesh(path);
    } catch (const pbpr::Error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const std::string face = "f 1 2 3\n";
  write("colour_first.mtl", "Kd 1 0 0\nnewmtl red\n");
  EXPECT_NE(message(write("colour_first.obj", "mtllib colour_first.mtl\n" + kTetraObj + face))
                .find("colour_first.obj:1: mtllib"),
            std::string::npos);
  write("unnamed.mtl", "newmtl\n");
  EXPECT_NE(message(write("unnamed.obj", "mtllib unnamed.mtl\n" + kTetraObj + face))
                .find("'newmtl' needs a value"),
            std::string::npos);
  EXPECT_NE(message(write("blank.obj", kTetraObj + "\r\n" + face))
                .find("blank.obj:5: a line of white space"),
            std::string::npos);
  EXPECT_NE(
      message(write("tab.obj", "v\t0 0 0\n" + kTetraObj + face)).find("tab.obj:1: 'v' and a tab"),
      std::string::npos);
  const std::string fifo =
      (fs::path(pbpr::test::scratchDir("fuzz_findings")) / "mesh_fifo.mtl").string();
  fs::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_NE(message(write("fifo.obj", "mtllib mesh_fifo.mtl\n" + kTetraObj + face))
                .find("is not a regular file"),
            std::string::npos);
  write("materials.mtl", "# two\nnewmtl red\nKd 1 0 0\nillum 2\nnewmtl blue\nKd 0 0 1\n");
  const pbpr::TriangleMesh mesh =
      pbpr::loadMesh(write("materials.obj", "mtllib materials.mtl\nmtllib missing.mtl\n" +
                                                kTetraObj + "usemtl red\n" + face));
  EXPECT_EQ(mesh.vertices.size(), 4u);
  EXPECT_EQ(mesh.triangles.size(), 1u);
}

// The colour layouts PCL does read load through it, with their colour.
TEST(FuzzFindings, TheColourLayoutPclTakesStillLoads) {
  const std::string path =
      write("rgba.ply", plyWithFaces(kXyz + "property uchar red\nproperty uchar green\n"
                                            "property uchar blue\nproperty uchar alpha\n",
                                     "0 0 0 10 20 30 255\n1 1 1 40 50 60 255\n"));
  const ProcessResult r = runProcess({PBPR_BATCH_EXE, "info", path, "--json"}, {}, 60.0);
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("\"has_color\": true"), std::string::npos) << r.out;
}
