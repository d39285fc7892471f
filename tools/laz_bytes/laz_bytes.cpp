#include "laz_bytes.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "io/formats/laz/laz_codec.h"

namespace pbpr::test {
namespace {

using io::laz::Item;
using io::laz::ItemType;

constexpr std::size_t kVlrHeaderBytes = 54;

template <typename T>
T get(const std::string& s, std::size_t at) {
  if (at + sizeof(T) > s.size())
    throw std::runtime_error("laz_bytes: the file ends at byte " + std::to_string(s.size()));
  T v;
  std::memcpy(&v, s.data() + at, sizeof v);
  return v;
}

template <typename T>
void put(std::string& s, std::size_t at, T v) {
  std::memcpy(&s[at], &v, sizeof v);
}

template <typename T>
void append(std::string& s, T v) {
  s.append(reinterpret_cast<const char*>(&v), sizeof v);
}

struct LasFacts {
  std::size_t headerSize = 0;
  std::size_t pointData = 0;
  std::uint32_t vlrs = 0;
  int pointFormat = 0;
  int recordLength = 0;
  int minor = 0;
  std::uint64_t points = 0;
  std::uint64_t evlrOffset = 0;  ///< 0: none
};

LasFacts lasFacts(const std::string& las) {
  if (las.compare(0, 4, "LASF") != 0) throw std::runtime_error("laz_bytes: not a LAS file");
  LasFacts f;
  f.minor = static_cast<unsigned char>(las.at(25));
  f.headerSize = get<std::uint16_t>(las, 94);
  f.pointData = get<std::uint32_t>(las, 96);
  f.vlrs = get<std::uint32_t>(las, 100);
  f.pointFormat = static_cast<unsigned char>(las.at(104)) & 0x3f;
  f.recordLength = get<std::uint16_t>(las, 105);
  f.points = get<std::uint32_t>(las, 107);
  if (f.minor >= 4) {
    if (get<std::uint32_t>(las, 243) != 0) f.evlrOffset = get<std::uint64_t>(las, 235);
    if (const auto count64 = get<std::uint64_t>(las, 247); count64 != 0) f.points = count64;
  }
  return f;
}

// The items LASzip writes for a point format and its extra bytes.
std::vector<Item> itemsFor(int format, int recordLength, int point10Version) {
  const auto v10 = static_cast<std::uint16_t>(point10Version);
  std::vector<Item> items;
  if (format <= 5) {
    items.push_back({ItemType::Point10, 20, v10});
    if (format != 0 && format != 2) items.push_back({ItemType::GpsTime11, 8, v10});
    if (format == 2 || format == 3 || format == 5) items.push_back({ItemType::Rgb12, 6, v10});
    if (format >= 4) items.push_back({ItemType::Wavepacket13, 29, 1});
  } else {
    items.push_back({ItemType::Point14, 30, 3});
    if (format == 7) items.push_back({ItemType::Rgb14, 6, 3});
    if (format == 8 || format == 10) items.push_back({ItemType::RgbNir14, 8, 3});
    if (format >= 9) items.push_back({ItemType::Wavepacket14, 29, 3});
  }
  int own = 0;
  for (const Item& i : items) own += i.size;
  if (recordLength > own) {
    const ItemType byte = format <= 5 ? ItemType::Byte : ItemType::Byte14;
    items.push_back({byte, static_cast<std::uint16_t>(recordLength - own),
                     format <= 5 ? v10 : std::uint16_t{3}});
  }
  return items;
}

std::string laszipVlr(const std::vector<Item>& items, bool layered, std::uint32_t chunkSize) {
  std::string payload;
  append<std::uint16_t>(payload, layered ? 3 : 2);  // compressor
  append<std::uint16_t>(payload, 0);                // coder: arithmetic
  payload += '\x03';                                // LASzip version 3.4r3
  payload += '\x04';
  append<std::uint16_t>(payload, 3);
  append<std::uint32_t>(payload, 0);  // options
  append<std::uint32_t>(payload, chunkSize);
  append<std::int64_t>(payload, -1);  // special EVLRs: none
  append<std::int64_t>(payload, -1);
  append<std::uint16_t>(payload, static_cast<std::uint16_t>(items.size()));
  for (const Item& i : items) {
    append<std::uint16_t>(payload, static_cast<std::uint16_t>(i.type));
    append<std::uint16_t>(payload, i.size);
    append<std::uint16_t>(payload, i.version);
  }
  std::string vlr(kVlrHeaderBytes, '\0');
  std::memcpy(&vlr[2], "laszip encoded", 14);
  put<std::uint16_t>(vlr, 18, 22204);
  put<std::uint16_t>(vlr, 20, static_cast<std::uint16_t>(payload.size()));
  std::memcpy(&vlr[22], "pbpr test LAZ", 13);
  return vlr + payload;
}

std::vector<std::uint32_t> chunkCounts(const LazSpec& spec, std::uint64_t points) {
  if (spec.chunkSize == 0xFFFFFFFFu) return spec.variableChunks;
  std::vector<std::uint32_t> counts;
  for (std::uint64_t done = 0; done < points; done += spec.chunkSize)
    counts.push_back(
        static_cast<std::uint32_t>(std::min<std::uint64_t>(spec.chunkSize, points - done)));
  return counts;
}

std::string tableBytes(const std::vector<io::laz::ChunkEntry>& entries, bool variable) {
  std::string table;
  append<std::uint32_t>(table, 0);  // version
  append<std::uint32_t>(table, static_cast<std::uint32_t>(entries.size()));
  std::vector<std::uint8_t> coded;
  io::laz::encodeChunkTable(entries, variable, coded);
  table.append(coded.begin(), coded.end());
  return table;
}

}  // namespace

std::string lazFromLas(const std::string& las, const LazSpec& spec) {
  const LasFacts f = lasFacts(las);
  const std::vector<Item> items = itemsFor(f.pointFormat, f.recordLength, spec.point10Version);
  const bool variable = spec.chunkSize == 0xFFFFFFFFu;
  const std::string vlr = laszipVlr(items, f.pointFormat >= 6, spec.chunkSize);
  std::string out = las.substr(0, f.pointData) + vlr;
  out[104] = static_cast<char>(static_cast<unsigned char>(out[104]) | 0x80);
  put<std::uint32_t>(out, 96, static_cast<std::uint32_t>(out.size()));
  put<std::uint32_t>(out, 100, f.vlrs + 1);
  const std::size_t tableOffsetAt = out.size();
  append<std::int64_t>(out, 0);
  std::vector<io::laz::ChunkEntry> entries;
  std::uint64_t first = 0;
  for (const std::uint32_t count : chunkCounts(spec, f.points)) {
    std::vector<std::uint8_t> chunk;
    const auto* records = reinterpret_cast<const std::uint8_t*>(las.data() + f.pointData) +
                          first * static_cast<std::uint64_t>(f.recordLength);
    io::laz::encodeChunk(items, records, count, chunk);
    out.append(chunk.begin(), chunk.end());
    entries.push_back({count, chunk.size()});
    first += count;
  }
  if (first != f.points) throw std::runtime_error("laz_bytes: the chunks do not hold the points");
  const std::uint64_t tableAt = out.size();
  put<std::int64_t>(out, tableOffsetAt,
                    spec.tableOffsetAtEnd ? -1 : static_cast<std::int64_t>(tableAt));
  out += tableBytes(entries, variable);
  if (f.evlrOffset != 0) {
    put<std::uint64_t>(out, 235, out.size());
    out += las.substr(f.evlrOffset);
  }
  if (spec.tableOffsetAtEnd) append<std::int64_t>(out, static_cast<std::int64_t>(tableAt));
  return out;
}

LazPlaces lazPlaces(const std::string& laz) {
  const LasFacts f = lasFacts(laz);
  LazPlaces p;
  std::size_t at = f.headerSize;
  for (std::uint32_t k = 0; k < f.vlrs && p.laszipVlr == 0; ++k) {
    if (laz.compare(at + 2, 14, "laszip encoded") == 0 && get<std::uint16_t>(laz, at + 18) == 22204)
      p.laszipVlr = at + kVlrHeaderBytes;
    at += kVlrHeaderBytes + get<std::uint16_t>(laz, at + 20);
  }
  if (p.laszipVlr == 0) throw std::runtime_error("laz_bytes: no laszip VLR");
  p.variable = get<std::uint32_t>(laz, p.laszipVlr + 12) == 0xFFFFFFFFu;
  p.pointData = f.pointData;
  auto table = get<std::int64_t>(laz, f.pointData);
  if (table == -1) table = get<std::int64_t>(laz, laz.size() - 8);
  p.chunkTable = static_cast<std::uint64_t>(table);
  p.chunks = get<std::uint32_t>(laz, p.chunkTable + 4);
  return p;
}

void readChunkTable(const std::string& laz, std::vector<std::uint64_t>& bytes,
                    std::vector<std::uint64_t>& points) {
  const LazPlaces p = lazPlaces(laz);
  const auto* data = reinterpret_cast<const std::uint8_t*>(laz.data()) + p.chunkTable + 8;
  const std::vector<io::laz::ChunkEntry> entries =
      io::laz::decodeChunkTable(data, laz.size() - p.chunkTable - 8, p.chunks, p.variable);
  bytes.clear();
  points.clear();
  for (const io::laz::ChunkEntry& e : entries) {
    bytes.push_back(e.bytes);
    if (p.variable) points.push_back(e.points);
  }
}

std::string withChunkTable(const std::string& laz, const std::vector<std::uint64_t>& bytes,
                           const std::vector<std::uint64_t>& points) {
  const LasFacts f = lasFacts(laz);
  const LazPlaces p = lazPlaces(laz);
  std::vector<io::laz::ChunkEntry> entries;
  for (std::size_t k = 0; k < bytes.size(); ++k)
    entries.push_back({points.empty() ? 0 : points[k], bytes[k]});
  const bool atEnd = get<std::int64_t>(laz, p.pointData) == -1;
  const std::size_t oldEnd = f.evlrOffset != 0 ? f.evlrOffset : laz.size() - (atEnd ? 8 : 0);
  std::string out = laz.substr(0, p.chunkTable) + tableBytes(entries, !points.empty());
  if (f.evlrOffset != 0) put<std::uint64_t>(out, 235, out.size());
  return out + laz.substr(oldEnd);
}

}  // namespace pbpr::test
