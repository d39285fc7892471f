#include "io/formats/laz/point14_items.h"

#include <array>
#include <cstring>
#include <optional>
#include <string>

#include "io/formats/laz/extra14_coders.h"
#include "io/formats/laz/point14_coder.h"

namespace pbpr::io::laz {

using point14::LayerBytes;

namespace {

// Where a layered record keeps each item (byte offsets; -1: absent), and
// where its layers start in the chunk's list of layers.
struct Layout {
  std::size_t recordLength = 0;
  std::size_t layers = 0;
  int color = -1;
  bool nir = false;
  int wavepacket = -1;
  int bytes = -1;
  std::uint16_t byteCount = 0;
  std::size_t colorLayer = 0, wavepacketLayer = 0, bytesLayer = 0;
  point14::SwitchRule colorRule{}, wavepacketRule{}, bytesRule{};
};

const char* itemName(ItemType t) {
  switch (t) {
    case ItemType::Point14: return "point14";
    case ItemType::Rgb14: return "rgb14";
    case ItemType::RgbNir14: return "rgbnir14";
    case ItemType::Wavepacket14: return "wavepacket14";
    case ItemType::Byte14: return "byte14";
    default: return nullptr;
  }
}

std::string describe(const Item& item) {
  const char* name = itemName(item.type);
  const std::string what =
      name ? std::string(name) : "item type " + std::to_string(static_cast<unsigned>(item.type));
  return what + " (" + std::to_string(item.size) + " bytes, version " +
         std::to_string(item.version) + ")";
}

// The item's fixed size, 0 for byte14 (any size from 1), -1 when it is no
// item of the layered family.
int expectedSize(ItemType t) {
  switch (t) {
    case ItemType::Point14: return point14::kPointBytes;
    case ItemType::Rgb14: return point14::kRgbBytes;
    case ItemType::RgbNir14: return point14::kRgbNirBytes;
    case ItemType::Wavepacket14: return point14::kWavepacketBytes;
    case ItemType::Byte14: return 0;
    default: return -1;
  }
}

// Layers of an item in a chunk.
std::size_t layerCount(const Item& item) {
  switch (item.type) {
    case ItemType::Point14: return point14::kLayerCount;
    case ItemType::RgbNir14: return 2;
    case ItemType::Byte14: return item.size;
    default: return 1;
  }
}

void placeItem(const Item& item, Layout& layout) {
  auto once = [&](bool taken) {
    if (taken) throw CodecError("a layered item list with a second " + describe(item));
  };
  const int at = static_cast<int>(layout.recordLength);
  const auto rule =
      item.version == 3 ? point14::SwitchRule::Version3 : point14::SwitchRule::Version4;
  switch (item.type) {
    case ItemType::Rgb14:
    case ItemType::RgbNir14:
      once(layout.color >= 0);
      layout.color = at;
      layout.nir = item.type == ItemType::RgbNir14;
      layout.colorLayer = layout.layers;
      layout.colorRule = rule;
      break;
    case ItemType::Wavepacket14:
      once(layout.wavepacket >= 0);
      layout.wavepacket = at;
      layout.wavepacketLayer = layout.layers;
      layout.wavepacketRule = rule;
      break;
    default:
      once(layout.bytes >= 0);
      layout.bytes = at;
      layout.byteCount = item.size;
      layout.bytesLayer = layout.layers;
      layout.bytesRule = rule;
      break;
  }
}

Layout layoutOf(const std::vector<Item>& items) {
  if (items.empty() || items.front().type != ItemType::Point14) {
    throw CodecError("a layered item list that does not start with point14");
  }
  Layout layout;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const Item& item = items[i];
    const int size = expectedSize(item.type);
    if (size < 0 || (i > 0 && item.type == ItemType::Point14)) {
      throw CodecError("a layered item list with " + describe(item));
    }
    if (item.version != 3 && item.version != 4) {
      throw CodecError("unknown item version: " + describe(item));
    }
    if ((size > 0 && item.size != size) || item.size == 0) {
      throw CodecError("a wrong item size: " + describe(item));
    }
    if (i > 0) placeItem(item, layout);
    layout.recordLength += item.size;
    layout.layers += layerCount(item);
  }
  return layout;
}

// Reads a chunk's bytes front to back, refusing to pass its end.
class ChunkReader {
 public:
  ChunkReader(const std::uint8_t* data, std::size_t size) : data_(data), left_(size) {}
  const std::uint8_t* take(std::size_t n, const char* what) {
    if (n > left_) {
      throw CodecError(std::string("the chunk ends inside ") + what + " (" + std::to_string(n) +
                       " bytes, " + std::to_string(left_) + " left)");
    }
    const std::uint8_t* p = data_;
    data_ += n;
    left_ -= n;
    return p;
  }
  std::uint32_t u32(const char* what) { return point14::loadLe<std::uint32_t>(take(4, what)); }
  std::size_t left() const { return left_; }

