// The paged layer of an E57 file (e57_pages.h).
#include "io/formats/e57/e57_pages.h"

#include <fcntl.h>
#include <pbpr/error.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <vector>

namespace pbpr::io::e57 {
namespace {

std::uint32_t readU32(const std::uint8_t* p) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

std::uint64_t readU64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

std::string hex32(std::uint32_t v) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%08x", v);
  return text;
}

}  // namespace

std::uint64_t logicalOffset(const std::string& path, std::uint64_t physical, const char* what) {
  const std::uint64_t inPage = physical % kPageBytes;
  if (inPage >= kPagePayload)
    throw Error(path + ": " + what + " is at byte " + std::to_string(physical) + ", inside page " +
                std::to_string(physical / kPageBytes) + "'s CRC: the offset is damaged");
  return physical / kPageBytes * kPagePayload + inPage;
}

PagedFile::PagedFile(const std::string& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) throw Error(path + ": cannot open for reading: " + std::strerror(errno));
  try {
    readHeader();
  } catch (...) {
    ::close(fd_);
    throw;
  }
}

PagedFile::~PagedFile() {
  if (fd_ >= 0) ::close(fd_);
}

void PagedFile::readHeader() {
  struct stat info {};
  if (::fstat(fd_, &info) != 0) throw Error(path_ + ": cannot read its size");
  const auto fileBytes = static_cast<std::uint64_t>(info.st_size);
  if (fileBytes < kPageBytes)
    throw Error(path_ + ": " + std::to_string(fileBytes) +
                " bytes, shorter than one 1024-byte E57 page: not an E57 file, or truncated");
  std::uint8_t page[kPageBytes];
  if (::pread(fd_, page, kPageBytes, 0) != static_cast<ssize_t>(kPageBytes))
    throw Error(path_ + ": cannot read its first page");
  if (std::memcmp(page, "ASTM-E57", 8) != 0)
    throw Error(path_ + ": does not start with 'ASTM-E57': not an E57 file");
  header_.major = readU32(page + 8);
  header_.minor = readU32(page + 12);
  header_.physicalLength = readU64(page + 16);
  header_.xmlPhysicalOffset = readU64(page + 24);
  header_.xmlLogicalLength = readU64(page + 32);
  header_.pageSize = readU64(page + 40);
  pageCount_ = 1;
  checked_ = std::make_unique<std::atomic<std::uint8_t>[]>(1);
  checkPage(0, page);
  if (header_.major != 1)
    throw Error(path_ + ": E57 version " + std::to_string(header_.major) + "." +
                std::to_string(header_.minor) + ", not 1.x: cannot read it");
  if (header_.pageSize != kPageBytes)
    throw Error(path_ + ": its header gives pages of " + std::to_string(header_.pageSize) +
                " bytes; E57 pages are 1024 bytes: the header is damaged");
  if (header_.physicalLength % kPageBytes != 0 || header_.physicalLength == 0)
    throw Error(path_ + ": its header gives a length of " + std::to_string(header_.physicalLength) +
                " bytes, not a whole number of 1024-byte pages: the header is damaged");
  if (header_.physicalLength > fileBytes)
    throw Error(path_ + ": its header gives a length of " + std::to_string(header_.physicalLength) +
                " bytes but the file has " + std::to_string(fileBytes) + ": the file is truncated");
  pageCount_ = header_.physicalLength / kPageBytes;
  checked_ = std::make_unique<std::atomic<std::uint8_t>[]>(pageCount_);
  checked_[0].store(1, std::memory_order_relaxed);
}

void PagedFile::checkPage(std::uint64_t page, const std::uint8_t* bytes) const {
  if (checked_[page].load(std::memory_order_relaxed) != 0) return;
  const std::uint32_t computed = crc32c(bytes, kPagePayload);
  const std::uint8_t* c = bytes + kPagePayload;
  const std::uint32_t stored = (std::uint32_t{c[0]} << 24) | (std::uint32_t{c[1]} << 16) |
                               (std::uint32_t{c[2]} << 8) | std::uint32_t{c[3]};
  if (computed != stored)
    throw Error(path_ + ": page " + std::to_string(page) + " (bytes " +
                std::to_string(page * kPageBytes) + ".." +
                std::to_string(page * kPageBytes + kPageBytes - 1) +
                ") fails its CRC-32C check (stored " + hex32(stored) + ", computed " +
                hex32(computed) + "): the file is damaged");
  checked_[page].store(1, std::memory_order_relaxed);
}

void PagedFile::readPages(std::uint64_t firstPage, std::uint64_t count, std::uint8_t* out) const {
  if (firstPage > pageCount_ || count > pageCount_ - firstPage)
    throw Error(path_ + ": pages " + std::to_string(firstPage) + ".." +
                std::to_string(firstPage + count - 1) + " are past the file's end (" +
                std::to_string(pageCount_) + " pages)");
  const std::uint64_t bytes = count * kPageBytes;
  std::uint64_t done = 0;
  while (done < bytes) {
    const ssize_t got =
        ::pread(fd_, out + done, bytes - done, static_cast<off_t>(firstPage * kPageBytes + done));
    if (got <= 0)
      throw Error(path_ + ": cannot read page " + std::to_string(firstPage + done / kPageBytes) +
                  ": " + (got < 0 ? std::strerror(errno) : "unexpected end of file"));
    done += static_cast<std::uint64_t>(got);
  }
  for (std::uint64_t i = 0; i < count; ++i) {
    checkPage(firstPage + i, out + i * kPageBytes);
    // Each page's payload moves down over the CRCs before it (i = 0 stays).
    if (i > 0) std::memmove(out + i * kPagePayload, out + i * kPageBytes, kPagePayload);
  }
}

void PagedFile::readLogicalRange(std::uint64_t logical, void* out, std::size_t bytes,
                                 const char* what) const {
  if (logical > logicalLength() || bytes > logicalLength() - logical)
    throw Error(path_ + ": " + what + " (" + std::to_string(bytes) + " bytes at logical byte " +
                std::to_string(logical) + ") runs past the file's end (" +
                std::to_string(logicalLength()) + " logical bytes)");
  // Whole pages, up to 256 a read, their logical bytes copied out.
  constexpr std::uint64_t kPagesPerRead = 256;
  auto* dest = static_cast<std::uint8_t*>(out);
  std::vector<std::uint8_t> pages;
  while (bytes > 0) {
    const std::uint64_t first = logical / kPagePayload;
    const std::uint64_t inPage = logical % kPagePayload;
    const std::uint64_t count =
        std::min(kPagesPerRead, (inPage + bytes + kPagePayload - 1) / kPagePayload);
    pages.resize(count * kPageBytes);
    readPages(first, count, pages.data());
    const auto take =
        static_cast<std::size_t>(std::min<std::uint64_t>(count * kPagePayload - inPage, bytes));
    std::memcpy(dest, pages.data() + inPage, take);
    dest += take;
    bytes -= take;
    logical += take;
  }
}

}  // namespace pbpr::io::e57
