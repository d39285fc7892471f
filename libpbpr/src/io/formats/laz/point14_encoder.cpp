#include "io/formats/laz/point14_channel.h"
#include "io/formats/laz/point14_coder.h"

#include <cstring>

namespace pbpr::io::laz::point14 {

void EncodedLayer::appendSize(std::vector<std::uint8_t>& out) const {
  std::uint8_t le[4];
  storeLe(le, static_cast<std::uint32_t>(changed ? bytes.size() : 0));
  out.insert(out.end(), le, le + 4);
}

void EncodedLayer::appendBytes(std::vector<std::uint8_t>& out) const {
  if (changed) out.insert(out.end(), bytes.begin(), bytes.end());
}

PointEncoder::PointEncoder(const std::uint8_t* first) {
  layers_[kXy].changed = true;
  layers_[kZ].changed = true;
  const Fields f = unpack(first);
  current_ = itemContext_ = f.channel;
  channels_[current_] = ChannelState::start(f);
}

PointEncoder::~PointEncoder() = default;

namespace {

double asDouble(std::uint64_t bits) {
  double d;
  std::memcpy(&d, &bits, sizeof d);
  return d;
}

// The changed-values symbol's return-number part: 0 same, 1 plus one, 2
// minus one (both mod 16), 3 another change (coded on its own).
std::uint32_t returnNumberChange(std::uint32_t lastR, std::uint32_t r) {
  if (r == lastR) return 0;
  if (r == (lastR + 1) % 16) return 1;
  if (r == (lastR + 15) % 16) return 2;
  return 3;
}

}  // namespace

void PointEncoder::encode(const std::uint8_t* record) {
  Fields p = unpack(record);
  ChannelState* c = channels_[current_].get();
  const std::uint32_t lpr = returnPosition(c->last.returnNumber, c->last.numberOfReturns) +
                            (c->last.gpsTimeChanged ? 4u : 0u);
  // The point is compared with the last of its own channel where that
  // channel has begun, else with the last point (which starts it).
  const std::uint32_t channel = p.channel;
  const Fields& last =
      (channel != current_ && channels_[channel]) ? channels_[channel]->last : c->last;
  // GPS times compare as doubles, as LASzip's encoder compares them (a NaN
  // always changes), and as bits, so that 0.0 after -0.0 is kept too.
  const bool gpsChanged =
      p.gpsTime != last.gpsTime || asDouble(p.gpsTime) != asDouble(last.gpsTime);
  const std::uint32_t changed =
      (channel != current_ ? 1u << 6 : 0u) | (p.pointSource != last.pointSource ? 1u << 5 : 0u) |
      (gpsChanged ? 1u << 4 : 0u) | (p.scanAngle != last.scanAngle ? 1u << 3 : 0u) |
      (p.numberOfReturns != last.numberOfReturns ? 1u << 2 : 0u) |
      returnNumberChange(last.returnNumber, p.returnNumber);
  layers_[kXy].encoder.encodeSymbol(c->changedValues[lpr], changed);
  itemContext_ = 0;
  if (changed & (1u << 6)) {
    c = &switchTo(channel);
    itemContext_ = channel;
  }
  const Fields before = c->last;
  encodeReturns(*c, before, p, changed);
  encodeCoordinates(*c, before, p, gpsChanged);
  encodeAttributes(*c, before, p, changed);
  if (gpsChanged) {
    layers_[kGpsTime].changed = true;
    encodeGpsTime(*c, p.gpsTime);
  }
  p.gpsTimeChanged = gpsChanged;
  c->last = p;
}

ChannelState& PointEncoder::switchTo(std::uint32_t channel) {
  const std::uint32_t up = (channel + 4 - current_) % 4;  // 1..3: next = last + sym + 1
  layers_[kXy].encoder.encodeSymbol(channels_[current_]->scannerChannel, up - 1);
  if (!channels_[channel]) {
    channels_[channel] = ChannelState::start(channels_[current_]->last);
  }
  current_ = channel;
  return *channels_[channel];
}

void PointEncoder::encodeReturns(ChannelState& c, const Fields& last, const Fields& p,
                                 std::uint32_t changed) {
  ArithmeticEncoder& xy = layers_[kXy].encoder;
  if (changed & (1u << 2)) {
    xy.encodeSymbol(c.numberOfReturns[last.numberOfReturns].get(16), p.numberOfReturns);
  }
  if ((changed & 3u) != 3u) return;
  if (changed & (1u << 4)) {
    xy.encodeSymbol(c.returnNumber[last.returnNumber].get(16), p.returnNumber);
  } else {
    const std::uint32_t step = (p.returnNumber + 16 - last.returnNumber - 2) % 16;
    xy.encodeSymbol(c.returnNumberGpsSame, step);
  }
}

void PointEncoder::encodeCoordinates(ChannelState& c, const Fields& last, const Fields& p,
                                     bool gpsChanged) {
  const std::uint32_t n = p.numberOfReturns;
  const std::uint32_t r = p.returnNumber;
  const std::uint32_t m = (std::uint32_t(kReturnMap6[n][r]) << 1) | (gpsChanged ? 1u : 0u);
  ArithmeticEncoder& xy = layers_[kXy].encoder;
  std::int32_t diff = wrappingSub(p.x, last.x);
  c.dx.compress(xy, c.xMedian[m].get(), diff, n == 1 ? 1u : 0u);
  c.xMedian[m].add(diff);
  diff = wrappingSub(p.y, last.y);
  c.dy.compress(xy, c.yMedian[m].get(), diff, yContext(c.dx.k(), n));
  c.yMedian[m].add(diff);
  const std::uint32_t l = kReturnLevel8[n][r];
  c.z.compress(layers_[kZ].encoder, c.lastZ[l], p.z, zContext(c.dx.k(), c.dy.k(), n));
  c.lastZ[l] = p.z;
}

void PointEncoder::encodeAttributes(ChannelState& c, const Fields& last, const Fields& p,
                                    std::uint32_t changed) {
  const std::uint32_t cpr = returnPosition(p.returnNumber, p.numberOfReturns);
  const bool gpsChanged = (changed & (1u << 4)) != 0;
  const std::uint32_t classCtx =
      ((std::uint32_t(last.classification) & 0x1f) << 1) + (cpr == 3 ? 1 : 0);
  layers_[kClassification].changed |= p.classification != last.classification;
  layers_[kClassification].encoder.encodeSymbol(c.classification[classCtx].get(256),
                                                p.classification);
  layers_[kFlags].changed |= p.flagsSymbol() != last.flagsSymbol();
  layers_[kFlags].encoder.encodeSymbol(c.flags[last.flagsSymbol()].get(64), p.flagsSymbol());
  const std::uint32_t intensityCtx = (cpr << 1) | (gpsChanged ? 1u : 0u);
  layers_[kIntensity].changed |= p.intensity != last.intensity;
  c.intensity.compress(layers_[kIntensity].encoder, c.lastIntensity[intensityCtx], p.intensity,
                       cpr);
  c.lastIntensity[intensityCtx] = p.intensity;
  if (changed & (1u << 3)) {
    layers_[kScanAngle].changed = true;
    c.scanAngle.compress(layers_[kScanAngle].encoder, last.scanAngle, p.scanAngle,
                         gpsChanged ? 1u : 0u);
  }
  layers_[kUserData].changed |= p.userData != last.userData;
  layers_[kUserData].encoder.encodeSymbol(c.userData[last.userData / 4].get(256), p.userData);
  if (changed & (1u << 5)) {
    layers_[kPointSource].changed = true;
    c.pointSource.compress(layers_[kPointSource].encoder, last.pointSource, p.pointSource);
  }
}

namespace {

// The sequence (of the three others) whose last time is within 32 bits of
// `t`, as an offset 1..3 from `g.last`; 0 if none.
std::uint32_t otherSequence(const GpsSequences& g, std::uint64_t t) {
  for (std::uint32_t i = 1; i < 4; ++i) {
    const auto d = static_cast<std::int64_t>(t - g.time[(g.last + i) & 3]);
    if (d == static_cast<std::int32_t>(d)) return i;
  }
  return 0;
}

void startSequence(ArithmeticEncoder& out, GpsSequences& g, std::uint64_t t) {
  g.diff.compress(out, static_cast<std::int32_t>(g.time[g.last] >> 32),
                  static_cast<std::int32_t>(t >> 32), 8);
  out.writeInt(static_cast<std::uint32_t>(t));
  g.next = (g.next + 1) & 3;
  g.last = g.next;
  g.lastDiff[g.last] = 0;
  g.extremeCount[g.last] = 0;
}

// The multiplier symbol of `diff` against the sequence's last difference
// `d` (not 0), the prediction it gives, the integer compressor's context,
// and whether it counts as an extreme.
struct Multiplier {
  std::uint32_t symbol;
  std::int32_t prediction;
  std::uint32_t context;
  bool extreme;
};

Multiplier multiplierOf(std::int32_t diff, std::int32_t d) {
  const std::int32_t multi = quantize(static_cast<float>(diff) / static_cast<float>(d));
  if (multi == 1) return {1, d, 1, false};
  if (multi > 0 && multi < kGpsMulti) {
    return {std::uint32_t(multi), wrappingMul(multi, d), multi < 10 ? 2u : 3u, false};
  }
  if (multi >= kGpsMulti) return {std::uint32_t(kGpsMulti), wrappingMul(kGpsMulti, d), 4, true};
  if (multi < 0 && multi > kGpsMultiMinus) {
    return {std::uint32_t(kGpsMulti - multi), wrappingMul(multi, d), 5, false};
  }
  if (multi < 0) {
    return {std::uint32_t(kGpsMulti - kGpsMultiMinus), wrappingMul(kGpsMultiMinus, d), 6, true};
  }
  return {0, 0, 7, true};
}

}  // namespace

void PointEncoder::encodeGpsTime(ChannelState& c, std::uint64_t t) {
  ArithmeticEncoder& out = layers_[kGpsTime].encoder;
  GpsSequences& g = c.gps;
  for (;;) {
    const auto diff64 = static_cast<std::int64_t>(t - g.time[g.last]);
    const auto diff = static_cast<std::int32_t>(diff64);
    const bool fits = diff64 == diff;
    const bool afterZero = g.lastDiff[g.last] == 0;
    if (!fits) {
      const std::uint32_t other = otherSequence(g, t);
      SymbolModel& model = afterZero ? g.zeroDiff : g.multi;
      const std::uint32_t escape = afterZero ? 1u : std::uint32_t(kGpsMultiCodeFull);
      if (other != 0) {
        out.encodeSymbol(model, escape + other);
        g.last = (g.last + other) & 3;
        continue;
      }
      out.encodeSymbol(model, escape);
      startSequence(out, g, t);
    } else if (afterZero) {
      out.encodeSymbol(g.zeroDiff, 0);
      g.diff.compress(out, 0, diff, 0);
      g.lastDiff[g.last] = diff;
      g.extremeCount[g.last] = 0;
    } else {
      const Multiplier m = multiplierOf(diff, g.lastDiff[g.last]);
      out.encodeSymbol(g.multi, m.symbol);
      g.diff.compress(out, m.prediction, diff, m.context);
      if (m.symbol == 1) g.extremeCount[g.last] = 0;
      if (m.extreme && ++g.extremeCount[g.last] > 3) {
        g.lastDiff[g.last] = diff;
        g.extremeCount[g.last] = 0;
      }
    }
    g.time[g.last] = t;
    return;
  }
}

void PointEncoder::finish() {
  for (EncodedLayer& layer : layers_) layer.finish();
}

void PointEncoder::appendSizes(std::vector<std::uint8_t>& out) const {
  for (const EncodedLayer& layer : layers_) layer.appendSize(out);
}

void PointEncoder::appendBytes(std::vector<std::uint8_t>& out) const {
  for (const EncodedLayer& layer : layers_) layer.appendBytes(out);
}

}  // namespace pbpr::io::laz::point14
