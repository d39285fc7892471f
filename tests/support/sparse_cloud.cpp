// A sparse PLY file beyond the machine's memory (sparse_cloud.h).
#include "sparse_cloud.h"

#include <filesystem>
#include <fstream>
#include <system_error>

#include "image_compare.h"

namespace pbpr::test {
namespace {

/// MemAvailable of /proc/meminfo in kB; 0 when there is none.
std::uint64_t memAvailableKb() {
  std::ifstream meminfo("/proc/meminfo");
  for (std::string key; meminfo >> key;) {
    if (key == "MemAvailable:") {
      std::uint64_t kb = 0;
      meminfo >> kb;
      return kb;
    }
    meminfo.ignore(1 << 10, '\n');
  }
  return 0;
}

}  // namespace

SparseCloud writeCloudBeyondMemory(const std::string& folder, const std::string& name) {
  SparseCloud cloud;
  const std::uint64_t availableKb = memAvailableKb();
  if (availableKb == 0) {
    cloud.whyNot = "no MemAvailable in /proc/meminfo";
    return cloud;
  }
  cloud.points = 4 * availableKb * 1024 / 24;
  const std::string path = writeScratchFile(
      folder, name,
      "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(cloud.points) +
          "\nproperty float x\nproperty float y\nproperty float z\nend_header\n");
  std::error_code ec;
  std::filesystem::resize_file(path, std::filesystem::file_size(path) + cloud.points * 12, ec);
  if (ec) {
    cloud.whyNot = "cannot make a sparse file here: " + ec.message();
    std::filesystem::remove(path, ec);
    return cloud;
  }
  cloud.path = path;
  return cloud;
}

}  // namespace pbpr::test
