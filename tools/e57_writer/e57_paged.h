#pragma once
// The paged layer under the E57 writer: logical bytes written in order into
// 1024-byte pages whose last 4 bytes are the CRC-32C of the other 1020, and
// patched afterwards where a header's numbers are known only at the end.

#include <cstdint>
#include <cstring>
#include <iosfwd>
#include <string>
#include <vector>

namespace pbpr::test::e57_detail {

inline constexpr std::uint64_t kPageSize = 1024;
inline constexpr std::uint64_t kPagePayload = 1020;

inline std::uint64_t physicalOffset(std::uint64_t logical) {
  return logical / kPagePayload * kPageSize + logical % kPagePayload;
}
inline std::uint64_t logicalOffset(std::uint64_t physical) {
  return physical / kPageSize * kPagePayload + physical % kPageSize;
}

/// Writes a page's CRC into its last 4 bytes.
void sealPage(char* page);

class PagedWriter {
 public:
  /// `io` must be open for reading and writing, positioned anywhere.
  explicit PagedWriter(std::iostream& io);

  std::uint64_t logicalPosition() const { return position_; }
  void write(const void* data, std::size_t bytes);
  void write(const std::string& bytes) { write(bytes.data(), bytes.size()); }
  void zeros(std::size_t bytes);
  void alignTo(std::uint64_t alignment);
  /// Overwrites bytes already written (sealed pages are read back, patched
  /// and sealed again).
  void patch(std::uint64_t logical, const void* data, std::size_t bytes);
  /// Seals the last page (zero-filled); returns the file's physical length.
  std::uint64_t finish();

 private:
  void flushPage();
  void patchSealedPage(std::uint64_t page, std::size_t at, const char* data, std::size_t bytes);

  std::iostream& io_;
  std::vector<char> page_;
  std::uint64_t position_ = 0;
};

/// Appends a number's bytes as they lie in memory: little-endian, as E57
/// stores them (the hosts this builds on are little-endian).
template <typename T>
void putLe(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));
}

}  // namespace pbpr::test::e57_detail
