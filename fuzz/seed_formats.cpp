#include "seed_formats.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <sstream>

#include "las_writer.h"

namespace pbpr::fuzz {
namespace {

// The points every seed holds: a unit tetrahedron with colours,
// intensities and normals, so that each reader's attributes are present.
struct Point {
  double x, y, z;
  int r, g, b;
  float intensity;
  float nx, ny, nz;
};
const Point kPoints[] = {{0.0, 0.0, 0.0, 255, 0, 0, 0.1f, 0.0f, 0.0f, 1.0f},
                         {1.0, 0.0, 0.0, 0, 255, 0, 0.5f, 1.0f, 0.0f, 0.0f},
                         {0.0, 1.0, 0.0, 0, 0, 255, 0.9f, 0.0f, 1.0f, 0.0f},
                         {0.0, 0.0, 1.0, 128, 128, 128, 0.3f, 0.577f, 0.577f, 0.577f}};
constexpr int kCount = 4;

// Appends `v` in little-endian (or big-endian) byte order.
template <class T>
void put(std::string& out, T v, bool bigEndian = false) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (bigEndian) {
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  }
  out.append(b, sizeof(T));
}

// ---- PLY ---------------------------------------------------------------------

std::string plyHeader(const std::string& format, const std::string& elements,
                      const std::string& extra = "") {
  return "ply\nformat " + format + " 1.0\ncomment made by pbpr_fuzz_seeds\n" + extra + elements +
         "end_header\n";
}

const char* kVertexXyz = "element vertex 4\nproperty float x\nproperty float y\nproperty float z\n";

std::string asciiVertices(bool attributes) {
  std::ostringstream s;
  for (const Point& p : kPoints) {
    s << p.x << ' ' << p.y << ' ' << p.z;
    if (attributes) {
      s << ' ' << p.nx << ' ' << p.ny << ' ' << p.nz << ' ' << p.r << ' ' << p.g << ' ' << p.b
        << ' ' << p.intensity;
    }
    s << '\n';
  }
  return s.str();
}

SeedFile plyBinaryDouble(bool bigEndian) {
  std::string out =
      plyHeader(bigEndian ? "binary_big_endian" : "binary_little_endian",
                "element vertex 4\nproperty double x\nproperty double y\nproperty double z\n"
                "property float intensity\nproperty float nx\nproperty float ny\n"
                "property float nz\n");
  for (const Point& p : kPoints) {
    put(out, p.x, bigEndian);
    put(out, p.y, bigEndian);
    put(out, p.z, bigEndian);
    put(out, p.intensity, bigEndian);
    put(out, p.nx, bigEndian);
    put(out, p.ny, bigEndian);
    put(out, p.nz, bigEndian);
  }
  return {bigEndian ? "binary_be_double.ply" : "binary_le_double.ply", out};
}

// Every scalar type, in both spellings, around float xyz and uchar colour.
SeedFile plyBinaryAllTypes() {
  std::string out =
      plyHeader("binary_little_endian",
                "element vertex 4\nproperty char a\nproperty float32 x\nproperty int16 b\n"
                "property float y\nproperty ushort c\nproperty float z\nproperty int d\n"
                "property uint8 red\nproperty uchar green\nproperty uint8 blue\nproperty uint32 e\n"
                "property float64 f\nproperty short g\nproperty int8 h\nproperty uint16 i\n");
  for (const Point& p : kPoints) {
    put<std::int8_t>(out, -1);
    put(out, static_cast<float>(p.x));
    put<std::int16_t>(out, -2);
    put(out, static_cast<float>(p.y));
    put<std::uint16_t>(out, 3);
    put(out, static_cast<float>(p.z));
    put<std::int32_t>(out, -4);
    put(out, static_cast<std::uint8_t>(p.r));
    put(out, static_cast<std::uint8_t>(p.g));
    put(out, static_cast<std::uint8_t>(p.b));
    put<std::uint32_t>(out, 5);
    put<double>(out, 6.5);
    put<std::int16_t>(out, 7);
    put<std::int8_t>(out, 8);
    put<std::uint16_t>(out, 9);
  }
  return {"binary_le_all_types.ply", out};
}

// A vertex element and a face element of lists after it (the fast reader
// reads the vertices, PCL's path the rest).
SeedFile plyBinaryWithFaces() {
  std::string out = plyHeader("binary_little_endian",
                              std::string(kVertexXyz) +
                                  "property uchar red\nproperty uchar green\nproperty uchar blue\n"
                                  "element face 2\nproperty list uchar int vertex_indices\n");
  for (const Point& p : kPoints) {
    put(out, static_cast<float>(p.x));
    put(out, static_cast<float>(p.y));
    put(out, static_cast<float>(p.z));
    put(out, static_cast<std::uint8_t>(p.r));
    put(out, static_cast<std::uint8_t>(p.g));
    put(out, static_cast<std::uint8_t>(p.b));
  }
  for (int f = 0; f < 2; ++f) {
    put<std::uint8_t>(out, 3);
    for (int i = 0; i < 3; ++i) put<std::int32_t>(out, (f + i) % kCount);
  }
  return {"binary_le_faces.ply", out};
}

// A Stanford range scan: 2 x 3 cells of which 4 hold a vertex.
SeedFile plyRangeGrid(bool binary) {
  const std::string elements =
      std::string(kVertexXyz) + "element range_grid 6\nproperty list uchar int vertex_indices\n";
  const std::string extra = "obj_info num_cols 2\nobj_info num_rows 3\n";
  const int cells[6] = {0, -1, 1, 2, -1, 3};
  if (!binary) {
    std::string out = plyHeader("ascii", elements, extra) + asciiVertices(false);
    for (int c : cells) out += c < 0 ? "0\n" : "1 " + std::to_string(c) + "\n";
    return {"ascii_range_grid.ply", out};
  }
  std::string out = plyHeader("binary_little_endian", elements, extra);
  for (const Point& p : kPoints) {
    put(out, static_cast<float>(p.x));
    put(out, static_cast<float>(p.y));
    put(out, static_cast<float>(p.z));
  }
  for (int c : cells) {
    put<std::uint8_t>(out, c < 0 ? 0 : 1);
    if (c >= 0) put<std::int32_t>(out, c);
  }
  return {"binary_le_range_grid.ply", out};
}

// ---- PCD ---------------------------------------------------------------------

std::string pcdHeader(const std::string& fields, const std::string& sizes, const std::string& types,
                      const std::string& counts, int width, int height, const std::string& data) {
  std::ostringstream s;
  s << "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS " << fields << "\nSIZE "
    << sizes << "\nTYPE " << types << "\nCOUNT " << counts << "\nWIDTH " << width << "\nHEIGHT "
    << height << "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << width * height << "\nDATA " << data
    << "\n";
  return s.str();
}

float packedRgb(const Point& p) {
  const std::uint32_t v = (static_cast<std::uint32_t>(p.r) << 16) |
                          (static_cast<std::uint32_t>(p.g) << 8) | static_cast<std::uint32_t>(p.b);
  float f;
  std::memcpy(&f, &v, 4);
  return f;
}

// LZF with literal runs only (a control byte n < 32 copies n + 1 bytes):
// what PCL's decompressor reads, without a compressor here.
std::string lzfLiterals(const std::string& raw) {
  std::string out;
  for (std::size_t i = 0; i < raw.size(); i += 32) {
    const std::size_t n = std::min<std::size_t>(32, raw.size() - i);
    out += static_cast<char>(n - 1);
    out.append(raw, i, n);
  }
  return out;
}

// The ASCII PCD seeds: x y z, then packed rgba and intensity.
void addAsciiPcdFiles(std::vector<SeedFile>& seeds) {
  {
    std::ostringstream s;
    for (const Point& p : kPoints) s << p.x << ' ' << p.y << ' ' << p.z << '\n';
    seeds.push_back({"ascii_xyz.pcd",
                     pcdHeader("x y z", "4 4 4", "F F F", "1 1 1", kCount, 1, "ascii") + s.str()});
  }
  {
    std::ostringstream s;
    for (const Point& p : kPoints) {
      s << p.x << ' ' << p.y << ' ' << p.z << ' '
        << ((255u << 24) | (static_cast<unsigned>(p.r) << 16) | (static_cast<unsigned>(p.g) << 8) |
            static_cast<unsigned>(p.b))
        << ' ' << p.intensity << '\n';
    }
    seeds.push_back(
        {"ascii_rgba_intensity.pcd", pcdHeader("x y z rgba intensity", "4 4 4 4 4", "F F F U F",
                                               "1 1 1 1 1", kCount, 1, "ascii") +
                                         s.str()});
  }
}

// The binary PCD seeds: plain, organized with NaN cells, mixed types, compressed.
void addBinaryPcdFiles(std::vector<SeedFile>& seeds) {
  {
    std::string out = pcdHeader("x y z", "4 4 4", "F F F", "1 1 1", kCount, 1, "binary");
    for (const Point& p : kPoints) {
      put(out, static_cast<float>(p.x));
      put(out, static_cast<float>(p.y));
      put(out, static_cast<float>(p.z));
    }
    seeds.push_back({"binary_xyz.pcd", out});
  }
  {
    // Organized 2 x 3 (two NaN cells), packed float rgb.
    std::string out = pcdHeader("x y z rgb", "4 4 4 4", "F F F F", "1 1 1 1", 2, 3, "binary");
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (int cell = 0; cell < 6; ++cell) {
      if (cell == 1 || cell == 4) {
        for (int i = 0; i < 4; ++i) put(out, nan);
        continue;
      }
      const Point& p = kPoints[cell < 1 ? 0 : cell < 4 ? cell - 1 : 3];
      put(out, static_cast<float>(p.x));
      put(out, static_cast<float>(p.y));
      put(out, static_cast<float>(p.z));
      put(out, packedRgb(p));
    }
    seeds.push_back({"binary_organized_rgb.pcd", out});
  }
  {
    // Doubles, integers, a field of 3 values, normals and intensity.
    std::string out =
        pcdHeader("x y z intensity normal_x normal_y normal_z label extra", "8 8 8 4 4 4 4 2 1",
                  "F F F F F F F I U", "1 1 1 1 1 1 1 1 3", kCount, 1, "binary");
    for (const Point& p : kPoints) {
      put(out, p.x);
      put(out, p.y);
      put(out, p.z);
      put(out, p.intensity);
      put(out, p.nx);
      put(out, p.ny);
      put(out, p.nz);
      put<std::int16_t>(out, -7);
      for (int i = 0; i < 3; ++i) put<std::uint8_t>(out, static_cast<std::uint8_t>(i));
    }
    seeds.push_back({"binary_mixed_types.pcd", out});
  }
  {
    // binary_compressed: the fields one after another, then LZF.
    std::string raw;
    for (int axis = 0; axis < 3; ++axis) {
      for (const Point& p : kPoints)
        put(raw, static_cast<float>(axis == 0 ? p.x : axis == 1 ? p.y : p.z));
    }
    for (const Point& p : kPoints) put(raw, packedRgb(p));
    const std::string packed = lzfLiterals(raw);
    std::string out =
        pcdHeader("x y z rgb", "4 4 4 4", "F F F F", "1 1 1 1", kCount, 1, "binary_compressed");
    put<std::uint32_t>(out, static_cast<std::uint32_t>(packed.size()));
    put<std::uint32_t>(out, static_cast<std::uint32_t>(raw.size()));
    seeds.push_back({"binary_compressed_rgb.pcd", out + packed});
  }
}

std::vector<SeedFile> pcdFiles() {
  std::vector<SeedFile> seeds;
  addAsciiPcdFiles(seeds);
  addBinaryPcdFiles(seeds);
  return seeds;
}

// ---- the rest ------------------------------------------------------------------

std::string ptxScan(int cols, int rows, bool colour, double shift) {
  std::ostringstream s;
  s << cols << '\n' << rows << '\n' << "0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
  s << "1 0 0 0\n0 1 0 0\n0 0 1 0\n" << shift << " 0 0 1\n";
  for (int c = 0; c < cols; ++c) {
    for (int r = 0; r < rows; ++r) {
      const int i = c * rows + r;
      if (i % 3 == 2) {
        s << (colour ? "0 0 0 0.5 0 0 0\n" : "0 0 0 0.5\n");  // a missing return
        continue;
      }
      const Point& p = kPoints[i % kCount];
      s << p.x << ' ' << p.y << ' ' << p.z << ' ' << p.intensity;
      if (colour) s << ' ' << p.r << ' ' << p.g << ' ' << p.b;
      s << '\n';
    }
  }
  return s.str();
}

std::string xyzText(const char* separator, int columns) {
  std::ostringstream s;
  for (const Point& p : kPoints) {
    s << p.x << separator << p.y << separator << p.z;
    if (columns == 4) s << separator << p.intensity;
    if (columns == 6) s << separator << p.r << separator << p.g << separator << p.b;
    s << '\n';
  }
  return s.str();
}

std::string lasFile(int versionMinor, int pointFormat, int vlrs, int evlrs, int extraBytes) {
  test::LasSpec spec;
  spec.versionMinor = versionMinor;
  spec.pointFormat = pointFormat;
  spec.vlrs = vlrs;
  spec.evlrs = evlrs;
  spec.extraBytes = extraBytes;
  std::vector<test::LasPoint> points;
  for (int i = 0; i < kCount; ++i) {
    test::LasPoint q;
    const Point& p = kPoints[i];
    q.xyz = glm::dvec3(p.x, p.y, p.z);
    q.intensity = static_cast<std::uint16_t>(p.intensity * 65535.0f);
    q.returnNumber = 1;
    q.numberOfReturns = 1;
    q.classification = static_cast<std::uint8_t>(i + 1);
    q.gpsTime = 100.0 + i;
    q.rgb = glm::u16vec3(p.r * 257, p.g * 257, p.b * 257);
    points.push_back(q);
  }
  return test::lasBytes(spec, points);
}

}  // namespace

