#pragma once
// Scalars in a file's byte order, for the fast readers: one type tag for
// the PLY and PCD field types, loads that swap bytes when the file's order
// is not the machine's, and the conversions of colour channels to 8 bits.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <glm/glm.hpp>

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

/// Bytes of one value of `t`.
inline constexpr std::size_t valueTypeSize(ValueType t) {
  switch (t) {
    case ValueType::Int8:
    case ValueType::UInt8: return 1;
    case ValueType::Int16:
    case ValueType::UInt16: return 2;
    case ValueType::Int32:
    case ValueType::UInt32:
    case ValueType::Float32: return 4;
    case ValueType::Int64:
    case ValueType::UInt64:
    case ValueType::Float64: return 8;
  }
  return 0;
}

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

/// The values of three fields of the point at `point` (a Field has an
/// offset and a type).
template <bool Swap, class Field>
inline glm::dvec3 loadVec3(const char* point, const Field& a, const Field& b, const Field& c) {
  return {loadAsDouble<Swap>(point + a.offset, a.type),
          loadAsDouble<Swap>(point + b.offset, b.type),
          loadAsDouble<Swap>(point + c.offset, c.type)};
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

/// How a channel of type `t` is read: 8- and 16-bit unsigned integers, or
/// floats in 0..1; None for the other types (not a colour channel).
inline constexpr ChannelKind channelKindOf(ValueType t) {
  switch (t) {
    case ValueType::UInt8: return ChannelKind::UInt8;
    case ValueType::UInt16: return ChannelKind::UInt16;
    case ValueType::Float32:
    case ValueType::Float64: return ChannelKind::UnitFloat;
    default: return ChannelKind::None;
  }
}

/// A packed colour word at `p` (PCD's rgb/rgba, PCL's packed PLY colour):
/// 0x00RRGGBB in the machine's order, as float bits or uint32.
inline glm::u8vec3 loadPackedColor(const char* p) {
  std::uint32_t packed = 0;
  std::memcpy(&packed, p, 4);
  return {(packed >> 16) & 0xff, (packed >> 8) & 0xff, packed & 0xff};
}

/// Three colour channels of `kind` of the point at `point`, in 8 bits.
template <bool Swap, class Field>
inline glm::u8vec3 loadChannels(const char* point, const Field& r, const Field& g, const Field& b,
                                ChannelKind kind) {
  const glm::dvec3 v = loadVec3<Swap>(point, r, g, b);
  return {channelTo8Bit(v.x, kind), channelTo8Bit(v.y, kind), channelTo8Bit(v.z, kind)};
}

}  // namespace pbpr::io
