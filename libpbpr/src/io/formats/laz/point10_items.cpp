#include "io/formats/laz/point10_items.h"

#include <array>
#include <cstring>
#include <string>
#include <type_traits>

#include "io/formats/laz/point10_coders.h"

namespace pbpr::io::laz {
namespace {

// The optional items, in record order after point10.
enum Slot { GpsSlot, RgbSlot, WaveSlot, BytesSlot, kSlots };

// Where each item sits in the record; an absent item has size 0.
struct Point10Layout {
  std::uint16_t version = 2;
  std::array<std::size_t, kSlots> offset{};
  std::array<std::size_t, kSlots> size{};
  std::size_t recordLength = 0;
};

int slotOf(ItemType type) {
  switch (type) {
    case ItemType::GpsTime11: return GpsSlot;
    case ItemType::Rgb12: return RgbSlot;
    case ItemType::Wavepacket13: return WaveSlot;
    case ItemType::Byte: return BytesSlot;
    default: return -1;
  }
}

// point10 first, then each optional item at most once and in order; the
// items share point10's version but for wavepacket13, which has only 1.
Point10Layout layoutOf(const std::vector<Item>& items) {
  Point10Layout layout;
  layout.version = items.front().version;
  std::size_t at = items.front().size;
  int previous = -1;
  for (std::size_t i = 1; i < items.size(); ++i) {
    const Item& item = items[i];
    const int slot = slotOf(item.type);
    if (slot <= previous) {
      throw CodecError("item type " + std::to_string(static_cast<int>(item.type)) +
                       " is out of the point10 family's order (point10, gpstime11, rgb12, "
                       "wavepacket13, byte)");
    }
    const std::uint16_t expected = item.type == ItemType::Wavepacket13 ? 1 : layout.version;
    if (item.version != expected) {
      throw CodecError("item type " + std::to_string(static_cast<int>(item.type)) + " of version " +
                       std::to_string(item.version) + " beside point10 of version " +
                       std::to_string(layout.version));
    }
    previous = slot;
    layout.offset[static_cast<std::size_t>(slot)] = at;
    layout.size[static_cast<std::size_t>(slot)] = item.size;
    at += item.size;
  }
  layout.recordLength = at;
  return layout;
}

// An absent item: codes nothing.
struct NoItem {
  NoItem(const std::uint8_t*, std::size_t) {}
  void decode(ArithmeticDecoder&, std::uint8_t*) {}
  void encode(ArithmeticEncoder&, const std::uint8_t*) {}
};

// A coder taking the (first record, size) constructor every item gets.
template <class Coder>
struct Sized : Coder {
  Sized(const std::uint8_t* first, std::size_t) : Coder(first) {}
};

struct Version1 {
  using Point = Sized<Point10V1>;
  using Gps = Sized<GpsTime11V1>;
  using Rgb = Sized<Rgb12V1>;
  using Bytes = ByteV1;
};
struct Version2 {
  using Point = Sized<Point10V2>;
  using Gps = Sized<GpsTime11V2>;
  using Rgb = Sized<Rgb12V2>;
  using Bytes = ByteV2;
};

template <bool kPresent, class Coder>
using Optional = std::conditional_t<kPresent, Coder, NoItem>;

// The coders of one chunk, each reading and writing its item of the record.
template <class Family, bool kGps, bool kRgb, bool kWave, bool kBytes>
struct Coders {
  typename Family::Point point;
  Optional<kGps, typename Family::Gps> gps;
  Optional<kRgb, typename Family::Rgb> rgb;
  Optional<kWave, Sized<Wavepacket13V1>> wave;
  Optional<kBytes, typename Family::Bytes> bytes;
  const Point10Layout& l;

  Coders(const Point10Layout& layout, const std::uint8_t* first)
      : point(first, 20),
        gps(first + layout.offset[GpsSlot], layout.size[GpsSlot]),
        rgb(first + layout.offset[RgbSlot], layout.size[RgbSlot]),
        wave(first + layout.offset[WaveSlot], layout.size[WaveSlot]),
        bytes(first + layout.offset[BytesSlot], layout.size[BytesSlot]),
        l(layout) {}

