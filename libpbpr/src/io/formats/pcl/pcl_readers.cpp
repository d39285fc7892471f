// The PCL side of reading scans: PLY, PCD and OBJ into pcl::PCLPointCloud2,
// whose fields keep their file types (doubles stay doubles), then into a
// RawScan. This is the one translation unit that includes PCL's io headers
// (they take ~10 s to compile). Part of the PCL module (libpbpr_pcl.so,
// modules/pcl_module.h): pcl_io brings VTK, which only a process that reads
// through PCL loads.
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
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <random>

#include "io/attribute_names.h"
#include "io/binary_values.h"
#include "io/formats/obj/obj_check.h"
#include "io/formats/pcd/pcd_header.h"
#include "io/formats/ply/ply_header.h"
#include "io/point_sink.h"
#include "io/raw_scan.h"
#include "io/read_context.h"
#include "io/utf8_bom.h"
#include "modules/pcl_module.h"
#include "sys/memory.h"

namespace pbpr::io {

namespace {

// PCL prints to the console; the library reports through exceptions and the
// load report instead.
void quietPclConsole() {
  static std::once_flag once;
  std::call_once(once, [] { pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS); });
}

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

// A blob field's type as binary_values.h loads it; nothing for a type
// PCL does not define.
std::optional<ValueType> valueTypeOf(std::uint8_t type) {
  switch (type) {
    case pcl::PCLPointField::INT8: return ValueType::Int8;
    case pcl::PCLPointField::UINT8: return ValueType::UInt8;
    case pcl::PCLPointField::INT16: return ValueType::Int16;
    case pcl::PCLPointField::UINT16: return ValueType::UInt16;
    case pcl::PCLPointField::INT32: return ValueType::Int32;
    case pcl::PCLPointField::UINT32: return ValueType::UInt32;
    case pcl::PCLPointField::INT64: return ValueType::Int64;
    case pcl::PCLPointField::UINT64: return ValueType::UInt64;
    case pcl::PCLPointField::FLOAT32: return ValueType::Float32;
    case pcl::PCLPointField::FLOAT64: return ValueType::Float64;
    default: return std::nullopt;
  }
}

std::size_t typeSize(std::uint8_t type) {
  const std::optional<ValueType> t = valueTypeOf(type);
  return t ? valueTypeSize(*t) : 0;
}

// One field of the blob's points: where it is in a point, and its type.
struct BlobField {
  std::uint32_t offset = 0;
  ValueType type = ValueType::Float32;

