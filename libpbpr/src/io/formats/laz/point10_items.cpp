#include "io/formats/laz/point10_items.h"

#include <cstring>
#include <string>
#include <type_traits>

#include "io/formats/laz/point10_coders.h"

namespace pbpr::io::laz {
namespace {

// Where each item sits in the record; an absent item has size 0.
struct Point10Layout {
  std::uint16_t version = 2;
  std::size_t gpsOffset = 0;
  std::size_t gpsSize = 0;
  std::size_t rgbOffset = 0;
  std::size_t rgbSize = 0;
  std::size_t bytesOffset = 0;
  std::size_t bytesSize = 0;
  std::size_t recordLength = 0;
};

Point10Layout layoutOf(const std::vector<Item>& items) {
  Point10Layout layout;
  layout.version = items.front().version;
  std::size_t offset = 0;
  int order = 0;  // point10, gpstime11, rgb12, byte: each after the ones before
  for (const Item& item : items) {
    const int rank = item.type == ItemType::Point10     ? 1
                     : item.type == ItemType::GpsTime11 ? 2
                     : item.type == ItemType::Rgb12     ? 3
                     : item.type == ItemType::Byte      ? 4
                                                        : 0;
    if (item.type == ItemType::Wavepacket13) {
      throw CodecError("wavepacket13 items (point formats 4 and 5) are not decoded");
    }
    if (rank <= order) {
      throw CodecError("item type " + std::to_string(static_cast<int>(item.type)) +
                       " is out of the point10 family's order (point10, gpstime11, rgb12, byte)");
    }
    if (item.version != layout.version) {
      throw CodecError("point10 items of versions " + std::to_string(layout.version) + " and " +
                       std::to_string(item.version) + " in one record");
    }
    order = rank;
    if (rank == 2) layout.gpsOffset = offset, layout.gpsSize = item.size;
    if (rank == 3) layout.rgbOffset = offset, layout.rgbSize = item.size;
    if (rank == 4) layout.bytesOffset = offset, layout.bytesSize = item.size;
    offset += item.size;
  }
  layout.recordLength = offset;
  return layout;
}

// An absent item: codes nothing.
struct NoItem {
  NoItem(const std::uint8_t*, std::size_t) {}
  void decode(ArithmeticDecoder&, std::uint8_t*) {}
  void encode(ArithmeticEncoder&, const std::uint8_t*) {}
};

// A coder taking the constructor the chunk loop gives every item.
template <class Coder>
struct Sized : Coder {
  Sized(const std::uint8_t* first, std::size_t) : Coder(first) {}
};
template <>
struct Sized<ByteV2> : ByteV2 {
  using ByteV2::ByteV2;
};

struct Version2 {
  using Point = Sized<Point10V2>;
  using Gps = Sized<GpsTime11V2>;
  using Rgb = Sized<Rgb12V2>;
  using Bytes = Sized<ByteV2>;
};

template <class Family, bool kGps, bool kRgb, bool kBytes>
struct Coders {
  typename Family::Point point;
  std::conditional_t<kGps, typename Family::Gps, NoItem> gps;
  std::conditional_t<kRgb, typename Family::Rgb, NoItem> rgb;
  std::conditional_t<kBytes, typename Family::Bytes, NoItem> bytes;

  Coders(const Point10Layout& l, const std::uint8_t* first)
      : point(first, 20),
        gps(first + l.gpsOffset, l.gpsSize),
        rgb(first + l.rgbOffset, l.rgbSize),
        bytes(first + l.bytesOffset, l.bytesSize) {}
};

template <class Family, bool kGps, bool kRgb, bool kBytes>
void decodeRecords(const Point10Layout& l, ArithmeticDecoder& dec, std::uint8_t* records,
                   std::uint32_t count) {
  Coders<Family, kGps, kRgb, kBytes> c(l, records);
  for (std::uint32_t i = 1; i < count; ++i) {
    std::uint8_t* record = records + static_cast<std::size_t>(i) * l.recordLength;
    c.point.decode(dec, record);
    c.gps.decode(dec, record + l.gpsOffset);
    c.rgb.decode(dec, record + l.rgbOffset);
    c.bytes.decode(dec, record + l.bytesOffset);
  }
}

template <class Family, bool kGps, bool kRgb, bool kBytes>
void encodeRecords(const Point10Layout& l, ArithmeticEncoder& enc, const std::uint8_t* records,
                   std::uint32_t count) {
  Coders<Family, kGps, kRgb, kBytes> c(l, records);
  for (std::uint32_t i = 1; i < count; ++i) {
    const std::uint8_t* record = records + static_cast<std::size_t>(i) * l.recordLength;
    c.point.encode(enc, record);
    c.gps.encode(enc, record + l.gpsOffset);
    c.rgb.encode(enc, record + l.rgbOffset);
    c.bytes.encode(enc, record + l.bytesOffset);
  }
}

// Calls visit(gps, rgb, bytes) with std::bool_constant arguments, so that
// each combination of items gets a per-point loop of direct calls.
template <class Visit>
void withItemFlags(const Point10Layout& l, Visit&& visit) {
  using T = std::true_type;
  using F = std::false_type;
  switch ((l.gpsSize ? 4 : 0) | (l.rgbSize ? 2 : 0) | (l.bytesSize ? 1 : 0)) {
    case 0: return visit(F{}, F{}, F{});
    case 1: return visit(F{}, F{}, T{});
    case 2: return visit(F{}, T{}, F{});
    case 3: return visit(F{}, T{}, T{});
    case 4: return visit(T{}, F{}, F{});
    case 5: return visit(T{}, F{}, T{});
    case 6: return visit(T{}, T{}, F{});
    default: return visit(T{}, T{}, T{});
  }
}

template <class Family>
void decodeFamily(const Point10Layout& l, ArithmeticDecoder& dec, std::uint8_t* records,
                  std::uint32_t count) {
  withItemFlags(l, [&](auto gps, auto rgb, auto bytes) {
    decodeRecords<Family, decltype(gps)::value, decltype(rgb)::value, decltype(bytes)::value>(
        l, dec, records, count);
  });
}

template <class Family>
void encodeFamily(const Point10Layout& l, ArithmeticEncoder& enc, const std::uint8_t* records,
                  std::uint32_t count) {
  withItemFlags(l, [&](auto gps, auto rgb, auto bytes) {
    encodeRecords<Family, decltype(gps)::value, decltype(rgb)::value, decltype(bytes)::value>(
        l, enc, records, count);
  });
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
  if (layout.version == 1) throw CodecError("point10 items of version 1 are not decoded");
  decodeFamily<Version2>(layout, dec, records, count);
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
  if (layout.version != 2) {
    throw CodecError("point10 items are encoded as version 2 only (asked for version " +
                     std::to_string(layout.version) + ")");
  }
  out.insert(out.end(), records, records + layout.recordLength);
  ArithmeticEncoder enc(out);
  encodeFamily<Version2>(layout, enc, records, count);
  enc.done();
}

}  // namespace pbpr::io::laz
