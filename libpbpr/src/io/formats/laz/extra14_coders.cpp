#include "io/formats/laz/extra14_coders.h"

#include <algorithm>
#include <cstring>
#include <optional>

#include "io/formats/laz/integer_compressor.h"
#include "io/formats/laz/models.h"
#include "io/formats/laz/point14_channel.h"

namespace pbpr::io::laz::point14 {

namespace {

std::uint32_t fold8(std::int32_t n) {
  return static_cast<std::uint32_t>(n) & 0xffu;
}
std::int32_t clamp8(std::int32_t n) {
  return n <= 0 ? 0 : (n >= 255 ? 255 : n);
}

// The last item a point is coded against in `context` (see SwitchRule).
template <class State>
typename State::Last* enterContext(std::array<std::unique_ptr<State>, 4>& contexts,
                                   std::uint32_t& current, std::uint32_t context, SwitchRule rule) {
  typename State::Last* last = &contexts[current]->last;
  if (context == current) return last;
  current = context;
  if (!contexts[context]) {
    contexts[context] = State::start(*last);
    return &contexts[context]->last;
  }
  return rule == SwitchRule::Version3 ? last : &contexts[context]->last;
}

}  // namespace

// ---------------------------------------------------------------- colour

struct RgbModels {
  SymbolModel used{128};  ///< which bytes changed, and whether green and blue differ from red
  std::array<SymbolModel, 6> diff{SymbolModel(256), SymbolModel(256), SymbolModel(256),
                                  SymbolModel(256), SymbolModel(256), SymbolModel(256)};
};

struct NirModels {
  SymbolModel used{4};
  std::array<SymbolModel, 2> diff{SymbolModel(256), SymbolModel(256)};
};

struct ColorState {
  using Last = std::array<std::uint16_t, 4>;
  explicit ColorState(const Last& from) : last(from) {}
  static std::unique_ptr<ColorState> start(const Last& from) {
    return std::make_unique<ColorState>(from);
  }
  Last last;
  std::optional<RgbModels> rgb;  ///< made on the context's first coded colour
  std::optional<NirModels> nir;
};

namespace {

// Red's bytes are coded against the last red; green's and blue's against
// the last plus red's change (blue: the mean of red's and green's), and
// both are left out when the colour is grey (bit 6 clear).
void decodeRgb(ArithmeticDecoder& in, RgbModels& m, const std::uint16_t* last, std::uint16_t* out) {
  const std::uint32_t sym = in.decodeSymbol(m.used);
  std::uint32_t r = last[0] & 0x00ff;
  if (sym & 1) r = fold8(std::int32_t(in.decodeSymbol(m.diff[0])) + (last[0] & 0xff));
  if (sym & 2) {
    r |= fold8(std::int32_t(in.decodeSymbol(m.diff[1])) + (last[0] >> 8)) << 8;
  } else {
    r |= last[0] & 0xff00;
  }
  out[0] = static_cast<std::uint16_t>(r);
  if (!(sym & (1 << 6))) {
    out[1] = out[2] = out[0];
    return;
  }
  std::int32_t diff = std::int32_t(r & 0xff) - (last[0] & 0xff);
  std::uint32_t g = last[1] & 0xff;
  std::uint32_t b = last[2] & 0xff;
  if (sym & 4) {
    g = fold8(std::int32_t(in.decodeSymbol(m.diff[2])) + clamp8(diff + (last[1] & 0xff)));
  }
  if (sym & 16) {
    diff = (diff + (std::int32_t(g & 0xff) - (last[1] & 0xff))) / 2;
    b = fold8(std::int32_t(in.decodeSymbol(m.diff[4])) + clamp8(diff + (last[2] & 0xff)));
  }
  diff = std::int32_t(r >> 8) - (last[0] >> 8);
  if (sym & 8) {
    g |= fold8(std::int32_t(in.decodeSymbol(m.diff[3])) + clamp8(diff + (last[1] >> 8))) << 8;
  } else {
    g |= last[1] & 0xff00;
  }
  if (sym & 32) {
    diff = (diff + (std::int32_t(g >> 8) - (last[1] >> 8))) / 2;
    b |= fold8(std::int32_t(in.decodeSymbol(m.diff[5])) + clamp8(diff + (last[2] >> 8))) << 8;
  } else {
    b |= last[2] & 0xff00;
  }
  out[1] = static_cast<std::uint16_t>(g);
  out[2] = static_cast<std::uint16_t>(b);
}

// Returns whether any byte changed (the layer goes into the chunk).
bool encodeRgb(ArithmeticEncoder& out, RgbModels& m, const std::uint16_t* last,
               const std::uint16_t* c) {
  auto differs = [](std::uint32_t a, std::uint32_t b, std::uint32_t mask) {
    return (a & mask) != (b & mask) ? 1u : 0u;
  };
  const std::uint32_t grey = differs(c[0], c[1], 0xff) | differs(c[0], c[2], 0xff) |
                             differs(c[0], c[1], 0xff00) | differs(c[0], c[2], 0xff00);
  const std::uint32_t sym =
      differs(last[0], c[0], 0xff) | differs(last[0], c[0], 0xff00) << 1 |
      differs(last[1], c[1], 0xff) << 2 | differs(last[1], c[1], 0xff00) << 3 |
      differs(last[2], c[2], 0xff) << 4 | differs(last[2], c[2], 0xff00) << 5 | grey << 6;
  out.encodeSymbol(m.used, sym);
  std::int32_t diffLow = 0, diffHigh = 0;
  if (sym & 1) {
    diffLow = std::int32_t(c[0] & 0xff) - (last[0] & 0xff);
    out.encodeSymbol(m.diff[0], fold8(diffLow));
  }
  if (sym & 2) {
    diffHigh = std::int32_t(c[0] >> 8) - (last[0] >> 8);
    out.encodeSymbol(m.diff[1], fold8(diffHigh));
  }
  if (sym & (1 << 6)) {
    if (sym & 4) {
      const std::int32_t corr = std::int32_t(c[1] & 0xff) - clamp8(diffLow + (last[1] & 0xff));
      out.encodeSymbol(m.diff[2], fold8(corr));
    }
    if (sym & 16) {
      diffLow = (diffLow + std::int32_t(c[1] & 0xff) - (last[1] & 0xff)) / 2;
      const std::int32_t corr = std::int32_t(c[2] & 0xff) - clamp8(diffLow + (last[2] & 0xff));
      out.encodeSymbol(m.diff[4], fold8(corr));
    }
    if (sym & 8) {
      const std::int32_t corr = std::int32_t(c[1] >> 8) - clamp8(diffHigh + (last[1] >> 8));
      out.encodeSymbol(m.diff[3], fold8(corr));
    }
    if (sym & 32) {
      diffHigh = (diffHigh + std::int32_t(c[1] >> 8) - (last[1] >> 8)) / 2;
      const std::int32_t corr = std::int32_t(c[2] >> 8) - clamp8(diffHigh + (last[2] >> 8));
      out.encodeSymbol(m.diff[5], fold8(corr));
    }
  }
  return sym != 0;
}

std::uint16_t decodeNir(ArithmeticDecoder& in, NirModels& m, std::uint16_t last) {
  const std::uint32_t sym = in.decodeSymbol(m.used);
  std::uint32_t v = last & 0xff;
  if (sym & 1) v = fold8(std::int32_t(in.decodeSymbol(m.diff[0])) + (last & 0xff));
  if (sym & 2) {
    v |= fold8(std::int32_t(in.decodeSymbol(m.diff[1])) + (last >> 8)) << 8;
  } else {
    v |= last & 0xff00;
  }
  return static_cast<std::uint16_t>(v);
}

bool encodeNir(ArithmeticEncoder& out, NirModels& m, std::uint16_t last, std::uint16_t v) {
  const std::uint32_t sym =
      ((last & 0xff) != (v & 0xff) ? 1u : 0u) | ((last & 0xff00) != (v & 0xff00) ? 2u : 0u);
  out.encodeSymbol(m.used, sym);
  if (sym & 1) out.encodeSymbol(m.diff[0], fold8(std::int32_t(v & 0xff) - (last & 0xff)));
  if (sym & 2) out.encodeSymbol(m.diff[1], fold8(std::int32_t(v >> 8) - (last >> 8)));
  return sym != 0;
}

ColorState::Last loadColor(const std::uint8_t* item, bool nir) {
  ColorState::Last c{};
  for (int i = 0; i < (nir ? 4 : 3); ++i) c[i] = loadLe<std::uint16_t>(item + 2 * i);
  return c;
}

}  // namespace

ColorDecoder::ColorDecoder(const std::uint8_t* first, std::uint32_t context, bool nir,
                           const std::array<LayerBytes, 2>& layers, bool skipRgb, bool skipNir,
                           SwitchRule rule)
    : nir_(nir),
      keepRgb_(!skipRgb),
      keepNir_(nir && !skipNir),
      decodeRgb_(!skipRgb && layers[0].size != 0),
      decodeNir_(nir && !skipNir && layers[1].size != 0),
      current_(context),
      rule_(rule) {
  if (decodeRgb_) layers_[0].start(layers[0].data, layers[0].size);
  if (decodeNir_) layers_[1].start(layers[1].data, layers[1].size);
  contexts_[context] = ColorState::start(loadColor(first, nir));
}

ColorDecoder::~ColorDecoder() = default;

void ColorDecoder::decode(std::uint8_t* item, std::uint32_t context) {
  ColorState::Last* last = enterContext(contexts_, current_, context, rule_);
  ColorState& s = *contexts_[current_];
  ColorState::Last c = *last;
  if (decodeRgb_) {
    if (!s.rgb) s.rgb.emplace();
    decodeRgb(layers_[0], *s.rgb, last->data(), c.data());
    std::copy(c.begin(), c.begin() + 3, last->begin());
  }
  if (decodeNir_) {
    if (!s.nir) s.nir.emplace();
    c[3] = decodeNir(layers_[1], *s.nir, (*last)[3]);
    (*last)[3] = c[3];
  }
  if (keepRgb_) {
    for (int i = 0; i < 3; ++i) storeLe(item + 2 * i, c[i]);
  }
  if (keepNir_) storeLe(item + 6, c[3]);
}

ColorEncoder::ColorEncoder(const std::uint8_t* first, std::uint32_t context, bool nir,
                           SwitchRule rule)
    : nir_(nir), current_(context), rule_(rule) {
  contexts_[context] = ColorState::start(loadColor(first, nir));
}

ColorEncoder::~ColorEncoder() = default;

void ColorEncoder::encode(const std::uint8_t* item, std::uint32_t context) {
  ColorState::Last* last = enterContext(contexts_, current_, context, rule_);
  ColorState& s = *contexts_[current_];
  const ColorState::Last c = loadColor(item, nir_);
  if (!s.rgb) s.rgb.emplace();
  layers_[0].changed |= encodeRgb(layers_[0].encoder, *s.rgb, last->data(), c.data());
  if (nir_) {
    if (!s.nir) s.nir.emplace();
    layers_[1].changed |= encodeNir(layers_[1].encoder, *s.nir, (*last)[3], c[3]);
  }
  *last = c;
}

void ColorEncoder::finish() {
  layers_[0].finish();
  if (nir_) layers_[1].finish();
}

void ColorEncoder::appendSizes(std::vector<std::uint8_t>& out) const {
  layers_[0].appendSize(out);
  if (nir_) layers_[1].appendSize(out);
}

void ColorEncoder::appendBytes(std::vector<std::uint8_t>& out) const {
  layers_[0].appendBytes(out);
  if (nir_) layers_[1].appendBytes(out);
}

// ------------------------------------------------------------ wavepacket

struct WavepacketState {
  using Last = std::array<std::uint8_t, kWavepacketBytes>;
  /// Copied from fresh models made once (as ChannelState::start).
  static std::unique_ptr<WavepacketState> start(const Last& from) {
    static const WavepacketState fresh;
    auto s = std::make_unique<WavepacketState>(fresh);
    s->last = from;
    return s;
  }
  Last last{};
  SymbolModel packetIndex{256};
  std::array<SymbolModel, 4> offsetDiff{SymbolModel(4), SymbolModel(4), SymbolModel(4),
                                        SymbolModel(4)};
  IntegerCompressor offset{32};
  IntegerCompressor packetSize{32};
  IntegerCompressor returnPoint{32};
  IntegerCompressor xyz{32, 3};
  std::int32_t lastOffsetDiff = 0;     ///< the last offset change coded as an integer
  std::uint32_t lastOffsetSymbol = 0;  ///< how the last offset was coded (the next one's context)
};

namespace {

// The descriptor after its index byte: offset of the waveform data, its
// size, the return point's location in it, and the parametric x, y, z
// (the floats as their bits).
struct Wavepacket {
  std::uint64_t offset;
  std::uint32_t size;
  std::int32_t returnPoint, x, y, z;
};

Wavepacket unpackWavepacket(const std::uint8_t* p) {
  return {loadLe<std::uint64_t>(p),     loadLe<std::uint32_t>(p + 8), loadLe<std::int32_t>(p + 12),
          loadLe<std::int32_t>(p + 16), loadLe<std::int32_t>(p + 20), loadLe<std::int32_t>(p + 24)};
}

void packWavepacket(const Wavepacket& w, std::uint8_t* p) {
  storeLe(p, w.offset);
  storeLe(p + 8, w.size);
  storeLe(p + 12, w.returnPoint);
  storeLe(p + 16, w.x);
  storeLe(p + 20, w.y);
  storeLe(p + 24, w.z);
}

WavepacketState::Last loadWavepacket(const std::uint8_t* item) {
  WavepacketState::Last w;
  std::memcpy(w.data(), item, w.size());
  return w;
}

}  // namespace

WavepacketDecoder::WavepacketDecoder(const std::uint8_t* first, std::uint32_t context,
                                     LayerBytes layer, SwitchRule rule)
    : decoded_(layer.size != 0), current_(context), rule_(rule) {
  if (decoded_) layer_.start(layer.data, layer.size);
  contexts_[context] = WavepacketState::start(loadWavepacket(first));
}

WavepacketDecoder::~WavepacketDecoder() = default;

// The offset is the last one (0), the one after the last packet (1), the
// last plus a coded difference (2), or a raw 64-bit value (3).
void WavepacketDecoder::decode(std::uint8_t* item, std::uint32_t context) {
  WavepacketState::Last* last = enterContext(contexts_, current_, context, rule_);
  WavepacketState& s = *contexts_[current_];
  if (!decoded_) {
    std::memcpy(item, last->data(), kWavepacketBytes);
    return;
  }
  item[0] = static_cast<std::uint8_t>(layer_.decodeSymbol(s.packetIndex));
  const Wavepacket before = unpackWavepacket(last->data() + 1);
  Wavepacket w{};
  s.lastOffsetSymbol = layer_.decodeSymbol(s.offsetDiff[s.lastOffsetSymbol]);
  switch (s.lastOffsetSymbol) {
    case 0: w.offset = before.offset; break;
    case 1: w.offset = before.offset + before.size; break;
    case 2:
      s.lastOffsetDiff = s.offset.decompress(layer_, s.lastOffsetDiff);
      w.offset = before.offset + static_cast<std::uint64_t>(std::int64_t{s.lastOffsetDiff});
      break;
    default: w.offset = layer_.readInt64(); break;
  }
  w.size = static_cast<std::uint32_t>(
      s.packetSize.decompress(layer_, static_cast<std::int32_t>(before.size)));
  w.returnPoint = s.returnPoint.decompress(layer_, before.returnPoint);
  w.x = s.xyz.decompress(layer_, before.x, 0);
  w.y = s.xyz.decompress(layer_, before.y, 1);
  w.z = s.xyz.decompress(layer_, before.z, 2);
  packWavepacket(w, item + 1);
  std::memcpy(last->data(), item, kWavepacketBytes);
}

WavepacketEncoder::WavepacketEncoder(const std::uint8_t* first, std::uint32_t context,
                                     SwitchRule rule)
    : current_(context), rule_(rule) {
  contexts_[context] = WavepacketState::start(loadWavepacket(first));
}

WavepacketEncoder::~WavepacketEncoder() = default;

void WavepacketEncoder::encode(const std::uint8_t* item, std::uint32_t context) {
  WavepacketState::Last* last = enterContext(contexts_, current_, context, rule_);
  WavepacketState& s = *contexts_[current_];
  layer_.changed |= std::memcmp(item, last->data(), kWavepacketBytes) != 0;
  ArithmeticEncoder& out = layer_.encoder;
  out.encodeSymbol(s.packetIndex, item[0]);
  const Wavepacket before = unpackWavepacket(last->data() + 1);
  const Wavepacket w = unpackWavepacket(item + 1);
  const auto diff64 = static_cast<std::int64_t>(w.offset - before.offset);
  const auto diff = static_cast<std::int32_t>(diff64);
  // "After the last packet" only where the decoder's sum gives this offset.
  const bool afterLast = w.offset == before.offset + before.size &&
                         before.size <= static_cast<std::uint32_t>(INT32_MAX);
  std::uint32_t sym = 3;
  if (diff64 == diff) sym = diff == 0 ? 0 : (afterLast ? 1 : 2);
  out.encodeSymbol(s.offsetDiff[s.lastOffsetSymbol], sym);
  s.lastOffsetSymbol = sym;
  if (sym == 2) {
    s.offset.compress(out, s.lastOffsetDiff, diff);
    s.lastOffsetDiff = diff;
  } else if (sym == 3) {
    out.writeInt64(w.offset);
  }
  s.packetSize.compress(out, static_cast<std::int32_t>(before.size),
                        static_cast<std::int32_t>(w.size));
  s.returnPoint.compress(out, before.returnPoint, w.returnPoint);
  s.xyz.compress(out, before.x, w.x, 0);
  s.xyz.compress(out, before.y, w.y, 1);
  s.xyz.compress(out, before.z, w.z, 2);
  std::memcpy(last->data(), item, kWavepacketBytes);
}

// ------------------------------------------------------------ extra bytes

struct BytesState {
  using Last = std::vector<std::uint8_t>;
  explicit BytesState(const Last& from) : last(from), models(from.size()) {}
  static std::unique_ptr<BytesState> start(const Last& from) {
    return std::make_unique<BytesState>(from);
  }
  Last last;
  std::vector<LazyModel> models;  ///< one per byte
};

BytesDecoder::BytesDecoder(const std::uint8_t* first, std::uint32_t context,
                           const std::vector<LayerBytes>& layers, SwitchRule rule)
    : layers_(layers.size()), decoded_(layers.size()), current_(context), rule_(rule) {
  for (std::size_t i = 0; i < layers.size(); ++i) {
    decoded_[i] = layers[i].size != 0;
    if (decoded_[i]) layers_[i].start(layers[i].data, layers[i].size);
  }
  contexts_[context] = BytesState::start(BytesState::Last(first, first + layers.size()));
}

BytesDecoder::~BytesDecoder() = default;

void BytesDecoder::decode(std::uint8_t* item, std::uint32_t context) {
  BytesState::Last* last = enterContext(contexts_, current_, context, rule_);
  BytesState& s = *contexts_[current_];
  std::uint8_t* l = last->data();
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    if (decoded_[i]) {
      l[i] = static_cast<std::uint8_t>(l[i] + layers_[i].decodeSymbol(s.models[i].get(256)));
    }
    item[i] = l[i];
  }
}

