#pragma once
// A file read from an offset in large blocks with read(2): the fast readers'
// only way to the disk. The kernel's read-ahead does the rest; nothing is
// mapped, so the process's resident size stays the cloud plus one block.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "sys/memory.h"

namespace pbpr::sys {

/// Bytes per block the fast readers ask for. The fuzz tree builds with 1 KiB
/// (PBPR_READ_BLOCK_BYTES): its inputs of a few KiB then cross blocks, and a
/// fresh 32 MB buffer per input under ASan cost 30 ms of page faults.
#ifndef PBPR_READ_BLOCK_BYTES
#define PBPR_READ_BLOCK_BYTES (std::size_t(32) << 20)
#endif
inline constexpr std::size_t kReadBlockBytes = PBPR_READ_BLOCK_BYTES;

/// An uninitialised buffer for blocks: read() fills it, so zeroing it first
/// (as std::vector does) would only add a pass over 32 MB.
class BlockBuffer {
 public:
  explicit BlockBuffer(std::size_t bytes) : data_(new char[bytes]), size_(bytes) {
    adviseHugePages(data_.get(), bytes);
  }
  char* data() { return data_.get(); }
  std::size_t size() const { return size_; }

 private:
  std::unique_ptr<char[]> data_;
  std::size_t size_;
};

class BlockFile {
 public:
  /// Opens `path` and positions it at `offset`; throws pbpr::Error naming the file.
  BlockFile(const std::string& path, std::uint64_t offset);
  ~BlockFile();
  BlockFile(const BlockFile&) = delete;
  BlockFile& operator=(const BlockFile&) = delete;

  /// Reads up to `n` bytes into `dst`; fewer only at the end of the file.
  /// Throws pbpr::Error naming the file and the offset on a read error.
  std::size_t read(char* dst, std::size_t n);
  /// Reads exactly `n` bytes, else throws pbpr::Error naming the file, the
  /// offset the body should reach and where the file ends.
  void readExactly(char* dst, std::size_t n);

  std::uint64_t position() const { return position_; }

 private:
  std::string path_;
  int fd_ = -1;
  std::uint64_t position_ = 0;
};

}  // namespace pbpr::sys
