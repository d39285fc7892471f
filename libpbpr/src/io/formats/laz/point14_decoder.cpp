#include "io/formats/laz/point14_channel.h"
#include "io/formats/laz/point14_coder.h"

namespace pbpr::io::laz::point14 {

PointDecoder::PointDecoder(const std::uint8_t* first,
                           const std::array<LayerBytes, kLayerCount>& layers, bool skipGpsTime) {
  for (int i = 0; i < kLayerCount; ++i) {
    // The XY layer is always read; an empty layer means the field never
    // changed in the chunk (every point keeps its channel's last value).
    const bool skipped = i == kGpsTime && skipGpsTime;
    decoded_[i] = i == kXy || (layers[i].size != 0 && !skipped);
    if (decoded_[i]) layers_[i].start(layers[i].data, layers[i].size);
  }
  Fields f = unpack(first);
  if (skipGpsTime) f.gpsTime = 0;
  current_ = itemContext_ = f.channel;
  channels_[current_] = ChannelState::start(f);
}

PointDecoder::~PointDecoder() = default;

ChannelState& PointDecoder::switchTo(std::uint32_t channel, const Fields& from) {
  if (!channels_[channel]) channels_[channel] = ChannelState::start(from);
  current_ = channel;
  ChannelState& c = *channels_[channel];
  c.last.channel = static_cast<std::uint8_t>(channel);
  return c;
}

void PointDecoder::decode(std::uint8_t* record) {
  ChannelState* c = channels_[current_].get();
  const Fields& prev = c->last;
  const std::uint32_t lpr =
      returnPosition(prev.returnNumber, prev.numberOfReturns) + (prev.gpsTimeChanged ? 4u : 0u);
  ArithmeticDecoder& xy = layers_[kXy];
  const std::uint32_t changed = xy.decodeSymbol(c->changedValues[lpr]);
  itemContext_ = 0;
  if (changed & (1u << 6)) {
    const std::uint32_t step = xy.decodeSymbol(c->scannerChannel);  // next = last + step + 1
    c = &switchTo((current_ + step + 1) % 4, c->last);
    itemContext_ = current_;
  }
  decodeReturns(*c, changed);
  const bool gpsChanged = (changed & (1u << 4)) != 0;
  decodeCoordinates(*c, gpsChanged);
  decodeAttributes(*c, changed);
  if (gpsChanged && decoded_[kGpsTime]) {
    decodeGpsTime(*c);
    c->last.gpsTime = c->gps.time[c->gps.last];
  }
  pack(c->last, record);
  c->last.gpsTimeChanged = gpsChanged;
}

void PointDecoder::decodeReturns(ChannelState& c, std::uint32_t changed) {
  ArithmeticDecoder& xy = layers_[kXy];
  Fields& p = c.last;
  const std::uint32_t lastN = p.numberOfReturns;
  const std::uint32_t lastR = p.returnNumber;
  if (changed & (1u << 2)) {
    p.numberOfReturns =
        static_cast<std::uint8_t>(xy.decodeSymbol(c.numberOfReturns[lastN].get(16)));
  }
  switch (changed & 3u) {
    case 0: break;
    case 1: p.returnNumber = static_cast<std::uint8_t>((lastR + 1) % 16); break;
    case 2: p.returnNumber = static_cast<std::uint8_t>((lastR + 15) % 16); break;
    default:
      if (changed & (1u << 4)) {
        p.returnNumber = static_cast<std::uint8_t>(xy.decodeSymbol(c.returnNumber[lastR].get(16)));
      } else {
        const std::uint32_t step = xy.decodeSymbol(c.returnNumberGpsSame);  // r = last + step + 2
        p.returnNumber = static_cast<std::uint8_t>((lastR + step + 2) % 16);
      }
      break;
  }
}

void PointDecoder::decodeCoordinates(ChannelState& c, bool gpsChanged) {
  Fields& p = c.last;
  const std::uint32_t n = p.numberOfReturns;
  const std::uint32_t r = p.returnNumber;
  const std::uint32_t m = (std::uint32_t(kReturnMap6[n][r]) << 1) | (gpsChanged ? 1u : 0u);
  ArithmeticDecoder& xy = layers_[kXy];
  std::int32_t diff = c.dx.decompress(xy, c.xMedian[m].get(), n == 1 ? 1u : 0u);
  p.x = wrappingAdd(p.x, diff);
  c.xMedian[m].add(diff);
  diff = c.dy.decompress(xy, c.yMedian[m].get(), yContext(c.dx.k(), n));
  p.y = wrappingAdd(p.y, diff);
  c.yMedian[m].add(diff);
  if (decoded_[kZ]) {
    const std::uint32_t l = kReturnLevel8[n][r];
    p.z = c.z.decompress(layers_[kZ], c.lastZ[l], zContext(c.dx.k(), c.dy.k(), n));
    c.lastZ[l] = p.z;
  }
}

void PointDecoder::decodeAttributes(ChannelState& c, std::uint32_t changed) {
  Fields& p = c.last;
  const std::uint32_t cpr = returnPosition(p.returnNumber, p.numberOfReturns);
  const bool gpsChanged = (changed & (1u << 4)) != 0;
  if (decoded_[kClassification]) {
    const std::uint32_t ctx = ((std::uint32_t(p.classification) & 0x1f) << 1) + (cpr == 3 ? 1 : 0);
    p.classification = static_cast<std::uint8_t>(
        layers_[kClassification].decodeSymbol(c.classification[ctx].get(256)));
  }
  if (decoded_[kFlags]) {
    p.setFlagsSymbol(layers_[kFlags].decodeSymbol(c.flags[p.flagsSymbol()].get(64)));
  }
  if (decoded_[kIntensity]) {
    const std::uint32_t ctx = (cpr << 1) | (gpsChanged ? 1u : 0u);
    p.intensity = static_cast<std::uint16_t>(
        c.intensity.decompress(layers_[kIntensity], c.lastIntensity[ctx], cpr));
    c.lastIntensity[ctx] = p.intensity;
  }
  if (decoded_[kScanAngle] && (changed & (1u << 3))) {
    p.scanAngle = static_cast<std::int16_t>(
        c.scanAngle.decompress(layers_[kScanAngle], p.scanAngle, gpsChanged ? 1u : 0u));
  }
  if (decoded_[kUserData]) {
    p.userData = static_cast<std::uint8_t>(
        layers_[kUserData].decodeSymbol(c.userData[p.userData / 4].get(256)));
  }
  if (decoded_[kPointSource] && (changed & (1u << 5))) {
    p.pointSource =
        static_cast<std::uint16_t>(c.pointSource.decompress(layers_[kPointSource], p.pointSource));
  }
}

namespace {

// A new sequence replaces the oldest: the time's high 32 bits predicted
// by the current sequence's, the low 32 bits raw.
void startSequence(ArithmeticDecoder& in, GpsSequences& g) {
  g.next = (g.next + 1) & 3;
  const auto high = static_cast<std::uint32_t>(
      g.diff.decompress(in, static_cast<std::int32_t>(g.time[g.last] >> 32), 8));
  g.time[g.next] = (static_cast<std::uint64_t>(high) << 32) | in.readInt();
  g.last = g.next;
  g.lastDiff[g.last] = 0;
  g.extremeCount[g.last] = 0;
}

}  // namespace

// A time is coded against the last difference of its sequence: a
// multiplier symbol (1: regular pulses; 0, large and negative ones count
// as extremes, and after four in a row the difference is taken as the new
// last), or an escape to a full time or to another sequence. The encoder
// switches sequence at most once per time, so more switches are corrupt
// data (and would otherwise loop).
void PointDecoder::decodeGpsTime(ChannelState& c) {
  ArithmeticDecoder& in = layers_[kGpsTime];
  GpsSequences& g = c.gps;
  for (int switches = 0; switches < 4; ++switches) {
    std::uint32_t& last = g.last;
    if (g.lastDiff[last] == 0) {
      const std::uint32_t sym = in.decodeSymbol(g.zeroDiff);
      if (sym == 0) {
        g.lastDiff[last] = g.diff.decompress(in, 0, 0);
        g.time[last] = addDifference(g.time[last], g.lastDiff[last]);
        g.extremeCount[last] = 0;
        return;
      }
      if (sym == 1) return startSequence(in, g);
      last = (last + sym - 1) & 3;
      continue;
    }
    const std::int32_t multi = static_cast<std::int32_t>(in.decodeSymbol(g.multi));
    if (multi == kGpsMultiCodeFull) return startSequence(in, g);
    if (multi > kGpsMultiCodeFull) {
      last = (last + static_cast<std::uint32_t>(multi - kGpsMultiCodeFull)) & 3;
      continue;
    }
    const std::int32_t d = g.lastDiff[last];
    std::int32_t diff;
    bool extreme = false;
    if (multi == 1) {
      diff = g.diff.decompress(in, d, 1);
      g.extremeCount[last] = 0;
    } else if (multi == 0) {
      diff = g.diff.decompress(in, 0, 7);
      extreme = true;
    } else if (multi < kGpsMulti) {
      diff = g.diff.decompress(in, wrappingMul(multi, d), multi < 10 ? 2 : 3);
    } else if (multi == kGpsMulti) {
      diff = g.diff.decompress(in, wrappingMul(kGpsMulti, d), 4);
      extreme = true;
    } else if (kGpsMulti - multi > kGpsMultiMinus) {
      diff = g.diff.decompress(in, wrappingMul(kGpsMulti - multi, d), 5);
    } else {
      diff = g.diff.decompress(in, wrappingMul(kGpsMultiMinus, d), 6);
      extreme = true;
    }
    if (extreme && ++g.extremeCount[last] > 3) {
      g.lastDiff[last] = diff;
      g.extremeCount[last] = 0;
    }
    g.time[last] = addDifference(g.time[last], diff);
    return;
  }
  throw CodecError("a GPS time switches between its sequences without end");
}

}  // namespace pbpr::io::laz::point14
