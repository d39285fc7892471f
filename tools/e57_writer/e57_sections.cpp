#include <algorithm>
#include <stdexcept>
#include <utility>

#include "e57_sections.h"

namespace pbpr::test::e57_detail {
namespace {

constexpr std::size_t kSectionHeaderBytes = 32;
constexpr std::size_t kDataPacketHeaderBytes = 6;  // type, flags, length - 1, stream count
constexpr std::size_t kIndexPacketHeaderBytes = 16;
constexpr std::size_t kMaxIndexEntries = 2048;

// One field's byte stream: values packed least significant bit first, one
// continuous bit sequence over all packets. A packet takes the whole bytes
// written so far; the bits of a record cut by the packet's end wait for
// the next packet (as the standard's streams continue from packet to
// packet).
class BitStream {
 public:
  void put(std::uint64_t value, int bits) {
    while (bits > 0) {
      const int n = std::min(bits, 56);
      const std::uint64_t mask = n == 64 ? ~0ull : (1ull << n) - 1;
      pending_ |= (value & mask) << pendingBits_;
      pendingBits_ += n;
      value = n < 64 ? value >> n : 0;
      bits -= n;
      while (pendingBits_ >= 8) {
        bytes_.push_back(static_cast<char>(pending_ & 0xff));
        pending_ >>= 8;
        pendingBits_ -= 8;
      }
    }
  }
  void putBytes(const void* data, std::size_t n) {
    bytes_.append(static_cast<const char*>(data), n);  // Float streams stay byte-aligned
  }
  /// The stream's last bits, zero-filled to a byte.
  void flush() {
    if (pendingBits_ > 0) bytes_.push_back(static_cast<char>(pending_ & 0xff));
    pending_ = 0;
    pendingBits_ = 0;
  }
  std::string take() { return std::exchange(bytes_, std::string()); }