BytesEncoder::BytesEncoder(const std::uint8_t* first, std::uint32_t context, std::uint16_t count,
                           SwitchRule rule)
    : current_(context), rule_(rule) {
  layers_.reserve(count);
  for (std::uint16_t i = 0; i < count; ++i) layers_.push_back(std::make_unique<EncodedLayer>());
  contexts_[context] = BytesState::start(BytesState::Last(first, first + count));
}

BytesEncoder::~BytesEncoder() = default;

void BytesEncoder::encode(const std::uint8_t* item, std::uint32_t context) {
  BytesState::Last* last = enterContext(contexts_, current_, context, rule_);
  BytesState& s = *contexts_[current_];
  std::uint8_t* l = last->data();
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    const std::uint32_t diff = fold8(std::int32_t(item[i]) - l[i]);
    layers_[i]->encoder.encodeSymbol(s.models[i].get(256), diff);
    if (diff != 0) {
      layers_[i]->changed = true;
      l[i] = item[i];
    }
  }
}

void BytesEncoder::finish() {
  for (auto& layer : layers_) layer->finish();
}

void BytesEncoder::appendSizes(std::vector<std::uint8_t>& out) const {
  for (const auto& layer : layers_) layer->appendSize(out);
}

void BytesEncoder::appendBytes(std::vector<std::uint8_t>& out) const {
  for (const auto& layer : layers_) layer->appendBytes(out);
}

}  // namespace pbpr::io::laz::point14
