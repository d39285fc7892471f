// The point10 family's items, version 2 (LASzip's default for point formats
// 0-5): point10, gpstime11, rgb12 and extra bytes.

#include <string>

#include "io/formats/laz/laz_codec.h"
#include "io/formats/laz/point10_coders.h"
#include "io/formats/laz/record_bytes.h"

namespace pbpr::io::laz {
namespace {

// Contexts by (number of returns n, return number r): 16 classes for the
// coordinate differences and the intensity, 8 levels for the height. The
// tables cover the combinations of r and n that a well-formed file never
// has, because some files number from 0 or swap the two.
constexpr std::uint8_t kReturnMap[8][8] = {
    {15, 14, 13, 12, 11, 10, 9, 8},  {14, 0, 1, 3, 6, 10, 10, 9},
    {13, 1, 2, 4, 7, 11, 11, 10},    {12, 3, 4, 5, 8, 12, 12, 11},
    {11, 6, 7, 8, 9, 13, 13, 12},    {10, 10, 11, 12, 13, 14, 14, 13},
    {9, 10, 11, 12, 13, 14, 15, 14}, {8, 9, 10, 11, 12, 13, 14, 15}};
constexpr std::uint8_t kReturnLevel[8][8] = {{0, 1, 2, 3, 4, 5, 6, 7}, {1, 0, 1, 2, 3, 4, 5, 6},
                                             {2, 1, 0, 1, 2, 3, 4, 5}, {3, 2, 1, 0, 1, 2, 3, 4},
                                             {4, 3, 2, 1, 0, 1, 2, 3}, {5, 4, 3, 2, 1, 0, 1, 2},
                                             {6, 5, 4, 3, 2, 1, 0, 1}, {7, 6, 5, 4, 3, 2, 1, 0}};

// The y context from the x corrector's class, the z context from the mean of both.
std::uint32_t yContext(std::uint32_t kx, std::uint32_t n) {
  return (n == 1) + (kx < 20 ? (kx & ~1u) : 20u);
}
std::uint32_t zContext(std::uint32_t kx, std::uint32_t ky, std::uint32_t n) {
  const std::uint32_t k = (kx + ky) / 2;
  return (n == 1) + (k < 18 ? (k & ~1u) : 18u);
}

}  // namespace

void Point10Fields::load(const std::uint8_t* item) {
  std::memcpy(&x, item, 4);
  std::memcpy(&y, item + 4, 4);
  std::memcpy(&z, item + 8, 4);
  intensity = loadU16(item + 12);
  returnByte = item[14];
  classification = item[15];
  scanAngle = item[16];
  userData = item[17];
  pointSource = loadU16(item + 18);
}

void Point10Fields::store(std::uint8_t* item) const {
  std::memcpy(item, &x, 4);
  std::memcpy(item + 4, &y, 4);
  std::memcpy(item + 8, &z, 4);
  storeU16(item + 12, intensity);
  item[14] = returnByte;
  item[15] = classification;
  item[16] = scanAngle;
  item[17] = userData;
  storeU16(item + 18, pointSource);
}

Point10V2::Point10V2(const std::uint8_t* first) {
  last_.load(first);
  last_.intensity = 0;
}

void Point10V2::decode(ArithmeticDecoder& dec, std::uint8_t* item) {
  const std::uint32_t changed = dec.decodeSymbol(changedValues_);
  if (changed & 32) {
    last_.returnByte = static_cast<std::uint8_t>(dec.decodeSymbol(returnByte_[last_.returnByte]));
  }
  const std::uint32_t n = last_.numberOfReturns();
  const std::uint32_t r = last_.returnNumber();
  const std::uint32_t m = kReturnMap[n][r];
  if (changed != 0) decodeChangedFields(dec, changed, m);
  decodeCoordinates(dec, m, kReturnLevel[n][r], n);
  last_.store(item);
}

// The fields after the return byte, in the stream's order.
void Point10V2::decodeChangedFields(ArithmeticDecoder& dec, std::uint32_t changed,
                                    std::uint32_t m) {
  if (changed & 16) {
    last_.intensity =
        static_cast<std::uint16_t>(intensity_.decompress(dec, lastIntensity_[m], m < 3 ? m : 3));
    lastIntensity_[m] = last_.intensity;
  } else {
    last_.intensity = lastIntensity_[m];
  }
  if (changed & 8) {
    last_.classification =
        static_cast<std::uint8_t>(dec.decodeSymbol(classification_[last_.classification]));
  }
  if (changed & 4) {
    const std::uint32_t delta = dec.decodeSymbol(scanAngle_[last_.scanDirection()]);
    last_.scanAngle = static_cast<std::uint8_t>(delta + last_.scanAngle);
  }
  if (changed & 2) {
    last_.userData = static_cast<std::uint8_t>(dec.decodeSymbol(userData_[last_.userData]));
  }
  if (changed & 1) {
    last_.pointSource = static_cast<std::uint16_t>(pointSource_.decompress(dec, last_.pointSource));
  }
}

void Point10V2::decodeCoordinates(ArithmeticDecoder& dec, std::uint32_t m, std::uint32_t l,
                                  std::uint32_t n) {
  const std::int32_t dx = dx_.decompress(dec, lastXDiff_[m].get(), n == 1);
  last_.x = wrappingAdd(last_.x, dx);
  lastXDiff_[m].add(dx);
  const std::int32_t dy = dy_.decompress(dec, lastYDiff_[m].get(), yContext(dx_.k(), n));
  last_.y = wrappingAdd(last_.y, dy);
  lastYDiff_[m].add(dy);
  last_.z = z_.decompress(dec, lastHeight_[l], zContext(dx_.k(), dy_.k(), n));
  lastHeight_[l] = last_.z;
}

void Point10V2::encode(ArithmeticEncoder& enc, const std::uint8_t* item) {
  Point10Fields p;
  p.load(item);
  const std::uint32_t n = p.numberOfReturns();
  const std::uint32_t r = p.returnNumber();
  const std::uint32_t m = kReturnMap[n][r];
  const std::uint32_t changed = (std::uint32_t{last_.returnByte != p.returnByte} << 5) |
                                (std::uint32_t{lastIntensity_[m] != p.intensity} << 4) |
                                (std::uint32_t{last_.classification != p.classification} << 3) |
                                (std::uint32_t{last_.scanAngle != p.scanAngle} << 2) |
                                (std::uint32_t{last_.userData != p.userData} << 1) |
                                std::uint32_t{last_.pointSource != p.pointSource};
  enc.encodeSymbol(changedValues_, changed);
  encodeChangedFields(enc, p, changed, m);
  encodeCoordinates(enc, p, m, kReturnLevel[n][r], n);
  last_ = p;
}

void Point10V2::encodeChangedFields(ArithmeticEncoder& enc, const Point10Fields& p,
                                    std::uint32_t changed, std::uint32_t m) {
  if (changed & 32) enc.encodeSymbol(returnByte_[last_.returnByte], p.returnByte);
  if (changed & 16) {
    intensity_.compress(enc, lastIntensity_[m], p.intensity, m < 3 ? m : 3);
    lastIntensity_[m] = p.intensity;
  }
  if (changed & 8) enc.encodeSymbol(classification_[last_.classification], p.classification);
  if (changed & 4) {
    enc.encodeSymbol(scanAngle_[p.scanDirection()],
                     static_cast<std::uint8_t>(p.scanAngle - last_.scanAngle));
  }
  if (changed & 2) enc.encodeSymbol(userData_[last_.userData], p.userData);
  if (changed & 1) pointSource_.compress(enc, last_.pointSource, p.pointSource);
}

void Point10V2::encodeCoordinates(ArithmeticEncoder& enc, const Point10Fields& p, std::uint32_t m,
                                  std::uint32_t l, std::uint32_t n) {
  const std::int32_t dx = wrappingSub(p.x, last_.x);
  dx_.compress(enc, lastXDiff_[m].get(), dx, n == 1);
  lastXDiff_[m].add(dx);
  const std::int32_t dy = wrappingSub(p.y, last_.y);
  dy_.compress(enc, lastYDiff_[m].get(), dy, yContext(dx_.k(), n));
  lastYDiff_[m].add(dy);
  z_.compress(enc, lastHeight_[l], p.z, zContext(dx_.k(), dy_.k(), n));
  lastHeight_[l] = p.z;
}

// gpstime11: the difference from the last time as an integer (the doubles'
// bits), coded as a multiple of the last difference; up to four time
// sequences are tracked, for files that interleave flight lines.
namespace {
constexpr std::int32_t kMultiMax = 500;
constexpr std::int32_t kMultiMin = -10;
constexpr std::uint32_t kMultiUnchanged = kMultiMax - kMultiMin + 1;    // 511
constexpr std::uint32_t kMultiNewSequence = kMultiMax - kMultiMin + 2;  // 512
constexpr std::uint32_t kMultiSymbols = kMultiMax - kMultiMin + 6;  // 516: 513-515 switch sequence

// The reference's multiplier: the float ratio rounded half away from zero.
std::int32_t quantizeMultiplier(float f) {
  return truncateToInt32(f >= 0 ? f + 0.5f : f - 0.5f);
}

// The difference `time - from` when it fits 32 bits.
bool smallDifference(std::uint64_t time, std::uint64_t from, std::int32_t& diff) {
  const auto d = static_cast<std::int64_t>(time - from);
  diff = static_cast<std::int32_t>(d);
  return d == diff;
}
}  // namespace

GpsTime11V2::GpsTime11V2(const std::uint8_t* first) : multi_(kMultiSymbols) {
  lastTime_[0] = loadU64(first);
}

void GpsTime11V2::decode(ArithmeticDecoder& dec, std::uint8_t* item) {
  // A switch to another sequence is followed by that sequence's code; the
  // encoder never switches twice for one point.
  if (decodeStep(dec) && decodeStep(dec)) {
    throw CodecError("a GPS time switches sequence twice for one point");
  }
  std::memcpy(item, &lastTime_[last_], 8);
}

// One code; true when it only switched the sequence.
bool GpsTime11V2::decodeStep(ArithmeticDecoder& dec) {
  if (lastDiff_[last_] == 0) {
    const std::uint32_t sym = dec.decodeSymbol(zeroDiff_);
    if (sym == 1) {
      lastDiff_[last_] = time_.decompress(dec, 0, 0);
      lastTime_[last_] = addDifference(lastTime_[last_], lastDiff_[last_]);
      extremeCount_[last_] = 0;
    } else if (sym == 2) {
      decodeNewSequence(dec);
    } else if (sym > 2) {
      last_ = (last_ + sym - 2) & 3;
      return true;
    }
    return false;
  }
  const std::uint32_t sym = dec.decodeSymbol(multi_);
  if (sym == 1) {
    const std::int32_t diff = time_.decompress(dec, lastDiff_[last_], 1);
    lastTime_[last_] = addDifference(lastTime_[last_], diff);
    extremeCount_[last_] = 0;
  } else if (sym < kMultiUnchanged) {
    decodeMultiple(dec, static_cast<std::int32_t>(sym));
  } else if (sym == kMultiNewSequence) {
    decodeNewSequence(dec);
  } else if (sym > kMultiNewSequence) {
    last_ = (last_ + sym - kMultiNewSequence) & 3;
    return true;
  }
  return false;
}

void GpsTime11V2::decodeMultiple(ArithmeticDecoder& dec, std::int32_t multi) {
  const std::int32_t lastDiff = lastDiff_[last_];
  std::int32_t diff;
  if (multi == 0) {
    diff = time_.decompress(dec, 0, 7);
    countExtreme(diff);
  } else if (multi < kMultiMax) {
    diff = time_.decompress(dec, wrappingMul(multi, lastDiff), multi < 10 ? 2 : 3);
  } else if (multi == kMultiMax) {
    diff = time_.decompress(dec, wrappingMul(kMultiMax, lastDiff), 4);
    countExtreme(diff);
  } else {
    multi = kMultiMax - multi;
    if (multi > kMultiMin) {
      diff = time_.decompress(dec, wrappingMul(multi, lastDiff), 5);
    } else {
      diff = time_.decompress(dec, wrappingMul(kMultiMin, lastDiff), 6);
      countExtreme(diff);
    }
  }
  lastTime_[last_] = addDifference(lastTime_[last_], diff);
}

// After four differences in a row out of the multipliers' reach, the last
// one becomes the reference difference.
void GpsTime11V2::countExtreme(std::int32_t diff) {
  if (++extremeCount_[last_] > 3) {
    lastDiff_[last_] = diff;
    extremeCount_[last_] = 0;
  }
}

void GpsTime11V2::decodeNewSequence(ArithmeticDecoder& dec) {
  next_ = (next_ + 1) & 3;
  const auto high = static_cast<std::uint32_t>(
      time_.decompress(dec, static_cast<std::int32_t>(lastTime_[last_] >> 32), 8));
  lastTime_[next_] = (static_cast<std::uint64_t>(high) << 32) | dec.readInt();
  last_ = next_;
  lastDiff_[last_] = 0;
  extremeCount_[last_] = 0;
}

void GpsTime11V2::encode(ArithmeticEncoder& enc, const std::uint8_t* item) {
  const std::uint64_t time = loadU64(item);
  if (encodeStep(enc, time)) encodeStep(enc, time);
}

// One code; true when it only switched the sequence.
bool GpsTime11V2::encodeStep(ArithmeticEncoder& enc, std::uint64_t time) {
  const bool zero = lastDiff_[last_] == 0;
  SymbolModel& model = zero ? zeroDiff_ : multi_;
  if (time == lastTime_[last_]) {
    enc.encodeSymbol(model, zero ? 0 : kMultiUnchanged);
    return false;
  }
  std::int32_t diff;
  if (smallDifference(time, lastTime_[last_], diff)) {
    if (zero) {
      enc.encodeSymbol(zeroDiff_, 1);
      time_.compress(enc, 0, diff, 0);
      lastDiff_[last_] = diff;
      extremeCount_[last_] = 0;
    } else {
      encodeDifference(enc, diff);
    }
  } else {
    if (encodeOtherSequence(enc, model, zero ? 3 : kMultiNewSequence + 1, time)) return true;
    encodeNewSequence(enc, model, zero ? 2 : kMultiNewSequence, time);
  }
  lastTime_[last_] = time;
  return false;
}

void GpsTime11V2::encodeDifference(ArithmeticEncoder& enc, std::int32_t diff) {
  const std::int32_t lastDiff = lastDiff_[last_];
  const std::int32_t multi =
      quantizeMultiplier(static_cast<float>(diff) / static_cast<float>(lastDiff));
  if (multi == 1) {
    enc.encodeSymbol(multi_, 1);
    time_.compress(enc, lastDiff, diff, 1);
    extremeCount_[last_] = 0;
  } else if (multi > 0 && multi < kMultiMax) {
    enc.encodeSymbol(multi_, static_cast<std::uint32_t>(multi));
    time_.compress(enc, wrappingMul(multi, lastDiff), diff, multi < 10 ? 2 : 3);
  } else if (multi >= kMultiMax) {
    enc.encodeSymbol(multi_, kMultiMax);
    time_.compress(enc, wrappingMul(kMultiMax, lastDiff), diff, 4);
    countExtreme(diff);
  } else if (multi < 0 && multi > kMultiMin) {
    enc.encodeSymbol(multi_, static_cast<std::uint32_t>(kMultiMax - multi));
    time_.compress(enc, wrappingMul(multi, lastDiff), diff, 5);
  } else if (multi < 0) {
    enc.encodeSymbol(multi_, static_cast<std::uint32_t>(kMultiMax - kMultiMin));
    time_.compress(enc, wrappingMul(kMultiMin, lastDiff), diff, 6);
    countExtreme(diff);
  } else {
    enc.encodeSymbol(multi_, 0);
    time_.compress(enc, 0, diff, 7);
    countExtreme(diff);
  }
}

// Switches to another tracked sequence whose last time is within 32 bits.
bool GpsTime11V2::encodeOtherSequence(ArithmeticEncoder& enc, SymbolModel& model,
                                      std::uint32_t firstSymbol, std::uint64_t time) {
  for (std::uint32_t i = 1; i < 4; ++i) {
    std::int32_t diff;
    if (smallDifference(time, lastTime_[(last_ + i) & 3], diff)) {
      enc.encodeSymbol(model, firstSymbol + i - 1);
      last_ = (last_ + i) & 3;
      return true;
    }
  }
  return false;
}

void GpsTime11V2::encodeNewSequence(ArithmeticEncoder& enc, SymbolModel& model,
                                    std::uint32_t symbol, std::uint64_t time) {
  enc.encodeSymbol(model, symbol);
  time_.compress(enc, static_cast<std::int32_t>(lastTime_[last_] >> 32),
                 static_cast<std::int32_t>(time >> 32), 8);
  enc.writeInt(static_cast<std::uint32_t>(time));
  next_ = (next_ + 1) & 3;
  last_ = next_;
  lastDiff_[last_] = 0;
  extremeCount_[last_] = 0;
}

// rgb12: the low and high bytes of red, then (unless all three colours are
// equal) green and blue predicted from red's change.
namespace {
std::uint32_t clampByte(std::int32_t v) {
  return v <= 0 ? 0u : v >= 255 ? 255u : static_cast<std::uint32_t>(v);
}

// Byte `shift` (0 or 8) of channel c.
std::int32_t byteOf(std::uint16_t c, int shift) {
  return (c >> shift) & 0xFF;
}
}  // namespace

Rgb12V2::Rgb12V2(const std::uint8_t* first) {
  for (int c = 0; c < 3; ++c) last_[c] = loadU16(first + 2 * c);
}

void Rgb12V2::decode(ArithmeticDecoder& dec, std::uint8_t* item) {
  const std::uint32_t sym = dec.decodeSymbol(byteUsed_);
  std::uint16_t rgb[3];
  std::uint32_t lo = last_[0] & 0xFFu;
  std::uint32_t hi = last_[0] >> 8;
  if (sym & 1) lo = (dec.decodeSymbol(diff_[0]) + lo) & 0xFFu;
  if (sym & 2) hi = (dec.decodeSymbol(diff_[1]) + hi) & 0xFFu;
  rgb[0] = static_cast<std::uint16_t>(lo | (hi << 8));
  if (sym & 64) {
    for (int shift = 0; shift <= 8; shift += 8) {
      const int bit = shift ? 1 : 0;  // low bytes use bits 2 and 4, high bytes 3 and 5
      std::int32_t diff = byteOf(rgb[0], shift) - byteOf(last_[0], shift);
      std::uint32_t g = static_cast<std::uint32_t>(byteOf(last_[1], shift));
      if (sym & (4u << bit)) {
        g = (dec.decodeSymbol(diff_[2 + bit]) + clampByte(diff + byteOf(last_[1], shift))) & 0xFFu;
      }
      std::uint32_t b = static_cast<std::uint32_t>(byteOf(last_[2], shift));
      if (sym & (16u << bit)) {
        diff = (diff + static_cast<std::int32_t>(g) - byteOf(last_[1], shift)) / 2;
        b = (dec.decodeSymbol(diff_[4 + bit]) + clampByte(diff + byteOf(last_[2], shift))) & 0xFFu;
      }
      if (shift == 0) {
        rgb[1] = static_cast<std::uint16_t>(g);
        rgb[2] = static_cast<std::uint16_t>(b);
      } else {
        rgb[1] = static_cast<std::uint16_t>(rgb[1] | (g << 8));
        rgb[2] = static_cast<std::uint16_t>(rgb[2] | (b << 8));
      }
    }
  } else {
    rgb[1] = rgb[0];
    rgb[2] = rgb[0];
  }
  for (int c = 0; c < 3; ++c) {
    storeU16(item + 2 * c, rgb[c]);
    last_[c] = rgb[c];
  }
}

void Rgb12V2::encode(ArithmeticEncoder& enc, const std::uint8_t* item) {
  std::uint16_t rgb[3];
  for (int c = 0; c < 3; ++c) rgb[c] = loadU16(item + 2 * c);
  std::uint32_t sym = 0;
  for (int c = 0; c < 3; ++c) {
    sym |= std::uint32_t{(last_[c] & 0x00FF) != (rgb[c] & 0x00FF)} << (2 * c);
    sym |= std::uint32_t{(last_[c] & 0xFF00) != (rgb[c] & 0xFF00)} << (2 * c + 1);
  }
  sym |= std::uint32_t{rgb[0] != rgb[1] || rgb[0] != rgb[2]} << 6;
  enc.encodeSymbol(byteUsed_, sym);
  // Red's low and high bytes first, then green and blue byte by byte.
  std::int32_t redDiff[2] = {0, 0};
  for (int bit = 0; bit < 2; ++bit) {
    if (!(sym & (1u << bit))) continue;
    redDiff[bit] = byteOf(rgb[0], 8 * bit) - byteOf(last_[0], 8 * bit);
    enc.encodeSymbol(diff_[bit], static_cast<std::uint32_t>(redDiff[bit]) & 0xFFu);
  }
  if (sym & 64) {
    for (int bit = 0; bit < 2; ++bit) {
      const int shift = 8 * bit;
      std::int32_t diff = redDiff[bit];
      if (sym & (4u << bit)) {
        const std::int32_t corr =
            byteOf(rgb[1], shift) -
            static_cast<std::int32_t>(clampByte(diff + byteOf(last_[1], shift)));
        enc.encodeSymbol(diff_[2 + bit], static_cast<std::uint32_t>(corr) & 0xFFu);
      }
      if (sym & (16u << bit)) {
        diff = (diff + byteOf(rgb[1], shift) - byteOf(last_[1], shift)) / 2;
        const std::int32_t corr =
            byteOf(rgb[2], shift) -
            static_cast<std::int32_t>(clampByte(diff + byteOf(last_[2], shift)));
        enc.encodeSymbol(diff_[4 + bit], static_cast<std::uint32_t>(corr) & 0xFFu);
      }
    }
  }
  for (int c = 0; c < 3; ++c) last_[c] = rgb[c];
}

// Extra bytes: each byte's difference from the last point's, one model per byte.
ByteV2::ByteV2(const std::uint8_t* first, std::size_t count) : last_(first, first + count) {
  models_.reserve(count);
  for (std::size_t i = 0; i < count; ++i) models_.emplace_back(256);
}

void ByteV2::decode(ArithmeticDecoder& dec, std::uint8_t* item) {
  for (std::size_t i = 0; i < last_.size(); ++i) {
    last_[i] = static_cast<std::uint8_t>(last_[i] + dec.decodeSymbol(models_[i]));
    item[i] = last_[i];
  }
}

void ByteV2::encode(ArithmeticEncoder& enc, const std::uint8_t* item) {
  for (std::size_t i = 0; i < last_.size(); ++i) {
    enc.encodeSymbol(models_[i], static_cast<std::uint8_t>(item[i] - last_[i]));
    last_[i] = item[i];
  }
}

}  // namespace pbpr::io::laz
