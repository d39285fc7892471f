#pragma once
// The paged layer of an E57 file: 1024-byte pages whose last 4 bytes are
// the big-endian CRC-32C of the first 1020, so that a logical byte stream
// (the XML section, a compressed-vector section) skips 4 bytes a page.
// Every page is CRC-checked the first time it is read and marked checked,
// so a page read again (a section header, then its packets) is not
// checked twice. Reads are pread()s on one descriptor: safe from several
// threads at once.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "io/formats/e57/e57_file.h"

namespace pbpr::io::e57 {

inline constexpr std::uint64_t kPageBytes = 1024;
inline constexpr std::uint64_t kPagePayload = 1020;  ///< logical bytes a page

/// CRC-32C by the 256-entry table, whatever the CPU (crc32c picks the
/// instruction where there is one; the tests compare the two).
std::uint32_t crc32cByTable(const void* data, std::size_t bytes);

/// The logical offset of a physical one; throws (naming `path` and `what`)
/// when the physical offset falls on a page's CRC bytes.
std::uint64_t logicalOffset(const std::string& path, std::uint64_t physical, const char* what);
inline std::uint64_t physicalOffset(std::uint64_t logical) {
  return logical / kPagePayload * kPageBytes + logical % kPagePayload;
}

class PagedFile {
 public:
  /// Opens `path` and reads its header from page 0 (CRC-checked): the
  /// signature, version 1, 1024-byte pages, a physical length that is a
  /// whole number of pages and not longer than the file.
  explicit PagedFile(const std::string& path);
  ~PagedFile();
  PagedFile(const PagedFile&) = delete;
  PagedFile& operator=(const PagedFile&) = delete;

  const std::string& path() const { return path_; }
  const Header& header() const { return header_; }
  std::uint64_t pageCount() const { return pageCount_; }
  /// Logical bytes in the file (1020 a page).
  std::uint64_t logicalLength() const { return pageCount_ * kPagePayload; }

  /// Reads pages [firstPage, firstPage + count) into `out` (room for
  /// count * 1024 bytes), checks each page's CRC (once per page over the
  /// file's life) and leaves their count * 1020 logical bytes at `out`.
  void readPages(std::uint64_t firstPage, std::uint64_t count, std::uint8_t* out) const;

  /// Reads `bytes` logical bytes from logical offset `logical` into `out`.
  /// Throws when the range passes the file's end (naming `what`).
  void readLogicalRange(std::uint64_t logical, void* out, std::size_t bytes,
                        const char* what) const;

 private:
  void checkPage(std::uint64_t page, const std::uint8_t* bytes) const;
  void readHeader();

  std::string path_;
  int fd_ = -1;
  Header header_;
  std::uint64_t pageCount_ = 0;
  std::unique_ptr<std::atomic<std::uint8_t>[]> checked_;  // 1: the page's CRC matched
};

}  // namespace pbpr::io::e57