std::vector<SeedFile> plySeeds() {
  std::vector<SeedFile> seeds;
  seeds.push_back({"ascii_xyz.ply", plyHeader("ascii", kVertexXyz) + asciiVertices(false)});
  seeds.push_back(
      {"ascii_attributes.ply",
       plyHeader("ascii", std::string(kVertexXyz) +
                              "property float nx\nproperty float ny\nproperty float nz\n"
                              "property uchar red\nproperty uchar green\nproperty uchar blue\n"
                              "property float intensity\n") +
           asciiVertices(true)});
  std::string crlf = plyHeader("ascii", kVertexXyz) + asciiVertices(false);
  for (std::size_t i = crlf.find('\n'); i != std::string::npos; i = crlf.find('\n', i + 2))
    crlf.replace(i, 1, "\r\n");
  seeds.push_back({"ascii_crlf.ply", crlf});
  seeds.push_back(
      {"ascii_faces.ply",
       plyHeader("ascii", std::string(kVertexXyz) +
                              "element face 2\nproperty list uchar int vertex_indices\n") +
           asciiVertices(false) + "3 0 1 2\n3 1 2 3\n"});
  seeds.push_back(plyBinaryDouble(false));
  seeds.push_back(plyBinaryDouble(true));
  seeds.push_back(plyBinaryAllTypes());
  seeds.push_back(plyBinaryWithFaces());
  seeds.push_back(plyRangeGrid(false));
  seeds.push_back(plyRangeGrid(true));
  return seeds;
}