 private:
  std::string bytes_;
  std::uint64_t pending_ = 0;
  int pendingBits_ = 0;
};

std::size_t recordsPerPacket(const E57Scan& layout, std::uint64_t recordCount) {
  if (layout.recordsPerPacket > 0) return layout.recordsPerPacket;
  std::uint64_t bitsPerRecord = 0;
  for (const E57Field& f : layout.fields) bitsPerRecord += static_cast<std::uint64_t>(f.bits());
  const std::size_t n = layout.fields.size();
  // A stream holds at most one byte beyond its records' whole bytes (the
  // cut record's bits), and the packet is padded to 4 bytes.
  const std::size_t overhead = kDataPacketHeaderBytes + 2 * n + n + 3;
  if (layout.maxPacketBytes <= overhead || layout.maxPacketBytes > 65536) {
    throw std::invalid_argument("e57_writer: maxPacketBytes must lie in (overhead, 65536]");
  }
  if (bitsPerRecord == 0) return static_cast<std::size_t>(std::max<std::uint64_t>(recordCount, 1));
  const std::uint64_t r = (layout.maxPacketBytes - overhead) * 8 / bitsPerRecord;
  if (r == 0) throw std::invalid_argument("e57_writer: one record does not fit a packet");
  return static_cast<std::size_t>(r);
}

int fieldIndex(const E57Scan& layout, const char* name) {
  for (std::size_t k = 0; k < layout.fields.size(); ++k) {
    if (layout.fields[k].name == name) return static_cast<int>(k);
  }
  return -1;
}

// The field indices the summary reads, -1 where absent.
struct SummaryFields {
  int x, y, z, cartesianInvalid, range, azimuth, elevation, sphericalInvalid, row, column, returns;
  explicit SummaryFields(const E57Scan& s)
      : x(fieldIndex(s, "cartesianX")),
        y(fieldIndex(s, "cartesianY")),
        z(fieldIndex(s, "cartesianZ")),
        cartesianInvalid(fieldIndex(s, "cartesianInvalidState")),
        range(fieldIndex(s, "sphericalRange")),
        azimuth(fieldIndex(s, "sphericalAzimuth")),
        elevation(fieldIndex(s, "sphericalElevation")),
        sphericalInvalid(fieldIndex(s, "sphericalInvalidState")),
        row(fieldIndex(s, "rowIndex")),
        column(fieldIndex(s, "columnIndex")),
        returns(fieldIndex(s, "returnIndex")) {}
};

double valueOf(const E57Field& f, const RecordSource& source, std::size_t k, std::size_t i) {
  switch (f.kind) {
    case E57FieldKind::FloatDouble: return source.floatAt(k, i);
    case E57FieldKind::FloatSingle: return static_cast<float>(source.floatAt(k, i));
    case E57FieldKind::Integer: return static_cast<double>(source.rawAt(k, i));
    case E57FieldKind::ScaledInteger:
      return static_cast<double>(source.rawAt(k, i)) * f.scale + f.offset;
  }
  return 0.0;
}

void summarise(const E57Scan& layout, const SummaryFields& at, const RecordSource& source,
               std::size_t count, ScanSummary& s) {
  const auto v = [&](int k, std::size_t i) {
    return valueOf(layout.fields[static_cast<std::size_t>(k)], source, static_cast<std::size_t>(k),
                   i);
  };
  for (std::size_t i = 0; i < count; ++i) {
    if (at.x >= 0 && at.y >= 0 && at.z >= 0 &&
        (at.cartesianInvalid < 0 || v(at.cartesianInvalid, i) == 0.0)) {
      s.x.add(v(at.x, i));
      s.y.add(v(at.y, i));
      s.z.add(v(at.z, i));
    }
    if (at.range >= 0 && at.azimuth >= 0 && at.elevation >= 0 &&
        (at.sphericalInvalid < 0 || v(at.sphericalInvalid, i) == 0.0)) {
      s.range.add(v(at.range, i));
      s.azimuth.add(v(at.azimuth, i));
      s.elevation.add(v(at.elevation, i));
    }
    if (at.row >= 0) s.row.add(v(at.row, i));
    if (at.column >= 0) s.column.add(v(at.column, i));
    if (at.returns >= 0) s.returns.add(v(at.returns, i));
  }
}

void encodeRecords(const E57Scan& layout, const RecordSource& source, std::size_t count,
                   std::vector<BitStream>& streams) {
  for (std::size_t k = 0; k < layout.fields.size(); ++k) {
    const E57Field& f = layout.fields[k];
    BitStream& out = streams[k];
    if (f.kind == E57FieldKind::FloatDouble) {
      for (std::size_t i = 0; i < count; ++i) {
        const double d = source.floatAt(k, i);
        out.putBytes(&d, sizeof d);
      }
    } else if (f.kind == E57FieldKind::FloatSingle) {
      for (std::size_t i = 0; i < count; ++i) {
        const auto s = static_cast<float>(source.floatAt(k, i));
        out.putBytes(&s, sizeof s);
      }
    } else {
      const int bits = f.bits();
      for (std::size_t i = 0; i < count; ++i) {
        const std::int64_t raw = source.rawAt(k, i);
        if (raw < f.minimum || raw > f.maximum) {
          throw std::invalid_argument("e57_writer: " + f.name + " value " + std::to_string(raw) +
                                      " outside its minimum and maximum");
        }
        // Two's-complement difference: exact for any range of 64 bits.
        const std::uint64_t stored =
            static_cast<std::uint64_t>(raw) - static_cast<std::uint64_t>(f.minimum);
        if (bits > 0) out.put(stored, bits);
      }
    }
  }
}

// A data packet of the streams' bytes so far; returns its logical offset.
std::uint64_t writeDataPacket(PagedWriter& out, const E57Scan& layout,
                              std::vector<BitStream>& streams) {
  std::vector<std::string> bytes;
  std::size_t length = kDataPacketHeaderBytes + 2 * streams.size();
  for (BitStream& s : streams) {
    bytes.push_back(s.take());
    length += bytes.back().size();
  }
  const std::size_t padded = (length + 3) / 4 * 4;
  if (padded > layout.maxPacketBytes) throw std::logic_error("e57_writer: packet over its limit");
  std::string packet;
  packet.reserve(padded);
  packet.push_back(1);  // data packet
  packet.push_back(0);  // flags
  putLe<std::uint16_t>(packet, static_cast<std::uint16_t>(padded - 1));
  putLe<std::uint16_t>(packet, static_cast<std::uint16_t>(streams.size()));
  for (const std::string& b : bytes)
    putLe<std::uint16_t>(packet, static_cast<std::uint16_t>(b.size()));
  for (const std::string& b : bytes) packet += b;
  packet.resize(padded, '\0');
  const std::uint64_t at = out.logicalPosition();
  out.write(packet);
  return at;
}

// An empty packet: its type, a reserved byte, its length - 1, zeros.
void writeEmptyPacket(PagedWriter& out, std::size_t bytes) {
  if (bytes < 4 || bytes > 65536 || bytes % 4 != 0) {
    throw std::invalid_argument("e57_writer: an empty packet is 4 to 65536 bytes, a multiple of 4");
  }
  std::string packet;
  packet.push_back(2);  // empty packet
  packet.push_back(0);
  putLe<std::uint16_t>(packet, static_cast<std::uint16_t>(bytes - 1));
  packet.resize(bytes, '\0');
  out.write(packet);
}

struct IndexEntry {
  std::uint64_t record;
  std::uint64_t physical;
};

// One index packet of level 0: entries for every k-th data packet, at most
// the 2048 a packet holds.
void writeIndexPacket(PagedWriter& out, const std::vector<IndexEntry>& packets) {
  const std::size_t step = (packets.size() + kMaxIndexEntries - 1) / kMaxIndexEntries;
  std::string entries;
  std::size_t count = 0;
  for (std::size_t i = 0; i < packets.size(); i += std::max<std::size_t>(step, 1)) {
    putLe<std::uint64_t>(entries, packets[i].record);
    putLe<std::uint64_t>(entries, packets[i].physical);
    ++count;
  }
  std::string packet;
  packet.push_back(0);  // index packet
  packet.push_back(0);
  putLe<std::uint16_t>(packet,
                       static_cast<std::uint16_t>(kIndexPacketHeaderBytes + entries.size() - 1));
  putLe<std::uint16_t>(packet, static_cast<std::uint16_t>(count));
  packet.push_back(0);  // index level
  packet.append(9, '\0');
  out.write(packet + entries);
}

}  // namespace

ScanSummary writeSection(PagedWriter& out, const E57Scan& layout, std::uint64_t recordCount,
                         RecordSource& source) {
  out.alignTo(8);
  ScanSummary summary;
  summary.recordCount = recordCount;
  const std::uint64_t start = out.logicalPosition();
  summary.fileOffset = physicalOffset(start);
  out.zeros(kSectionHeaderBytes);  // patched below
  const std::size_t perPacket = recordsPerPacket(layout, recordCount);
  const SummaryFields at(layout);
  std::vector<BitStream> streams(layout.fields.size());
  std::vector<IndexEntry> packets;
  std::uint64_t first = 0;
  do {
    const auto count =
        static_cast<std::size_t>(std::min<std::uint64_t>(perPacket, recordCount - first));
    source.load(first, count);
    encodeRecords(layout, source, count, streams);
    summarise(layout, at, source, count, summary);
    if (first + count == recordCount) {
      for (BitStream& s : streams) s.flush();
    }
    packets.push_back({first, physicalOffset(writeDataPacket(out, layout, streams))});
    if (layout.emptyPacketBytes > 0) writeEmptyPacket(out, layout.emptyPacketBytes);
    first += count;
  } while (first < recordCount);
  std::uint64_t indexPhysical = 0;
  if (layout.indexPacket) {
    indexPhysical = physicalOffset(out.logicalPosition());
    writeIndexPacket(out, packets);
  }
  std::string header;
  header.push_back(1);  // compressed-vector section
  header.append(7, '\0');
  putLe<std::uint64_t>(header, out.logicalPosition() - start);
  putLe<std::uint64_t>(header, packets.front().physical);
  putLe<std::uint64_t>(header, indexPhysical);
  out.patch(start, header.data(), header.size());
  return summary;
}

}  // namespace pbpr::test::e57_detail
