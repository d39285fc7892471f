// The point10 family's items, version 1 (LASzip 1.x), and wavepacket13,
// which has only version 1.

#include <algorithm>

#include "io/formats/laz/laz_codec.h"
#include "io/formats/laz/point10_coders.h"
#include "io/formats/laz/record_bytes.h"

namespace pbpr::io::laz {
namespace {

// The median of three as the reference picks it (ties resolved its way).
std::int32_t medianOf3(const std::array<std::int32_t, 3>& d) {
  if (d[0] < d[1]) {
    if (d[1] < d[2]) return d[1];
    if (d[0] < d[2]) return d[2];
    return d[0];
  }
  if (d[0] < d[2]) return d[0];
  if (d[1] < d[2]) return d[2];
  return d[1];
}

}  // namespace

Point10V1::Point10V1(const std::uint8_t* first) {
  last_.load(first);
}

std::int32_t Point10V1::medianX() const {
  return medianOf3(lastXDiff_);
}
std::int32_t Point10V1::medianY() const {
  return medianOf3(lastYDiff_);
}

void Point10V1::remember(std::int32_t dx, std::int32_t dy) {
  lastXDiff_[nextDiff_] = dx;
  lastYDiff_[nextDiff_] = dy;
  nextDiff_ = nextDiff_ == 2 ? 0 : nextDiff_ + 1;
}

// Coordinates first, then which other fields changed.
void Point10V1::decode(ArithmeticDecoder& dec, std::uint8_t* item) {
  const std::int32_t dx = dx_.decompress(dec, medianX());
  std::uint32_t k = dx_.k();
  const std::int32_t dy = dy_.decompress(dec, medianY(), std::min(k, 19u));
  k = (k + dy_.k()) / 2;
  last_.x = wrappingAdd(last_.x, dx);
  last_.y = wrappingAdd(last_.y, dy);
  last_.z = z_.decompress(dec, last_.z, std::min(k, 19u));
  const std::uint32_t changed = dec.decodeSymbol(changedValues_);
  if (changed != 0) decodeChangedFields(dec, changed, k);
  remember(dx, dy);
  last_.store(item);
}

void Point10V1::decodeChangedFields(ArithmeticDecoder& dec, std::uint32_t changed,
                                    std::uint32_t k) {
  if (changed & 32) {
    last_.intensity = static_cast<std::uint16_t>(intensity_.decompress(dec, last_.intensity));
  }
  if (changed & 16) {
    last_.returnByte = static_cast<std::uint8_t>(dec.decodeSymbol(returnByte_[last_.returnByte]));
  }
  if (changed & 8) {
    last_.classification =
        static_cast<std::uint8_t>(dec.decodeSymbol(classification_[last_.classification]));
  }
  if (changed & 4) {
    last_.scanAngle = static_cast<std::uint8_t>(scanAngle_.decompress(dec, last_.scanAngle, k < 3));
  }
  if (changed & 2) {
    last_.userData = static_cast<std::uint8_t>(dec.decodeSymbol(userData_[last_.userData]));
  }
  if (changed & 1) {
    last_.pointSource = static_cast<std::uint16_t>(pointSource_.decompress(dec, last_.pointSource));
  }
}

void Point10V1::encode(ArithmeticEncoder& enc, const std::uint8_t* item) {
  Point10Fields p;
  p.load(item);
  const std::int32_t dx = wrappingSub(p.x, last_.x);
  const std::int32_t dy = wrappingSub(p.y, last_.y);
  dx_.compress(enc, medianX(), dx);
  std::uint32_t k = dx_.k();
  dy_.compress(enc, medianY(), dy, std::min(k, 19u));
  k = (k + dy_.k()) / 2;
  z_.compress(enc, last_.z, p.z, std::min(k, 19u));
  const std::uint32_t changed = (std::uint32_t{last_.intensity != p.intensity} << 5) |
                                (std::uint32_t{last_.returnByte != p.returnByte} << 4) |
                                (std::uint32_t{last_.classification != p.classification} << 3) |
                                (std::uint32_t{last_.scanAngle != p.scanAngle} << 2) |
                                (std::uint32_t{last_.userData != p.userData} << 1) |
                                std::uint32_t{last_.pointSource != p.pointSource};
  enc.encodeSymbol(changedValues_, changed);
  if (changed & 32) intensity_.compress(enc, last_.intensity, p.intensity);
  if (changed & 16) enc.encodeSymbol(returnByte_[last_.returnByte], p.returnByte);
  if (changed & 8) enc.encodeSymbol(classification_[last_.classification], p.classification);
  if (changed & 4) scanAngle_.compress(enc, last_.scanAngle, p.scanAngle, k < 3);
  if (changed & 2) enc.encodeSymbol(userData_[last_.userData], p.userData);
  if (changed & 1) pointSource_.compress(enc, last_.pointSource, p.pointSource);
  remember(dx, dy);
  last_ = p;
}

// gpstime11 version 1: one sequence; multipliers 0 to 509 of the last
// difference, 510 a raw time, 511 unchanged.
namespace {
constexpr std::int32_t kV1MultiExtreme = 509;
constexpr std::uint32_t kV1MultiRaw = 510;
constexpr std::uint32_t kV1MultiUnchanged = 511;
}  // namespace

GpsTime11V1::GpsTime11V1(const std::uint8_t* first) : lastTime_(loadU64(first)) {}

void GpsTime11V1::decode(ArithmeticDecoder& dec, std::uint8_t* item) {
  if (lastDiff_ == 0) {
    const std::uint32_t sym = dec.decodeSymbol(zeroDiff_);
    if (sym == 1) {
      lastDiff_ = time_.decompress(dec, 0, 0);
      lastTime_ = addDifference(lastTime_, lastDiff_);
    } else if (sym == 2) {
      lastTime_ = dec.readInt64();
    }
  } else {
    const std::uint32_t sym = dec.decodeSymbol(multi_);
    if (sym < kV1MultiRaw) {
      decodeMultiple(dec, static_cast<std::int32_t>(sym));
    } else if (sym == kV1MultiRaw) {
      lastTime_ = dec.readInt64();
    }
  }
  storeU64(item, lastTime_);
}

void GpsTime11V1::decodeMultiple(ArithmeticDecoder& dec, std::int32_t multi) {
  std::int32_t diff;
  if (multi == 1) {
    diff = time_.decompress(dec, lastDiff_, 1);
    lastDiff_ = diff;
    extremeCount_ = 0;
  } else if (multi == 0) {
    diff = time_.decompress(dec, lastDiff_ / 4, 2);
    countExtreme(diff);
  } else {
    const std::uint32_t context = multi < 10 ? 3 : multi < 50 ? 4 : 5;
    diff = time_.decompress(dec, wrappingMul(multi, lastDiff_), context);
    if (multi == kV1MultiExtreme) countExtreme(diff);
  }
  lastTime_ = addDifference(lastTime_, diff);
}

void GpsTime11V1::countExtreme(std::int32_t diff) {
  if (++extremeCount_ > 3) {
    lastDiff_ = diff;
    extremeCount_ = 0;
  }
}

void GpsTime11V1::encode(ArithmeticEncoder& enc, const std::uint8_t* item) {
  const std::uint64_t time = loadU64(item);
  SymbolModel& model = lastDiff_ == 0 ? zeroDiff_ : multi_;
  if (time == lastTime_) {
    enc.encodeSymbol(model, lastDiff_ == 0 ? 0 : kV1MultiUnchanged);
    return;
  }
  const auto wide = static_cast<std::int64_t>(time - lastTime_);
  const auto diff = static_cast<std::int32_t>(wide);
  if (wide != diff) {
    enc.encodeSymbol(model, lastDiff_ == 0 ? 2 : kV1MultiRaw);
    enc.writeInt64(time);
  } else if (lastDiff_ == 0) {
    enc.encodeSymbol(zeroDiff_, 1);
    time_.compress(enc, 0, diff, 0);
    lastDiff_ = diff;
  } else {
    encodeMultiple(enc, diff);
  }
  lastTime_ = time;
}

void GpsTime11V1::encodeMultiple(ArithmeticEncoder& enc, std::int32_t diff) {
  std::int32_t multi =
      truncateToInt32(static_cast<float>(diff) / static_cast<float>(lastDiff_) + 0.5f);
  multi = std::clamp(multi, 0, kV1MultiExtreme);
  enc.encodeSymbol(multi_, static_cast<std::uint32_t>(multi));
  if (multi == 1) {
    time_.compress(enc, lastDiff_, diff, 1);
    lastDiff_ = diff;
    extremeCount_ = 0;
  } else if (multi == 0) {
    time_.compress(enc, lastDiff_ / 4, diff, 2);
    countExtreme(diff);
  } else {
    const std::uint32_t context = multi < 10 ? 3 : multi < 50 ? 4 : 5;
    time_.compress(enc, wrappingMul(multi, lastDiff_), diff, context);
    if (multi == kV1MultiExtreme) countExtreme(diff);
  }
}

// rgb12 version 1: each of the six bytes that changed, from its last value.
Rgb12V1::Rgb12V1(const std::uint8_t* first) {
  std::copy(first, first + 6, last_.begin());
}

void Rgb12V1::decode(ArithmeticDecoder& dec, std::uint8_t* item) {
  const std::uint32_t sym = dec.decodeSymbol(byteUsed_);
  for (std::uint32_t b = 0; b < 6; ++b) {
    if (sym & (1u << b)) last_[b] = static_cast<std::uint8_t>(bytes_.decompress(dec, last_[b], b));
  }
  std::copy(last_.begin(), last_.end(), item);
}

void Rgb12V1::encode(ArithmeticEncoder& enc, const std::uint8_t* item) {
  std::uint32_t sym = 0;
  for (std::uint32_t b = 0; b < 6; ++b) sym |= std::uint32_t{last_[b] != item[b]} << b;
  enc.encodeSymbol(byteUsed_, sym);
  for (std::uint32_t b = 0; b < 6; ++b) {
    if (sym & (1u << b)) bytes_.compress(enc, last_[b], item[b], b);
  }
  std::copy(item, item + 6, last_.begin());
}

// Extra bytes version 1: one 8-bit integer compressor, a context per byte.
ByteV1::ByteV1(const std::uint8_t* first, std::size_t count)
    : last_(first, first + count), bytes_(8, static_cast<std::uint32_t>(count)) {}

void ByteV1::decode(ArithmeticDecoder& dec, std::uint8_t* item) {
  for (std::size_t i = 0; i < last_.size(); ++i) {
    last_[i] =
        static_cast<std::uint8_t>(bytes_.decompress(dec, last_[i], static_cast<std::uint32_t>(i)));
    item[i] = last_[i];
  }
}

void ByteV1::encode(ArithmeticEncoder& enc, const std::uint8_t* item) {
  for (std::size_t i = 0; i < last_.size(); ++i) {
    bytes_.compress(enc, last_[i], item[i], static_cast<std::uint32_t>(i));
    last_[i] = item[i];
  }
}

// wavepacket13: the byte of the packet index, then 28 bytes of fields.
void Wavepacket13V1::Fields::load(const std::uint8_t* p) {
  offset = loadU64(p);
  packetSize = loadU32(p + 8);
  returnPoint = loadI32(p + 12);
  x = loadI32(p + 16);
  y = loadI32(p + 20);
  z = loadI32(p + 24);
}

void Wavepacket13V1::Fields::store(std::uint8_t* p) const {
  storeU64(p, offset);
  storeU32(p + 8, packetSize);
  storeI32(p + 12, returnPoint);
  storeI32(p + 16, x);
  storeI32(p + 20, y);
  storeI32(p + 24, z);
}

Wavepacket13V1::Wavepacket13V1(const std::uint8_t* first) {
  last_.load(first + 1);
}

// The offset: the last one (kind 0), right after the last packet (1), the
// last plus a coded difference (2), or raw (3).
void Wavepacket13V1::decode(ArithmeticDecoder& dec, std::uint8_t* item) {
  item[0] = static_cast<std::uint8_t>(dec.decodeSymbol(packetIndex_));
  lastOffsetKind_ = dec.decodeSymbol(offsetKind_[lastOffsetKind_]);
  if (lastOffsetKind_ == 1) {
    last_.offset += last_.packetSize;
  } else if (lastOffsetKind_ == 2) {
    lastOffsetDiff_ = offsetDiff_.decompress(dec, lastOffsetDiff_);
    last_.offset = addDifference(last_.offset, lastOffsetDiff_);
  } else if (lastOffsetKind_ == 3) {
    last_.offset = dec.readInt64();
  }
  last_.packetSize = static_cast<std::uint32_t>(
      packetSize_.decompress(dec, static_cast<std::int32_t>(last_.packetSize)));
  last_.returnPoint = returnPoint_.decompress(dec, last_.returnPoint);
  last_.x = xyz_.decompress(dec, last_.x, 0);
  last_.y = xyz_.decompress(dec, last_.y, 1);
  last_.z = xyz_.decompress(dec, last_.z, 2);
  last_.store(item + 1);
}

void Wavepacket13V1::encode(ArithmeticEncoder& enc, const std::uint8_t* item) {
  enc.encodeSymbol(packetIndex_, item[0]);
  Fields p;
  p.load(item + 1);
  const auto wide = static_cast<std::int64_t>(p.offset - last_.offset);
  const auto diff = static_cast<std::int32_t>(wide);
  std::uint32_t kind = 3;
  if (wide == diff) {
    kind = diff == 0 ? 0 : diff == static_cast<std::int32_t>(last_.packetSize) ? 1 : 2;
  }
  enc.encodeSymbol(offsetKind_[lastOffsetKind_], kind);
  lastOffsetKind_ = kind;
  if (kind == 2) {
    offsetDiff_.compress(enc, lastOffsetDiff_, diff);
    lastOffsetDiff_ = diff;
  } else if (kind == 3) {
    enc.writeInt64(p.offset);
  }
  packetSize_.compress(enc, static_cast<std::int32_t>(last_.packetSize),
                       static_cast<std::int32_t>(p.packetSize));
  returnPoint_.compress(enc, last_.returnPoint, p.returnPoint);
  xyz_.compress(enc, last_.x, p.x, 0);
  xyz_.compress(enc, last_.y, p.y, 1);
  xyz_.compress(enc, last_.z, p.z, 2);
  last_ = p;
}

}  // namespace pbpr::io::laz