 private:
  const std::uint8_t* data_;
  std::size_t left_;
};

// The chunk's layers, item by item in the item order.
std::vector<LayerBytes> readLayers(const Layout& layout, ChunkReader& in) {
  std::vector<LayerBytes> layers(layout.layers);
  for (LayerBytes& layer : layers) layer.size = in.u32("the layers' byte counts");
  for (LayerBytes& layer : layers) layer.data = in.take(layer.size, "the layers' bytes");
  return layers;
}

// The decoders of one chunk's items, driven point by point.
struct ChunkDecoders {
  ChunkDecoders(const Layout& layout, const std::uint8_t* first,
                const std::vector<LayerBytes>& layers, const LayerSkip& skip)
      : layout_(layout), point(first, pointLayers(layers), skip.gpsTime) {
    const std::uint32_t context = point.itemContext();
    if (layout.color >= 0 && (!skip.rgb || (layout.nir && !skip.nir))) {
      const std::size_t at = layout.colorLayer;
      const std::array<LayerBytes, 2> colorLayers{layers[at],
                                                  layout.nir ? layers[at + 1] : LayerBytes{}};
      color.emplace(first + layout.color, context, layout.nir, colorLayers, skip.rgb, skip.nir,
                    layout.colorRule);
    }
    if (layout.wavepacket >= 0 && !skip.wavepacket) {
      wavepacket.emplace(first + layout.wavepacket, context, layers[layout.wavepacketLayer],
                         layout.wavepacketRule);
    }
    if (layout.bytes >= 0 && !skip.extraBytes) {
      const auto from = layers.begin() + static_cast<std::ptrdiff_t>(layout.bytesLayer);
      bytes.emplace(first + layout.bytes, context,
                    std::vector<LayerBytes>(from, from + layout.byteCount), layout.bytesRule);
    }
  }

  static std::array<LayerBytes, point14::kLayerCount> pointLayers(
      const std::vector<LayerBytes>& layers) {
    std::array<LayerBytes, point14::kLayerCount> p;
    std::copy(layers.begin(), layers.begin() + point14::kLayerCount, p.begin());
    return p;
  }

  void decode(std::uint8_t* record) {
    point.decode(record);
    const std::uint32_t context = point.itemContext();
    if (color) color->decode(record + layout_.color, context);
    if (wavepacket) wavepacket->decode(record + layout_.wavepacket, context);
    if (bytes) bytes->decode(record + layout_.bytes, context);
  }

  const Layout& layout_;
  point14::PointDecoder point;
  std::optional<point14::ColorDecoder> color;
  std::optional<point14::WavepacketDecoder> wavepacket;
  std::optional<point14::BytesDecoder> bytes;
};

// The first record as the decoded records give it: skipped fields zero.
void zeroSkipped(const Layout& layout, const LayerSkip& skip, std::uint8_t* record) {
  if (skip.gpsTime) std::memset(record + point14::kGpsTimeOffset, 0, 8);
  if (layout.color >= 0 && skip.rgb) std::memset(record + layout.color, 0, 6);
  if (layout.color >= 0 && layout.nir && skip.nir) std::memset(record + layout.color + 6, 0, 2);
  if (layout.wavepacket >= 0 && skip.wavepacket) {
    std::memset(record + layout.wavepacket, 0, point14::kWavepacketBytes);
  }
  if (layout.bytes >= 0 && skip.extraBytes) std::memset(record + layout.bytes, 0, layout.byteCount);
}

bool skipsAny(const LayerSkip& s) {
  return s.gpsTime || s.rgb || s.nir || s.wavepacket || s.extraBytes;
}

}  // namespace

std::vector<Item> layeredItems(int pointFormat, std::uint16_t extraBytes) {
  if (pointFormat < 6 || pointFormat > 10) {
    throw CodecError("point format " + std::to_string(pointFormat) + " has no layered items");
  }
  std::vector<Item> items{{ItemType::Point14, point14::kPointBytes, 3}};
  if (pointFormat == 7) items.push_back({ItemType::Rgb14, point14::kRgbBytes, 3});
  if (pointFormat == 8 || pointFormat == 10) {
    items.push_back({ItemType::RgbNir14, point14::kRgbNirBytes, 3});
  }
  if (pointFormat >= 9) items.push_back({ItemType::Wavepacket14, point14::kWavepacketBytes, 3});
  if (extraBytes != 0) items.push_back({ItemType::Byte14, extraBytes, 3});
  return items;
}

