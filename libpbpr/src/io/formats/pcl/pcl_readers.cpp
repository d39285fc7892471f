// The PCL side of reading scans: PLY, PCD and OBJ into pcl::PCLPointCloud2,
// whose fields keep their file types (doubles stay doubles), then into a
// RawScan. This is the one translation unit that includes PCL's io headers
// (they take ~10 s to compile).
#include <pbpr/error.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/obj_io.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <pbpr/io.h>
#include <pcl/PolygonMesh.h>
#include <pcl/exceptions.h>
#include <unistd.h>
#include <algorithm>
#include <array>
#include <optional>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <random>

#include "io/attribute_names.h"
#include "io/binary_values.h"
#include "io/read_context.h"
#include "io/formats/obj/obj_check.h"
#include "io/formats/pcd/pcd_header.h"
#include "io/formats/ply/ply_header.h"
#include "io/raw_scan.h"
#include "sys/memory.h"
#include "io/utf8_bom.h"

namespace pbpr::io {

// PCL prints to the console; the library reports through exceptions and the
// load report instead.
void quietPclConsole() {
  static std::once_flag once;
  std::call_once(once, [] { pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS); });
}

namespace {

// PCL's readers take a path, and a file that starts with a UTF-8 byte order
// mark is refused (PLY: "does not start with ply") or misread by them: they
// read a copy without the mark, in the temporary folder, removed afterwards.
class WithoutBom {
 public:
  explicit WithoutBom(const std::string& path) : path_(path) {
    if (!startsWithUtf8Bom(path)) return;
    std::error_code ec;
    const std::filesystem::path dir = std::filesystem::temp_directory_path(ec);
    std::random_device entropy;
    copy_ = (dir / (".pbpr-" + std::to_string(::getpid()) + "-" + std::to_string(entropy()) + "-" +
                    std::filesystem::path(path).filename().string()))
                .string();
    std::ifstream in(path, std::ios::binary);
    in.seekg(static_cast<std::streamoff>(kUtf8Bom.size()));
    std::ofstream out(copy_, std::ios::binary | std::ios::trunc);
    if (in && out) out << in.rdbuf();
    if (!in || !out.flush()) {
      const std::string why = std::strerror(errno);
      out.close();
      std::filesystem::remove(copy_, ec);
      throw Error(path + ": cannot copy it without its UTF-8 byte order mark into " + dir.string() +
                  ": " + why);
    }
  }
  ~WithoutBom() {
    std::error_code ec;
    if (!copy_.empty()) std::filesystem::remove(copy_, ec);
  }
  WithoutBom(const WithoutBom&) = delete;
  WithoutBom& operator=(const WithoutBom&) = delete;

  /// What PCL reads: the file, or its copy without the mark.
  const std::string& path() const { return copy_.empty() ? path_ : copy_; }

