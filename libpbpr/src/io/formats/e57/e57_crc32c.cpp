// CRC-32C (Castagnoli, reflected polynomial 0x82F63B78), the checksum that
// ends every E57 page. Where the CPU has SSE4.2 its crc32 instruction
// takes 8 bytes a step, in three lanes; elsewhere a 256-entry table takes
// one.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "io/formats/e57/e57_file.h"
#include "io/formats/e57/e57_pages.h"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <nmmintrin.h>
#define PBPR_E57_CRC_SSE42 1
#endif

namespace pbpr::io::e57 {
namespace {

constexpr std::uint32_t kPolynomial = 0x82F63B78u;

constexpr std::array<std::uint32_t, 256> makeTable() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t crc = i;
    for (int bit = 0; bit < 8; ++bit) crc = (crc >> 1) ^ ((crc & 1u) ? kPolynomial : 0u);
    table[i] = crc;
  }
  return table;
}

constexpr std::array<std::uint32_t, 256> kTable = makeTable();

std::uint32_t crcByTable(const std::uint8_t* p, std::size_t bytes) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < bytes; ++i) crc = kTable[(crc ^ p[i]) & 0xFFu] ^ (crc >> 8);
  return crc ^ 0xFFFFFFFFu;
}

// The CRC register after `bytes` zero bytes more: linear in the register,
// so four tables of 256 (one a byte of the register) give it at once.
struct ZeroShift {
  std::array<std::array<std::uint32_t, 256>, 4> byByte{};

  explicit ZeroShift(std::size_t bytes) {
    std::uint32_t basis[32];
    for (int bit = 0; bit < 32; ++bit) {
      std::uint32_t crc = std::uint32_t{1} << bit;
      for (std::size_t i = 0; i < bytes; ++i) crc = kTable[crc & 0xFFu] ^ (crc >> 8);
      basis[bit] = crc;
    }
    for (int b = 0; b < 4; ++b)
      for (std::uint32_t v = 0; v < 256; ++v) {
        std::uint32_t out = 0;
        for (int bit = 0; bit < 8; ++bit)
          if (v & (1u << bit)) out ^= basis[8 * b + bit];
        byByte[b][v] = out;
      }
  }
  std::uint32_t operator()(std::uint32_t crc) const {
    return byByte[0][crc & 0xFFu] ^ byByte[1][(crc >> 8) & 0xFFu] ^ byByte[2][(crc >> 16) & 0xFFu] ^
           byByte[3][crc >> 24];
  }
};

#ifdef PBPR_E57_CRC_SSE42
// One crc32 instruction waits for the last (3 cycles), so three lanes of
// 336 bytes run side by side and are joined by shifting the first two
// over the zero bytes of the lanes after them: a page's 1020 bytes take a
// third of the time.
constexpr std::size_t kLaneBytes = 336;

__attribute__((target("sse4.2"))) std::uint32_t crcByInstruction(const std::uint8_t* p,
                                                                 std::size_t bytes) {
  std::uint64_t crc = 0xFFFFFFFFu;
  std::size_t i = 0;
  if (bytes >= 3 * kLaneBytes) {
    static const ZeroShift overOne(kLaneBytes), overTwo(2 * kLaneBytes);
    std::uint64_t b = 0, c = 0;
    for (; i < kLaneBytes; i += 8) {
      std::uint64_t wa, wb, wc;
      std::memcpy(&wa, p + i, 8);
      std::memcpy(&wb, p + kLaneBytes + i, 8);
      std::memcpy(&wc, p + 2 * kLaneBytes + i, 8);
      crc = _mm_crc32_u64(crc, wa);
      b = _mm_crc32_u64(b, wb);
      c = _mm_crc32_u64(c, wc);
    }
    crc = overTwo(static_cast<std::uint32_t>(crc)) ^ overOne(static_cast<std::uint32_t>(b)) ^
          static_cast<std::uint32_t>(c);
    i = 3 * kLaneBytes;
  }
  for (; i + 8 <= bytes; i += 8) {
    std::uint64_t word;
    std::memcpy(&word, p + i, 8);
    crc = _mm_crc32_u64(crc, word);
  }
  auto crc32 = static_cast<std::uint32_t>(crc);
  for (; i < bytes; ++i) crc32 = _mm_crc32_u8(crc32, p[i]);
  return crc32 ^ 0xFFFFFFFFu;
}

bool cpuHasSse42() {
  static const bool has = __builtin_cpu_supports("sse4.2");
  return has;
}
#endif

}  // namespace

std::uint32_t crc32cByTable(const void* data, std::size_t bytes) {
  return crcByTable(static_cast<const std::uint8_t*>(data), bytes);
}

std::uint32_t crc32c(const void* data, std::size_t bytes) {
  const auto* p = static_cast<const std::uint8_t*>(data);
#ifdef PBPR_E57_CRC_SSE42
  if (cpuHasSse42()) return crcByInstruction(p, bytes);
#endif
  return crcByTable(p, bytes);
}

}  // namespace pbpr::io::e57