bool isLayered(const std::vector<Item>& items) {
  return !items.empty() && items.front().type == ItemType::Point14;
}

std::size_t layeredRecordLength(const std::vector<Item>& items) {
  return layoutOf(items).recordLength;
}

void decodeLayeredChunk(const std::vector<Item>& items, const std::uint8_t* data, std::size_t size,
                        std::uint32_t count, std::uint8_t* records, const LayerSkip& skip) {
  const Layout layout = layoutOf(items);
  if (count == 0) return;
  const std::size_t length = layout.recordLength;
  ChunkReader in(data, size);
  const std::uint8_t* first = in.take(length, "its first point");
  const std::uint32_t stored = in.u32("its point count");
  if (stored != count) {
    throw CodecError("the chunk holds " + std::to_string(stored) + " points, not " +
                     std::to_string(count));
  }
  const std::vector<LayerBytes> layers = readLayers(layout, in);
  // LASzip writes the chunks back to back: bytes past the layers are the
  // next chunk's, so the chunk table's size for this one is wrong.
  if (in.left() != 0) {
    throw CodecError("the chunk's layers end " + std::to_string(in.left()) +
                     " bytes before the chunk does");
  }
  if (skipsAny(skip)) std::memset(records, 0, length * count);
  std::memcpy(records, first, length);
  zeroSkipped(layout, skip, records);
  if (count == 1) return;
  ChunkDecoders decoders(layout, first, layers, skip);
  for (std::uint32_t i = 1; i < count; ++i) decoders.decode(records + i * length);
}

namespace {

// The encoders of one chunk's items; sizes and bytes go out in item order.
struct ChunkEncoders {
  ChunkEncoders(const Layout& layout, const std::uint8_t* first) : layout_(layout), point(first) {
    const std::uint32_t context = point.itemContext();
    if (layout.color >= 0)
      color.emplace(first + layout.color, context, layout.nir, layout.colorRule);
    if (layout.wavepacket >= 0) {
      wavepacket.emplace(first + layout.wavepacket, context, layout.wavepacketRule);
    }
    if (layout.bytes >= 0) {
      bytes.emplace(first + layout.bytes, context, layout.byteCount, layout.bytesRule);
    }
  }

  void encode(const std::uint8_t* record) {
    point.encode(record);
    const std::uint32_t context = point.itemContext();
    if (color) color->encode(record + layout_.color, context);
    if (wavepacket) wavepacket->encode(record + layout_.wavepacket, context);
    if (bytes) bytes->encode(record + layout_.bytes, context);
  }

  void finish(const std::vector<Item>& items, std::vector<std::uint8_t>& out) {
    point.finish();
    if (color) color->finish();
    if (wavepacket) wavepacket->finish();
    if (bytes) bytes->finish();
    for (int pass = 0; pass < 2; ++pass) {
      for (const Item& item : items) append(item.type, pass == 0, out);
    }
  }

  void append(ItemType type, bool sizes, std::vector<std::uint8_t>& out) const {
    switch (type) {
      case ItemType::Point14: sizes ? point.appendSizes(out) : point.appendBytes(out); break;
      case ItemType::Rgb14:
      case ItemType::RgbNir14: sizes ? color->appendSizes(out) : color->appendBytes(out); break;
      case ItemType::Wavepacket14:
        sizes ? wavepacket->appendSizes(out) : wavepacket->appendBytes(out);
        break;
      default: sizes ? bytes->appendSizes(out) : bytes->appendBytes(out); break;
    }
  }

  const Layout& layout_;
  point14::PointEncoder point;
  std::optional<point14::ColorEncoder> color;
  std::optional<point14::WavepacketEncoder> wavepacket;
  std::optional<point14::BytesEncoder> bytes;
};

}  // namespace

void encodeLayeredChunk(const std::vector<Item>& items, const std::uint8_t* records,
                        std::uint32_t count, std::vector<std::uint8_t>& out) {
  const Layout layout = layoutOf(items);
  if (count == 0) return;
  const std::size_t length = layout.recordLength;
  out.insert(out.end(), records, records + length);
  ChunkEncoders encoders(layout, records);
  for (std::uint32_t i = 1; i < count; ++i) encoders.encode(records + i * length);
  std::uint8_t le[4];
  point14::storeLe(le, count);
  out.insert(out.end(), le, le + 4);
  encoders.finish(items, out);
}

}  // namespace pbpr::io::laz