  void decode(ArithmeticDecoder& dec, std::uint8_t* record) {
    point.decode(dec, record);
    gps.decode(dec, record + l.offset[GpsSlot]);
    rgb.decode(dec, record + l.offset[RgbSlot]);
    wave.decode(dec, record + l.offset[WaveSlot]);
    bytes.decode(dec, record + l.offset[BytesSlot]);
  }
  void encode(ArithmeticEncoder& enc, const std::uint8_t* record) {
    point.encode(enc, record);
    gps.encode(enc, record + l.offset[GpsSlot]);
    rgb.encode(enc, record + l.offset[RgbSlot]);
    wave.encode(enc, record + l.offset[WaveSlot]);
    bytes.encode(enc, record + l.offset[BytesSlot]);
  }
};

// Calls visit(present...) with one std::bool_constant per optional item,
// so that each combination of items gets a loop of direct calls.
template <class Visit, class... Chosen>
void withItems(const Point10Layout& l, Visit& visit, Chosen... chosen) {
  constexpr std::size_t kSlot = sizeof...(Chosen);
  if constexpr (kSlot == kSlots) {
    visit(chosen...);
  } else if (l.size[kSlot] != 0) {
    withItems(l, visit, chosen..., std::true_type{});
  } else {
    withItems(l, visit, chosen..., std::false_type{});
  }
}

template <class Family>
void decodeRecords(const Point10Layout& l, ArithmeticDecoder& dec, std::uint8_t* records,
                   std::uint32_t count) {
  auto run = [&](auto gps, auto rgb, auto wave, auto bytes) {
    Coders<Family, decltype(gps)::value, decltype(rgb)::value, decltype(wave)::value,
           decltype(bytes)::value>
        coders(l, records);
    for (std::uint32_t i = 1; i < count; ++i) {
      coders.decode(dec, records + static_cast<std::size_t>(i) * l.recordLength);
    }
  };
  withItems(l, run);
}

template <class Family>
void encodeRecords(const Point10Layout& l, ArithmeticEncoder& enc, const std::uint8_t* records,
                   std::uint32_t count) {
  auto run = [&](auto gps, auto rgb, auto wave, auto bytes) {
    Coders<Family, decltype(gps)::value, decltype(rgb)::value, decltype(wave)::value,
           decltype(bytes)::value>
        coders(l, records);
    for (std::uint32_t i = 1; i < count; ++i) {
      coders.encode(enc, records + static_cast<std::size_t>(i) * l.recordLength);
    }
  };
  withItems(l, run);
}

}  // namespace

bool isPoint10Family(const std::vector<Item>& items) {
  return !items.empty() && items.front().type == ItemType::Point10;
}

void decodePoint10Chunk(const std::vector<Item>& items, const std::uint8_t* data, std::size_t size,
                        std::uint32_t count, std::uint8_t* records) {
  const Point10Layout layout = layoutOf(items);
  if (count == 0) return;
  if (size < layout.recordLength) {
    throw CodecError("the chunk's " + std::to_string(size) + " bytes end inside its first " +
                     std::to_string(layout.recordLength) + "-byte record");
  }
  std::memcpy(records, data, layout.recordLength);
  // One point: the encoder's closing bytes follow, with nothing coded.
  if (count == 1) return;
  ArithmeticDecoder dec(data + layout.recordLength, size - layout.recordLength);
  if (layout.version == 1) {
    decodeRecords<Version1>(layout, dec, records, count);
  } else {
    decodeRecords<Version2>(layout, dec, records, count);
  }
  if (dec.bytesLeft() != 0) {
    throw CodecError(std::to_string(dec.bytesLeft()) + " bytes of the chunk are left after its " +
                     std::to_string(count) +
                     " points: the point count or the chunk's size is wrong");
  }
}

void encodePoint10Chunk(const std::vector<Item>& items, const std::uint8_t* records,
                        std::uint32_t count, std::vector<std::uint8_t>& out) {
  const Point10Layout layout = layoutOf(items);
  if (count == 0) return;
  out.insert(out.end(), records, records + layout.recordLength);
  ArithmeticEncoder enc(out);
  if (layout.version == 1) {
    encodeRecords<Version1>(layout, enc, records, count);
  } else {
    encodeRecords<Version2>(layout, enc, records, count);
  }
  enc.done();
}

}  // namespace pbpr::io::laz
