// Writing a cloud as a binary PLY file, without PCL: a header, then one
// fixed-size little-endian record per point, packed in large blocks (a
// 20 M-point cloud is 300 MB, and PCL's writer would first copy it into its
// own cloud type). A splat capture is written as a 3DGS PLY.
#include <pbpr/error.h>
#include <pbpr/io.h>
#include <pbpr/version.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "io/formats/splat/gaussian.h"
#include "sys/temporary_file.h"

namespace pbpr {

namespace fs = std::filesystem;

namespace {

bool hostIsLittleEndian() {
  const std::uint16_t one = 1;
  unsigned char first = 0;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

/// Appends the bytes of `v` in little-endian order.
template <typename T>
unsigned char* put(unsigned char* out, T v, bool swap) {
  std::memcpy(out, &v, sizeof v);
  if (swap) {
    for (std::size_t i = 0; i < sizeof v / 2; ++i) std::swap(out[i], out[sizeof v - 1 - i]);
  }
  return out + sizeof v;
}

// What each record holds. Float coordinates lose what a geo-referenced
// cloud keeps in its double origin: such a cloud is written in double. A
// splat capture's Gaussians are written as a 3DGS PLY's properties (f_dc_*,
// opacity, scale_*, rot_*), beside the colour other programs read.
struct PlyRecord {
  bool doubles, colour, intensity, normals, gaussians;

  explicit PlyRecord(const PointCloud& c)
      : doubles(c.origin != glm::dvec3(0.0)),
        colour(c.hasColor()),
        intensity(c.hasIntensity()),
        normals(c.hasNormals()),
        gaussians(c.hasSplats()) {}

  std::size_t bytes() const {
    return (doubles ? 3 * sizeof(double) : 3 * sizeof(float)) + (colour ? 3 : 0) +
           (intensity ? 4 : 0) + (normals ? 12 : 0) + (gaussians ? 11 * sizeof(float) : 0);
  }

  std::string header(std::size_t points) const {
    std::string h = "ply\nformat binary_little_endian 1.0\ncomment written by libpbpr ";
    h += kVersionString;
    h += "\nelement vertex " + std::to_string(points) + "\n";
    for (const char* axis : {"x", "y", "z"})
      h += std::string("property ") + (doubles ? "double " : "float ") + axis + "\n";
    if (colour) h += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
    if (intensity) h += "property float intensity\n";
    if (normals) h += "property float nx\nproperty float ny\nproperty float nz\n";
    if (gaussians) {
      for (const char* name : {"f_dc_0", "f_dc_1", "f_dc_2", "opacity", "scale_0", "scale_1",
                               "scale_2", "rot_0", "rot_1", "rot_2", "rot_3"})
        h += std::string("property float ") + name + "\n";
    }
    return h + "end_header\n";
  }
};

// Gaussian i as the 3DGS PLY stores it: the coefficient whose colour is
// the point's, the opacity's logit, log scales, the rotation as w x y z.
unsigned char* putGaussian(unsigned char* p, const PointCloud& c, std::size_t i, bool swap) {
  for (int k = 0; k < 3; ++k) {
    const double channel = c.hasColor() ? c.colors[i][k] / 255.0 : 0.5;
    p = put(p, static_cast<float>((channel - 0.5) / io::kShC0), swap);
  }
  // 0 and 1 are -inf and +inf, which sigmoid takes back to 0 and 1.
  const double alpha = c.hasOpacity() ? double(c.opacities[i]) : 1.0;
  p = put(p, static_cast<float>(std::log(alpha / (1.0 - alpha))), swap);
  for (int k = 0; k < 3; ++k) p = put(p, std::log(c.splatScales[i][k]), swap);  // 0: -inf
  const glm::quat& q = c.splatRotations[i];
  for (float v : {q.w, q.x, q.y, q.z}) p = put(p, v, swap);
  return p;
}

unsigned char* putRecord(unsigned char* p, const PointCloud& cloud, std::size_t i,
                         const PlyRecord& r, bool swap) {
  if (r.doubles) {
    const glm::dvec3 w = cloud.world(i);
    p = put(p, w.x, swap);
    p = put(p, w.y, swap);
    p = put(p, w.z, swap);
  } else {
    const glm::vec3& v = cloud.positions[i];
    p = put(p, v.x, swap);
    p = put(p, v.y, swap);
    p = put(p, v.z, swap);
  }
  if (r.colour) {
    std::memcpy(p, &cloud.colors[i], 3);
    p += 3;
  }
  if (r.intensity) p = put(p, cloud.intensities[i], swap);
  if (r.normals) {
    p = put(p, cloud.normals[i].x, swap);
    p = put(p, cloud.normals[i].y, swap);
    p = put(p, cloud.normals[i].z, swap);
  }
  if (r.gaussians) p = putGaussian(p, cloud, i, swap);
  return p;
}

}  // namespace

void writePointCloudPly(const std::string& path, const PointCloud& cloud) {
  cloud.validate();
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw Error(path + ": folder " + dir.string() + " does not exist");
  if (fs::is_directory(target, ec)) throw Error(path + ": is a folder");

  const PlyRecord record(cloud);
  const std::string header = record.header(cloud.size());
  sys::TemporaryFile tmp(target);
  std::FILE* out = tmp.open();
  if (out == nullptr)
    throw Error(path + ": cannot write in " + dir.string() + ": " + std::strerror(errno));
  const auto failed = [&](const char* what) {
    return Error(path + ": " + what + ": " + std::strerror(errno != 0 ? errno : EIO));
  };
  errno = 0;
  if (std::fwrite(header.data(), 1, header.size(), out) != header.size())
    throw failed("writing failed");

  const bool swap = !hostIsLittleEndian();
  constexpr std::size_t kBlockPoints = 1 << 16;
  std::vector<unsigned char> block(kBlockPoints * record.bytes());
  for (std::size_t begin = 0; begin < cloud.size(); begin += kBlockPoints) {
    const std::size_t end = std::min(cloud.size(), begin + kBlockPoints);
    unsigned char* p = block.data();
    for (std::size_t i = begin; i < end; ++i) p = putRecord(p, cloud, i, record, swap);
    const std::size_t bytes = static_cast<std::size_t>(p - block.data());
    if (std::fwrite(block.data(), 1, bytes, out) != bytes) throw failed("writing failed");
  }
  if (!tmp.close()) throw failed("writing failed");
  tmp.renameTo(target, ec);
  if (ec) throw Error(path + ": cannot move the finished file into place: " + ec.message());
}

}  // namespace pbpr
