#pragma once
// Little helpers of the item coders: little-endian fields of a record (the
// host is little-endian, as the LAS reader assumes), int32 arithmetic that
// wraps as the reference's does, and the reference's float-to-int rounding.

#include <cstdint>
#include <cstring>

namespace pbpr::io::laz {

inline std::uint16_t loadU16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
inline void storeU16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
inline std::uint32_t loadU32(const std::uint8_t* p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}
inline std::int32_t loadI32(const std::uint8_t* p) {
  std::int32_t v;
  std::memcpy(&v, p, 4);
  return v;
}
inline void storeU32(std::uint8_t* p, std::uint32_t v) {
  std::memcpy(p, &v, 4);
}
inline void storeI32(std::uint8_t* p, std::int32_t v) {
  std::memcpy(p, &v, 4);
}
inline std::uint64_t loadU64(const std::uint8_t* p) {
  std::uint64_t v;
  std::memcpy(&v, p, 8);
  return v;
}
inline void storeU64(std::uint8_t* p, std::uint64_t v) {
  std::memcpy(p, &v, 8);
}

inline std::int32_t wrappingAdd(std::int32_t a, std::int32_t b) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(a) + static_cast<std::uint32_t>(b));
}
inline std::int32_t wrappingSub(std::int32_t a, std::int32_t b) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(a) - static_cast<std::uint32_t>(b));
}
inline std::int32_t wrappingMul(std::int32_t a, std::int32_t b) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(a) * static_cast<std::uint32_t>(b));
}
/// `time` plus a signed difference, wrapping.
inline std::uint64_t addDifference(std::uint64_t value, std::int32_t diff) {
  return value + static_cast<std::uint64_t>(static_cast<std::int64_t>(diff));
}

/// float to int32 by truncation, as the reference's cast compiles on x86:
/// a value outside int32's range (or NaN) gives INT32_MIN.
inline std::int32_t truncateToInt32(float f) {
  if (!(f < 2147483648.0f) || f < -2147483648.0f) return INT32_MIN;
  return static_cast<std::int32_t>(f);
}

}  // namespace pbpr::io::laz
