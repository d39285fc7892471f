// Will a cloud fit? Asked before anything is allocated, from the header's
// point count, so that a file too big for the machine ends with exit 1 and
// the sizes instead of an out-of-memory kill half-way through reading.
#include <pbpr/error.h>
#include <sys/mman.h>

#include <cstdint>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "sys/memory.h"

namespace pbpr::sys {
namespace {

// A number from a one-line file (cgroup files); false for "max" or no file.
bool readNumberFile(const char* path, std::uint64_t& out) {
  std::ifstream in(path);
  std::string word;
  if (!(in >> word) || word.empty() || word.find_first_not_of("0123456789") != std::string::npos)
    return false;
  out = std::stoull(word);
  return true;
}

std::string gigabytes(std::uint64_t bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f GB", static_cast<double>(bytes) / 1e9);
  return buf;
}

}  // namespace

std::uint64_t cloudBytes(std::uint64_t points, bool color, bool intensity, bool grid) {
  const std::uint64_t cpu = 12 + (color ? 3 : 0) + (intensity ? 4 : 0) + (grid ? 8 : 0);
  const std::uint64_t gpu = 12 + (color ? 3 : 0);  // the renderer's copy (host memory on llvmpipe)
  return points * (cpu + gpu);
}

std::uint64_t pclPathBytes(std::uint64_t points, std::uint64_t blobBytes, bool color,
                           bool intensity, bool grid) {
  const std::uint64_t raw = 24 + (color ? 3 : 0) + (intensity ? 4 : 0) + (grid ? 8 : 0);
  return blobBytes + points * raw + cloudBytes(points, color, intensity, grid);
}

std::uint64_t availableMemoryBytes() {
  std::uint64_t available = 0;
  {
    std::ifstream in("/proc/meminfo");
    std::string line;
    while (std::getline(in, line)) {
      if (line.rfind("MemAvailable:", 0) != 0) continue;
      std::istringstream words(line.substr(13));
      std::uint64_t kb = 0;
      if (words >> kb) available = kb * 1024;
      break;
    }
  }
  // In a container /proc/meminfo describes the host; the cgroup's limit is
  // what the kernel enforces (v2, then v1, whose "no limit" is a huge number).
  std::uint64_t limit = 0, usage = 0;
  if ((readNumberFile("/sys/fs/cgroup/memory.max", limit) &&
       readNumberFile("/sys/fs/cgroup/memory.current", usage)) ||
      (readNumberFile("/sys/fs/cgroup/memory/memory.limit_in_bytes", limit) &&
       readNumberFile("/sys/fs/cgroup/memory/memory.usage_in_bytes", usage))) {
    const std::uint64_t room = limit > usage ? limit - usage : 1;  // 0 means "unknown"
    if (available == 0 || room < available) available = room;
  }
  return available;
}

void checkMemory(const std::string& path, std::uint64_t points, std::uint64_t bytesNeeded) {
  const std::uint64_t available = availableMemoryBytes();
  if (available == 0 || bytesNeeded <= available) return;
  throw Error(path + ": " + std::to_string(points) + " points need about " +
              gigabytes(bytesNeeded) + " of memory (" + std::to_string(bytesNeeded) +
              " bytes, with the renderer's copy), but only " + gigabytes(available) + " (" +
              std::to_string(available) +
              " bytes) are available: free memory, or load a subsampled file");
}

void adviseHugePages(const void* data, std::size_t bytes) {
#ifdef MADV_HUGEPAGE
  constexpr std::uintptr_t kHuge = std::uintptr_t(2) << 20;
  if (data == nullptr || bytes < 16 * kHuge) return;
  const auto begin = (reinterpret_cast<std::uintptr_t>(data) + kHuge - 1) & ~(kHuge - 1);
  const auto end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(kHuge - 1);
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)data;
  (void)bytes;
#endif
}

}  // namespace pbpr::sys