  double at(const char* point) const { return loadAsDouble<false>(point + offset, type); }
};

// Where the blob's points keep what the cloud takes, by the names of
// attribute_names.h, as every reader takes them.
struct BlobLayout {
  BlobField x, y, z;
  std::optional<std::uint32_t> packedColor;  ///< 0x00RRGGBB, float bits or uint32
  ChannelKind channels = ChannelKind::None;  ///< colour as three fields
  BlobField red, green, blue;
  std::optional<BlobField> intensity;
  std::optional<std::array<BlobField, 3>> normal;
};

BlobLayout planBlob(const pcl::PCLPointCloud2& blob, const std::string& path) {
  const auto usable = [&blob](const char* name) -> std::optional<BlobField> {
    const pcl::PCLPointField* f = field(blob, name);
    const std::size_t size = f != nullptr ? typeSize(f->datatype) : 0;
    if (size == 0 || f->offset + size > blob.point_step) return std::nullopt;
    return BlobField{f->offset, *valueTypeOf(f->datatype)};
  };
  BlobLayout L;
  BlobField* coords[3] = {&L.x, &L.y, &L.z};
  for (int k = 0; k < 3; ++k) {
    const char* name = k == 0 ? "x" : k == 1 ? "y" : "z";
    if (field(blob, name) == nullptr) throw Error(path + ": the points have no x, y and z fields");
    const auto f = usable(name);
    if (!f) throw Error(path + ": field " + name + " has an unusable type or offset");
    *coords[k] = *f;
  }
  // PCL packs PLY's uchar red/green/blue into one 32-bit field "rgb", as
  // PCD's rgb/rgba are; other channels stay fields of their own.
  const bool packed = names::firstOf(names::kPackedColor, [&blob](const char* name) {
                        return field(blob, name);
                      }) != nullptr;
  if (const auto f = names::firstOf(names::kPackedColor, usable); f && valueTypeSize(f->type) == 4)
    L.packedColor = f->offset;
  if (const auto c = names::firstFamily(names::kColorChannels, usable); c && !packed) {
    const ValueType t = (*c)[0]->type;
    const bool same = (*c)[1]->type == t && (*c)[2]->type == t;
    L.channels = same ? channelKindOf(t) : ChannelKind::None;
    L.red = *(*c)[0];
    L.green = *(*c)[1];
    L.blue = *(*c)[2];
  }
  L.intensity = names::firstOf(names::kIntensity, usable);
  if (const auto n = names::firstFamily(names::kNormals, usable))
    L.normal = std::array<BlobField, 3>{*(*n)[0], *(*n)[1], *(*n)[2]};
  return L;
}

// The blob's points as a RawScan; an organized blob's keep their rows and
// columns, and its NaN points are empty cells, not dropped points.
RawScan fromBlob(const pcl::PCLPointCloud2& blob, const std::string& path) {
  const BlobLayout L = planBlob(blob, path);
  const std::uint64_t n = static_cast<std::uint64_t>(blob.width) * blob.height;
  if (blob.point_step == 0 || blob.data.size() < n * blob.point_step)
    throw Error(path + ": the point data is shorter than its header promises");
  const bool organized = blob.height > 1;
  RawScan scan;
  ScanSink sink(scan);
  SinkAttributes a;
  a.color = L.packedColor || L.channels != ChannelKind::None;
  a.intensity = L.intensity.has_value();
  a.normals = L.normal.has_value();
  a.grid = organized;
  sink.begin(0, a);
  scan.xyz.reserve(n);
  for (std::uint64_t i = 0; i < n; ++i) {
    const char* p = reinterpret_cast<const char*>(blob.data.data()) + i * blob.point_step;
    const glm::dvec3 v(L.x.at(p), L.y.at(p), L.z.at(p));
    if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) {
      if (!organized) sink.dropNonFinite();
      continue;
    }
    sink.add(v);
    if (L.packedColor) {
      sink.addColor(loadPackedColor(p + *L.packedColor));
    } else if (L.channels != ChannelKind::None) {
      sink.addColor(glm::u8vec3(channelTo8Bit(L.red.at(p), L.channels),
                                channelTo8Bit(L.green.at(p), L.channels),
                                channelTo8Bit(L.blue.at(p), L.channels)));
    }
    if (L.intensity) sink.addIntensity(static_cast<float>(L.intensity->at(p)));
    if (L.normal) {
      const auto& f = *L.normal;
      sink.addNormal(glm::dvec3(f[0].at(p), f[1].at(p), f[2].at(p)));
    }
    if (organized)
      sink.addCell(static_cast<std::int32_t>(i / blob.width),
                   static_cast<std::int32_t>(i % blob.width));
  }
  sink.finish(path, organized ? static_cast<int>(blob.width) : 0,
              organized ? static_cast<int>(blob.height) : 0);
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
  sys::checkMemory(
      path, header.points,
      sys::pclPathBytes(header.points, blob,
                        header.find("rgb") != nullptr || header.find("rgba") != nullptr,
                        header.find("intensity") != nullptr, header.height > 1));
}

}  // namespace

RawScan readPlyWithPcl(const std::string& path) {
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
  RawScan scan = fromBlob(blob, path);
  dropZeroNormals(scan.normals);
  return scan;
}

RawScan readPcdWithPcl(const std::string& path) {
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

TriangleMesh loadMeshWithPcl(const std::string& path) {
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
