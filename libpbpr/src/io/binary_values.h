#pragma once
// Scalars in a file's byte order, for the fast readers: one type tag for
// the PLY and PCD field types, loads that swap bytes when the file's order
// is not the machine's, and the conversions of colour channels to 8 bits.

#include <cmath>
#include <cstdint>
#include <cstring>

namespace pbpr::io {

enum class ValueType : std::uint8_t {
  Int8,
  UInt8,
  Int16,
  UInt16,
  Int32,
  UInt32,
  Int64,
  UInt64,
  Float32,
  Float64
};

inline constexpr bool kHostBigEndian = __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__;

template <typename T, bool Swap>
inline T loadRaw(const char* p) {
  if constexpr (sizeof(T) == 1) {
    T v;
    std::memcpy(&v, p, 1);
    return v;
  } else {
    using Bits =
        std::conditional_t<sizeof(T) == 2, std::uint16_t,
                           std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>;
    Bits bits;
    std::memcpy(&bits, p, sizeof bits);
    if constexpr (Swap) {
      if constexpr (sizeof(T) == 2) bits = __builtin_bswap16(bits);
      if constexpr (sizeof(T) == 4) bits = __builtin_bswap32(bits);
      if constexpr (sizeof(T) == 8) bits = __builtin_bswap64(bits);
    }
    T v;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }
}

/// The value at `p` as a double (exact for every type but 64-bit integers
/// beyond 2^53, as PCL's path reads them too).
template <bool Swap>
inline double loadAsDouble(const char* p, ValueType t) {
  switch (t) {
    case ValueType::Int8: return loadRaw<std::int8_t, Swap>(p);
    case ValueType::UInt8: return loadRaw<std::uint8_t, Swap>(p);
    case ValueType::Int16: return loadRaw<std::int16_t, Swap>(p);
    case ValueType::UInt16: return loadRaw<std::uint16_t, Swap>(p);
    case ValueType::Int32: return loadRaw<std::int32_t, Swap>(p);
    case ValueType::UInt32: return loadRaw<std::uint32_t, Swap>(p);
    case ValueType::Int64: return static_cast<double>(loadRaw<std::int64_t, Swap>(p));
    case ValueType::UInt64: return static_cast<double>(loadRaw<std::uint64_t, Swap>(p));
    case ValueType::Float32: return loadRaw<float, Swap>(p);
    case ValueType::Float64: return loadRaw<double, Swap>(p);
  }
  return 0.0;
}

/// How a file stores a colour channel, and its conversion to 0..255.
enum class ChannelKind : std::uint8_t { None, UInt8, UInt16, UnitFloat };

inline std::uint8_t channelTo8Bit(double v, ChannelKind kind) {
  switch (kind) {
    case ChannelKind::UInt8: return static_cast<std::uint8_t>(v);
    // 0..65535 onto 0..255, rounded: 65535 -> 255, 32896 -> 128.
    case ChannelKind::UInt16:
      return static_cast<std::uint8_t>((static_cast<std::uint32_t>(v) * 255u + 32767u) / 65535u);
    case ChannelKind::UnitFloat:
      if (!(v > 0.0)) return 0;  // also NaN
      return v >= 1.0 ? 255 : static_cast<std::uint8_t>(std::lround(v * 255.0));
    case ChannelKind::None: break;
  }
  return 0;
}

}  // namespace pbpr::io
