#include "e57_paged.h"

#include <algorithm>
#include <array>
#include <istream>
#include <stdexcept>

#include "e57_writer.h"

namespace pbpr::test {

std::uint32_t e57Crc32c(const void* data, std::size_t bytes) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? (c >> 1) ^ 0x82F63B78u : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  const auto* p = static_cast<const unsigned char*>(data);
  std::uint32_t crc = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < bytes; ++i) crc = table[(crc ^ p[i]) & 0xffu] ^ (crc >> 8);
  return crc ^ 0xFFFFFFFFu;
}

namespace e57_detail {

void sealPage(char* page) {
  const std::uint32_t crc = e57Crc32c(page, kPagePayload);
  for (int i = 0; i < 4; ++i) page[kPagePayload + i] = static_cast<char>(crc >> (24 - 8 * i));
}

PagedWriter::PagedWriter(std::iostream& io) : io_(io), page_(kPageSize, '\0') {}

void PagedWriter::write(const void* data, std::size_t bytes) {
  const auto* p = static_cast<const char*>(data);
  while (bytes > 0) {
    const std::size_t at = position_ % kPagePayload;
    const std::size_t n = std::min<std::size_t>(bytes, kPagePayload - at);
    std::copy(p, p + n, page_.begin() + static_cast<std::ptrdiff_t>(at));
    position_ += n;
    p += n;
    bytes -= n;
    if (position_ % kPagePayload == 0) flushPage();
  }
}

void PagedWriter::zeros(std::size_t bytes) {
  const std::string block(std::min<std::size_t>(bytes, 4096), '\0');
  while (bytes > 0) {
    const std::size_t n = std::min(bytes, block.size());
    write(block.data(), n);
    bytes -= n;
  }
}

void PagedWriter::alignTo(std::uint64_t alignment) {
  const std::uint64_t rest = position_ % alignment;
  if (rest != 0) zeros(static_cast<std::size_t>(alignment - rest));
}

// Writes the page being filled; the page after it starts zeroed.
void PagedWriter::flushPage() {
  const std::uint64_t page = (position_ - 1) / kPagePayload;
  sealPage(page_.data());
  io_.seekp(static_cast<std::streamoff>(page * kPageSize));
  io_.write(page_.data(), static_cast<std::streamsize>(kPageSize));
  if (!io_) throw std::runtime_error("e57_writer: cannot write page " + std::to_string(page));
  std::fill(page_.begin(), page_.end(), '\0');
}

void PagedWriter::patchSealedPage(std::uint64_t page, std::size_t at, const char* data,
                                  std::size_t bytes) {
  std::vector<char> sealed(kPageSize);
  io_.seekg(static_cast<std::streamoff>(page * kPageSize));
  io_.read(sealed.data(), static_cast<std::streamsize>(kPageSize));
  if (!io_) throw std::runtime_error("e57_writer: cannot read back page " + std::to_string(page));
  std::copy(data, data + bytes, sealed.begin() + static_cast<std::ptrdiff_t>(at));
  sealPage(sealed.data());
  io_.seekp(static_cast<std::streamoff>(page * kPageSize));
  io_.write(sealed.data(), static_cast<std::streamsize>(kPageSize));
  if (!io_) throw std::runtime_error("e57_writer: cannot rewrite page " + std::to_string(page));
}

void PagedWriter::patch(std::uint64_t logical, const void* data, std::size_t bytes) {
  if (logical + bytes > position_) throw std::logic_error("e57_writer: patch past the end");
  const auto* p = static_cast<const char*>(data);
  const std::uint64_t openPage = position_ / kPagePayload;
  while (bytes > 0) {
    const std::uint64_t page = logical / kPagePayload;
    const std::size_t at = logical % kPagePayload;
    const std::size_t n = std::min<std::size_t>(bytes, kPagePayload - at);
    if (page == openPage) {
      std::copy(p, p + n, page_.begin() + static_cast<std::ptrdiff_t>(at));
    } else {
      patchSealedPage(page, at, p, n);
    }
    logical += n;
    p += n;
    bytes -= n;
  }
}

std::uint64_t PagedWriter::finish() {
  if (position_ % kPagePayload != 0) {
    const std::uint64_t page = position_ / kPagePayload;
    sealPage(page_.data());
    io_.seekp(static_cast<std::streamoff>(page * kPageSize));
    io_.write(page_.data(), static_cast<std::streamsize>(kPageSize));
    if (!io_) throw std::runtime_error("e57_writer: cannot write the last page");
  }
  io_.flush();
  return (position_ + kPagePayload - 1) / kPagePayload * kPageSize;
}

}  // namespace e57_detail
}  // namespace pbpr::test