std::vector<SeedFile> pcdSeeds() {
  return pcdFiles();
}

std::vector<SeedFile> xyzSeeds() {
  std::vector<SeedFile> seeds;
  seeds.push_back({"xyz.xyz", xyzText(" ", 3)});
  seeds.push_back({"intensity.xyz", xyzText("\t", 4)});
  seeds.push_back({"rgb.xyz", xyzText(",", 6)});
  seeds.push_back({"unit_rgb.xyz",
                   "# x y z r g b as 0-1 floats\n0 0 0 1 0 0\r\n1 0 0 0 1 0\r\n0 1 0 0 0 1\r\n"
                   "0 0 1; 0.5; 0.5; 0.5\n"});
  seeds.push_back({"comments.xyz", "# a comment\n\n1e-3 2.5E+2 -0\n  3 4 5 # trailing\n6 7 8\n"});
  return seeds;
}

std::vector<SeedFile> lasSeeds() {
  std::vector<SeedFile> seeds;
  for (int format = 0; format <= 10; ++format) {
    const int minor = format <= 3 ? 2 : format <= 5 ? 3 : 4;
    seeds.push_back({"format" + std::to_string(format) + ".las", lasFile(minor, format, 0, 0, 0)});
  }
  seeds.push_back({"v1_0.las", lasFile(0, 1, 0, 0, 0)});
  seeds.push_back({"v1_1.las", lasFile(1, 0, 1, 0, 0)});
  seeds.push_back({"v1_4_vlrs_evlrs_extra.las", lasFile(4, 7, 2, 1, 3)});
  return seeds;
}

