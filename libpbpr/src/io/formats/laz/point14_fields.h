#pragma once
// What the point14 family's decoder and encoder share: the fields of a LAS
// 1.4 point record (formats 6-10) unpacked from its 30 bytes and packed
// back, and the context tables and constants LASzip's coder chooses models
// by.

#include <cstdint>
#include <cstring>

#include "io/formats/laz/record_bytes.h"

namespace pbpr::io::laz::point14 {

/// Bytes of each point14-family item in a record.
constexpr std::uint16_t kPointBytes = 30;
constexpr std::uint16_t kRgbBytes = 6;
constexpr std::uint16_t kRgbNirBytes = 8;
constexpr std::uint16_t kWavepacketBytes = 29;

/// The point14 item's layers, in the order of their byte counts in a chunk.
enum Layer : int {
  kXy = 0,  ///< channel, returns, X and Y (always read)
  kZ,
  kClassification,
  kFlags,
  kIntensity,
  kScanAngle,
  kUserData,
  kPointSource,
  kGpsTime,
  kLayerCount
};

/// One format 6-10 record's first 30 bytes, field by field.
struct Fields {
  std::int32_t x = 0, y = 0, z = 0;
  std::uint16_t intensity = 0;
  std::uint8_t returnNumber = 0;     ///< 4 bits
  std::uint8_t numberOfReturns = 0;  ///< 4 bits
  std::uint8_t classFlags = 0;       ///< 4 bits
  std::uint8_t channel = 0;          ///< scanner channel, 2 bits
  std::uint8_t scanDirection = 0;    ///< 1 bit
  std::uint8_t edgeOfFlightLine = 0;
  std::uint8_t classification = 0;
  std::uint8_t userData = 0;
  std::int16_t scanAngle = 0;
  std::uint16_t pointSource = 0;
  std::uint64_t gpsTime = 0;    ///< the double's bits
  bool gpsTimeChanged = false;  ///< coder state: this point's GPS time differed from the last

  /// The flags symbol LASzip codes: edge << 5 | direction << 4 | class flags.
  std::uint32_t flagsSymbol() const {
    return (std::uint32_t(edgeOfFlightLine) << 5) | (std::uint32_t(scanDirection) << 4) |
           classFlags;
  }
  void setFlagsSymbol(std::uint32_t s) {
    edgeOfFlightLine = (s >> 5) & 1;
    scanDirection = (s >> 4) & 1;
    classFlags = s & 0x0f;
  }
};

template <class T>
inline T loadLe(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
template <class T>
inline void storeLe(std::uint8_t* p, T v) {
  std::memcpy(p, &v, sizeof v);
}

inline Fields unpack(const std::uint8_t* r) {
  Fields f;
  f.x = loadLe<std::int32_t>(r);
  f.y = loadLe<std::int32_t>(r + 4);
  f.z = loadLe<std::int32_t>(r + 8);
  f.intensity = loadLe<std::uint16_t>(r + 12);
  f.returnNumber = r[14] & 0x0f;
  f.numberOfReturns = r[14] >> 4;
  f.classFlags = r[15] & 0x0f;
  f.channel = (r[15] >> 4) & 3;
  f.scanDirection = (r[15] >> 6) & 1;
  f.edgeOfFlightLine = r[15] >> 7;
  f.classification = r[16];
  f.userData = r[17];
  f.scanAngle = loadLe<std::int16_t>(r + 18);
  f.pointSource = loadLe<std::uint16_t>(r + 20);
  f.gpsTime = loadLe<std::uint64_t>(r + 22);
  return f;
}

inline void pack(const Fields& f, std::uint8_t* r) {
  storeLe(r, f.x);
  storeLe(r + 4, f.y);
  storeLe(r + 8, f.z);
  storeLe(r + 12, f.intensity);
  r[14] = std::uint8_t(f.returnNumber | (f.numberOfReturns << 4));
  r[15] = std::uint8_t(f.classFlags | (f.channel << 4) | (f.scanDirection << 6) |
                       (f.edgeOfFlightLine << 7));
  r[16] = f.classification;
  r[17] = f.userData;
  storeLe(r + 18, f.scanAngle);
  storeLe(r + 20, f.pointSource);
  storeLe(r + 22, f.gpsTime);
}

/// Where the GPS time lies in a point14 record.
constexpr int kGpsTimeOffset = 22;

/// The (number of returns, return number) -> context maps of LASzip's
/// point14 coder: 6 contexts for X and Y, 8 return levels for Z. They also
/// give contexts to the combinations the specification does not allow
/// (numbering from 0, return number above the count) that files contain.
extern const std::uint8_t kReturnMap6[16][16];
extern const std::uint8_t kReturnLevel8[16][16];

/// GPS time coding: multipliers of the last difference up to kGpsMulti are
/// coded directly, negative ones down to kGpsMultiMinus, then the escapes
/// (a full 64-bit time; a switch to one of the other three sequences).
constexpr std::int32_t kGpsMulti = 500;
constexpr std::int32_t kGpsMultiMinus = -10;
constexpr std::int32_t kGpsMultiCodeFull = kGpsMulti - kGpsMultiMinus + 1;
constexpr std::uint32_t kGpsMultiSymbols = kGpsMulti - kGpsMultiMinus + 5;

/// LASzip's I32_QUANTIZE: a float rounded half away from zero to int32
/// (out of range: the reference's x86 result, see truncateToInt32).
inline std::int32_t quantize(float f) {
  return truncateToInt32(f >= 0.0f ? f + 0.5f : f - 0.5f);
}

}  // namespace pbpr::io::laz::point14
