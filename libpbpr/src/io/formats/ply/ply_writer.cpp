// Writing a cloud as a binary PLY file, without PCL: a header, then one
// fixed-size little-endian record per point, packed in large blocks (a
// 20 M-point cloud is 300 MB, and PCL's writer would first copy it into its
// own cloud type).
#include <pbpr/error.h>
#include <pbpr/io.h>
#include <pbpr/version.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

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

}  // namespace

void writePointCloudPly(const std::string& path, const PointCloud& cloud) {
  cloud.validate();
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw Error(path + ": folder " + dir.string() + " does not exist");
  if (fs::is_directory(target, ec)) throw Error(path + ": is a folder");

  // Float coordinates lose what a geo-referenced cloud keeps in its double
  // origin: such a cloud is written in double.
  const bool doubles = cloud.origin != glm::dvec3(0.0);
  const bool colour = cloud.hasColor();
  const bool intensity = cloud.hasIntensity();
  const bool normals = cloud.hasNormals();
  std::string header = "ply\nformat binary_little_endian 1.0\ncomment written by libpbpr ";
  header += kVersionString;
  header += "\nelement vertex " + std::to_string(cloud.size()) + "\n";
  for (const char* axis : {"x", "y", "z"})
    header += std::string("property ") + (doubles ? "double " : "float ") + axis + "\n";
  if (colour) header += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  if (intensity) header += "property float intensity\n";
  if (normals) header += "property float nx\nproperty float ny\nproperty float nz\n";
  header += "end_header\n";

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
  const std::size_t record = (doubles ? 3 * sizeof(double) : 3 * sizeof(float)) + (colour ? 3 : 0) +
                             (intensity ? 4 : 0) + (normals ? 12 : 0);
  constexpr std::size_t kBlockPoints = 1 << 16;
  std::vector<unsigned char> block(kBlockPoints * record);
  for (std::size_t begin = 0; begin < cloud.size(); begin += kBlockPoints) {
    const std::size_t end = std::min(cloud.size(), begin + kBlockPoints);
    unsigned char* p = block.data();
    for (std::size_t i = begin; i < end; ++i) {
      if (doubles) {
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
      if (colour) {
        std::memcpy(p, &cloud.colors[i], 3);
        p += 3;
      }
      if (intensity) p = put(p, cloud.intensities[i], swap);
      if (normals) {
        p = put(p, cloud.normals[i].x, swap);
        p = put(p, cloud.normals[i].y, swap);
        p = put(p, cloud.normals[i].z, swap);
      }
    }
    const std::size_t bytes = static_cast<std::size_t>(p - block.data());
    if (std::fwrite(block.data(), 1, bytes, out) != bytes) throw failed("writing failed");
  }
  if (!tmp.close()) throw failed("writing failed");
  tmp.renameTo(target, ec);
  if (ec) throw Error(path + ": cannot move the finished file into place: " + ec.message());
}

}  // namespace pbpr