std::vector<SeedFile> ptxSeeds() {
  return {{"one_scan_rgb.ptx", ptxScan(2, 2, true, 0.0)},
          {"one_scan_intensity.ptx", ptxScan(3, 2, false, 0.0)},
          {"two_scans.ptx", ptxScan(2, 2, false, 0.0) + ptxScan(2, 3, true, 5.0)}};
}

std::vector<SeedFile> objSeeds() {
  return {{"vertices.obj", "# vertices only\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"},
          {"colours.obj", "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nv 0 0 1 0.5 0.5 0.5\n"},
          {"mesh.obj",
           "o tetra\ng faces\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvn 0 0 1\nvn 1 0 0\n"
           "vt 0 0\nvt 1 0\nf 1/1/1 2/2/1 3/1/1\nf 2//2 3//2 4//2\nf -1 -2 -3\ns off\n"}};
}

std::vector<SeedFile> confScans() {
  std::vector<SeedFile> scans;
  scans.push_back({"a.xyz", xyzText(" ", 6)});
  for (const SeedFile& s : plySeeds()) {
    if (s.name == "binary_le_faces.ply") scans.push_back({"b.ply", s.bytes});
  }
  for (const SeedFile& s : pcdFiles()) {
    if (s.name == "binary_xyz.pcd") scans.push_back({"c.pcd", s.bytes});
  }
  scans.push_back({"d.ptx", ptxScan(2, 2, true, 0.0)});
  scans.push_back({"e.las", lasFile(2, 3, 0, 0, 0)});
  scans.push_back({"f.obj", objSeeds()[0].bytes});
  return scans;
}

std::vector<SeedFile> confSeeds() {
  return {{"one.conf", "bmesh a.xyz 0 0 0 0 0 0 1\n"},
          {"stanford.conf",
           "camera -0.0172 -0.0936 -0.734 -0.0461723 0.970603 -0.235889 0.0124573\n"
           "mesh never_distributed.ply\n"
           "bmesh a.xyz 0 0 0 0 0 0 1\n"
           "bmesh b.ply 0.0520 -0.0005 -0.0083 0.0000 0.3826 0.0000 0.9238\r\n"
           "# a comment\n\n"
           "bmesh c.pcd -0.001 0.002 1e-3 0.5 0.5 0.5 0.5\n"},
          {"formats.conf",
           "bmesh d.ptx 1 2 3 0 0 0 1\nbmesh e.las 0 0 0 0 0 1 0\nbmesh f.obj 0 0 0 1 0 0 0\n"}};
}

}  // namespace pbpr::fuzz