 private:
  std::string path_;
  std::string copy_;
};

const pcl::PCLPointField* field(const pcl::PCLPointCloud2& blob, const char* name) {
  for (const auto& f : blob.fields) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

std::size_t typeSize(std::uint8_t type) {
  switch (type) {
    case pcl::PCLPointField::INT8:
    case pcl::PCLPointField::UINT8: return 1;
    case pcl::PCLPointField::INT16:
    case pcl::PCLPointField::UINT16: return 2;
    case pcl::PCLPointField::INT32:
    case pcl::PCLPointField::UINT32:
    case pcl::PCLPointField::FLOAT32: return 4;
    case pcl::PCLPointField::INT64:
    case pcl::PCLPointField::UINT64:
    case pcl::PCLPointField::FLOAT64: return 8;
    default: return 0;
  }
}

double readAsDouble(const std::uint8_t* p, std::uint8_t type) {
  switch (type) {
    case pcl::PCLPointField::INT8: {
      std::int8_t v;
      std::memcpy(&v, p, 1);
      return v;
    }
    case pcl::PCLPointField::UINT8: return *p;
    case pcl::PCLPointField::INT16: {
      std::int16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    case pcl::PCLPointField::UINT16: {
      std::uint16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    case pcl::PCLPointField::INT32: {
      std::int32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case pcl::PCLPointField::UINT32: {
      std::uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case pcl::PCLPointField::FLOAT32: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case pcl::PCLPointField::INT64: {
      std::int64_t v;
      std::memcpy(&v, p, 8);
      return static_cast<double>(v);
    }
    case pcl::PCLPointField::UINT64: {
      std::uint64_t v;
      std::memcpy(&v, p, 8);
      return static_cast<double>(v);
    }
    case pcl::PCLPointField::FLOAT64: {
      double v;
      std::memcpy(&v, p, 8);
      return v;
    }
    default: return std::nan("");
  }
}

ChannelKind kindOf(std::uint8_t type) {
  switch (type) {
    case pcl::PCLPointField::UINT8: return ChannelKind::UInt8;
    case pcl::PCLPointField::UINT16: return ChannelKind::UInt16;
    case pcl::PCLPointField::FLOAT32:
    case pcl::PCLPointField::FLOAT64: return ChannelKind::UnitFloat;
    default: return ChannelKind::None;
  }
}

// The blob's points as a RawScan. `organized` keeps rows and columns.
RawScan fromBlob(const pcl::PCLPointCloud2& blob, const std::string& path) {
  const pcl::PCLPointField* fx = field(blob, "x");
  const pcl::PCLPointField* fy = field(blob, "y");
  const pcl::PCLPointField* fz = field(blob, "z");
  if (fx == nullptr || fy == nullptr || fz == nullptr) {
    throw Error(path + ": the points have no x, y and z fields");
  }
  const std::uint64_t n = static_cast<std::uint64_t>(blob.width) * blob.height;
  if (blob.point_step == 0 || blob.data.size() < n * blob.point_step) {
    throw Error(path + ": the point data is shorter than its header promises");
  }
  for (const pcl::PCLPointField* f : {fx, fy, fz}) {
    if (typeSize(f->datatype) == 0 || f->offset + typeSize(f->datatype) > blob.point_step) {
      throw Error(path + ": field " + f->name + " has an unusable type or offset");
    }
  }
  // The names of attribute_names.h, as every reader takes them. Colour: PCL
  // packs PLY's uchar red/green/blue into one 32-bit field, 0x00RRGGBB
  // (float bits or uint32), as PCD's rgb/rgba are; other channels stay fields.
  const auto usable = [&blob](const char* name) -> const pcl::PCLPointField* {
    const pcl::PCLPointField* f = field(blob, name);
    const std::size_t size = f != nullptr ? typeSize(f->datatype) : 0;
    return size != 0 && f->offset + size <= blob.point_step ? f : nullptr;
  };
  const pcl::PCLPointField* frgb = names::firstOf(names::kPackedColor, usable);
  if (frgb != nullptr && typeSize(frgb->datatype) != 4) frgb = nullptr;
  const bool packedField = names::firstOf(names::kPackedColor, [&blob](const char* n) {
                             return field(blob, n);
                           }) != nullptr;
  std::optional<std::array<const pcl::PCLPointField*, 3>> channels;
  ChannelKind channelKind = ChannelKind::None;
  if (!packedField) channels = names::firstFamily(names::kColorChannels, usable);
  if (channels) {
    channelKind = kindOf((*channels)[0]->datatype);
    for (const pcl::PCLPointField* f : *channels) {
      if (f->datatype != (*channels)[0]->datatype) channelKind = ChannelKind::None;
    }
    if (channelKind == ChannelKind::None) channels.reset();
  }
  const pcl::PCLPointField* fint = names::firstOf(names::kIntensity, usable);
  // Normals: PCL's PLY reader renames nx ny nz normal_x ...
  const auto fn = names::firstFamily(names::kNormals, usable);
  const bool normals = fn.has_value();
  const bool organized = blob.height > 1;

  RawScan scan;
  scan.source = path;
  if (organized) {
    scan.gridWidth = static_cast<int>(blob.width);
    scan.gridHeight = static_cast<int>(blob.height);
  }
  scan.xyz.reserve(n);
  for (std::uint64_t i = 0; i < n; ++i) {
    const std::uint8_t* p = blob.data.data() + i * blob.point_step;
    const glm::dvec3 v(readAsDouble(p + fx->offset, fx->datatype),
                       readAsDouble(p + fy->offset, fy->datatype),
                       readAsDouble(p + fz->offset, fz->datatype));
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) {
      // In an organized cloud NaN marks an empty grid cell, not a bad point.
      if (!organized) ++scan.droppedNonFinite;
      continue;
    }
    scan.xyz.push_back(v);
    if (frgb != nullptr) {
      std::uint32_t packed = 0;
      std::memcpy(&packed, p + frgb->offset, 4);
      scan.colors.emplace_back((packed >> 16) & 0xff, (packed >> 8) & 0xff, packed & 0xff);
    } else if (channels) {
      const auto channel = [&](int k) {
        const pcl::PCLPointField* f = (*channels)[static_cast<std::size_t>(k)];
        return channelTo8Bit(readAsDouble(p + f->offset, f->datatype), channelKind);
      };
      scan.colors.emplace_back(channel(0), channel(1), channel(2));
    }
    if (fint != nullptr)
      scan.intensities.push_back(
          static_cast<float>(readAsDouble(p + fint->offset, fint->datatype)));
    if (normals) {
      const auto& f = *fn;
      const glm::dvec3 nv(readAsDouble(p + f[0]->offset, f[0]->datatype),
                          readAsDouble(p + f[1]->offset, f[1]->datatype),
                          readAsDouble(p + f[2]->offset, f[2]->datatype));
      const bool finite = std::isfinite(nv.x) && std::isfinite(nv.y) && std::isfinite(nv.z);
      scan.normals.push_back(finite ? glm::vec3(nv) : glm::vec3(0.0f));
    }
    if (organized) {
      scan.rows.push_back(static_cast<std::int32_t>(i / blob.width));
      scan.cols.push_back(static_cast<std::int32_t>(i % blob.width));
    }
  }
  return scan;
}

// PCL's blob holds every vertex (for a range grid every cell, then a copy
// of them), then fromBlob's doubles: refuse a file whose load would not fit
// before PCL allocates.
void checkPclPlyMemory(const std::string& path, const PlyHeader& header) {
  std::uint64_t points = 0, cells = 0, stride = 0;
  bool color = false, intensity = false, grid = false;
  for (const PlyElement& e : header.elements) {
    if (e.name == "vertex") {
      points = e.count;
      stride = e.fixedSize;
      const auto find = [&e](const char* name) { return e.find(name); };
      color = names::firstFamily(names::kColorChannels, find).has_value() ||
              names::firstOf(names::kPackedColor, find) != nullptr;
      intensity = names::firstOf(names::kIntensity, find) != nullptr;
    } else if (e.name == "range_grid") {
      cells = e.count;
      grid = true;
    }
  }
  const std::uint64_t blob = std::max(points, cells) * stride * (grid ? 2 : 1);
  sys::checkMemory(path, points, sys::pclPathBytes(points, blob, color, intensity, grid));
}

// PCL's PLY reader takes uchar colour as one packed field that red opens
// and blue writes: it expects red, green and blue one after another, in that
// order, alpha (uchar) after them. Any other layout writes the colour over
// another property (x y z green blue: x becomes 3.6e-43, exit 0) or fails
// an assertion (blue before red, alpha without red: SIGABRT). Such files
// are refused before PCL sees them.
void checkPclPlyColours(const std::string& path, const PlyHeader& header) {
  for (const PlyElement& e : header.elements) {
    if (e.name != "vertex") continue;
    const auto isColour = [](const PlyProperty& p, const char* channel) {
      return !p.isList && p.type == PlyType::UInt8 &&
             (p.name == channel || p.name == std::string("diffuse_") + channel);
    };
    std::vector<std::size_t> channels;  // indices of the uchar red, green, blue
    std::size_t alpha = e.properties.size();
    for (std::size_t i = 0; i < e.properties.size(); ++i) {
      const PlyProperty& p = e.properties[i];
      if (isColour(p, "red") || isColour(p, "green") || isColour(p, "blue")) channels.push_back(i);
      if (!p.isList && p.type == PlyType::UInt8 && p.name == "alpha" &&
          alpha == e.properties.size())
        alpha = i;
    }
    if (channels.empty() && alpha == e.properties.size()) return;
    const auto& ps = e.properties;
    const bool inOrder = channels.size() == 3 && channels[1] == channels[0] + 1 &&
                         channels[2] == channels[0] + 2 && isColour(ps[channels[0]], "red") &&
                         isColour(ps[channels[1]], "green") && isColour(ps[channels[2]], "blue");
    if (!inOrder || (alpha != ps.size() && alpha < channels[2])) {
      throw Error(path +
                  ": the vertex colour must be the uchar properties red, green and blue, one "
                  "after another in that order (alpha after them); PCL's PLY reader, which reads "
                  "this file, takes no other layout");
    }
  }
}

void checkPclPcdMemory(const std::string& path, const PcdHeader& header) {
  std::uint64_t blob = header.points * header.pointSize;
  if (header.data == "binary_compressed") blob += header.fileSize;  // and the packed bytes
  sys::checkMemory(path, header.points,
              sys::pclPathBytes(header.points, blob,
                           header.find("rgb") != nullptr || header.find("rgba") != nullptr,
                           header.find("intensity") != nullptr, header.height > 1));
}

}  // namespace

RawScan readPly(const std::string& path) {
  quietPclConsole();
  const PlyHeader header = checkPlyFile(path);
  checkPclPlyColours(path, header);
  checkPlyVertexLists(path, header);
  checkPclPlyMemory(path, header);
  pcl::PCLPointCloud2 blob;
  pcl::PLYReader reader;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0;
  int result = -1;
  const WithoutBom source(path);
  try {
    result = reader.read(source.path(), blob, origin, orientation, version, 0);
  } catch (const std::exception& e) {
    throw Error(path + ": not a readable PLY file (" + e.what() + ")");
  }
  if (result < 0)
    throw Error(path + ": not a readable PLY file (PCL's PLY reader rejected its contents)");
  return fromBlob(blob, path);
}

RawScan readPcd(const std::string& path) {
  quietPclConsole();
  checkPclPcdMemory(path, checkPcdFile(path));
  pcl::PCLPointCloud2 blob;
  pcl::PCDReader reader;
  int result = -1;
  const WithoutBom source(path);
  try {
    result = reader.read(source.path(), blob);
  } catch (const std::exception& e) {
    throw Error(path + ": not a readable PCD file (" + e.what() + ")");
  }
  if (result < 0) throw Error(path + ": not a readable PCD file (PCL's PCD reader failed)");
  return fromBlob(blob, path);
}

}  // namespace pbpr::io

namespace pbpr {

TriangleMesh loadMesh(const std::string& path) {
  io::quietPclConsole();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(path + ": no such file");
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  pcl::PolygonMesh mesh;
  int result = -1;
  try {
    const io::WithoutBom source(path);
    if (ext == ".ply") {
      const io::PlyHeader header = io::checkPlyFile(path);
      io::checkPclPlyColours(path, header);
      io::checkPlyVertexLists(path, header);
      result = pcl::io::loadPLYFile(source.path(), mesh);
    } else if (ext == ".obj") {
      io::checkObjFile(path);
      pcl::OBJReader reader;
      result = reader.read(source.path(), mesh);
    } else {
      throw Error(path + ": meshes are read from .ply or .obj files");
    }
  } catch (const pcl::PCLException& e) {
    throw Error(path + ": not a readable mesh (" + e.what() + ")");
  }
  if (result < 0) throw Error(path + ": not a readable mesh");
  io::RawScan vertices = io::fromBlob(mesh.cloud, path);
  TriangleMesh out;
  out.name = path;
  out.vertices.reserve(vertices.xyz.size());
  for (const glm::dvec3& v : vertices.xyz) out.vertices.emplace_back(v);
  if (vertices.droppedNonFinite > 0) throw Error(path + ": the mesh has non-finite vertices");
  for (const pcl::Vertices& poly : mesh.polygons) {
    // Fans for polygons with more than three corners.
    for (std::size_t k = 2; k < poly.vertices.size(); ++k) {
      const glm::uvec3 t(poly.vertices[0], poly.vertices[k - 1], poly.vertices[k]);
      if (t.x >= out.vertices.size() || t.y >= out.vertices.size() || t.z >= out.vertices.size()) {
        throw Error(path + ": a face refers to a vertex that does not exist");
      }
      out.triangles.push_back(t);
    }
  }
  if (out.triangles.empty()) throw Error(path + ": the file has no faces");
  return out;
}

}  // namespace pbpr
