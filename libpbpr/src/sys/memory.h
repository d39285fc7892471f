#pragma once
// How much memory there is, and how much a cloud needs: asked before
// anything is allocated, so that a file or an image too big for the machine
// ends with exit 1 and the sizes instead of an out-of-memory kill.

#include <cstddef>
#include <cstdint>
#include <string>

namespace pbpr::sys {

/// Bytes a cloud of `points` needs in memory: positions (12 B), colours
/// (3 B), intensities (4 B), grid cells (8 B) as present, plus the
/// renderer's GPU copy of positions and colours.
std::uint64_t cloudBytes(std::uint64_t points, bool color, bool intensity, bool grid);

/// Bytes PCL's path needs at its peak: its blob of the file's points
/// (`blobBytes`), the RawScan in double, then the cloud and its GPU copy.
std::uint64_t pclPathBytes(std::uint64_t points, std::uint64_t blobBytes, bool color,
                           bool intensity, bool grid);

/// Bytes free for this process: MemAvailable from /proc/meminfo, lowered to
/// the cgroup's limit minus its usage where one is set; 0 when unknown.
std::uint64_t availableMemoryBytes();

/// Throws pbpr::Error naming the file, the point count, the bytes needed and
/// the bytes available when `bytesNeeded` exceeds availableMemoryBytes().
void checkMemory(const std::string& path, std::uint64_t points, std::uint64_t bytesNeeded);

/// Asks the kernel to back [data, data + bytes) with huge pages where it
/// can (Linux transparent huge pages in "madvise" mode). Filling a fresh
/// array of hundreds of MB costs one page fault per 4 KB otherwise, which
/// on a virtual machine took more time than decoding the points. Small
/// arrays are left alone; harmless where huge pages are off.
void adviseHugePages(const void* data, std::size_t bytes);

}  // namespace pbpr::sys
