// The LAZ container: the laszip VLR and the chunk table, checked against
// the LAS header and the file (LASzip's `design/specification.rst`, and
// lasreadpoint.cpp for where the chunk table is found).
#include "io/formats/laz/laz_file.h"

#include <pbpr/error.h>

#include <algorithm>
#include <cstring>
#include <fstream>

#include "io/binary_values.h"

namespace pbpr::io::laz {
namespace {

constexpr std::uint64_t kVlrHeaderBytes = 54;     // LAS 1.4 R15, table 4
constexpr std::size_t kLaszipVlrFixedBytes = 34;  // up to and with the item count
constexpr std::size_t kLaszipItemBytes = 6;       // type, size, version
constexpr const char* kLaszipUserId = "laszip encoded";
constexpr std::uint16_t kLaszipRecordId = 22204;

template <typename T>
T at(const std::uint8_t* data, std::size_t offset) {
  return loadRaw<T, false>(reinterpret_cast<const char*>(data) + offset);
}

// Reads `n` bytes at `offset`; false when the file ends first.
bool readAt(std::ifstream& in, std::uint64_t offset, void* out, std::size_t n) {
  in.clear();
  in.seekg(static_cast<std::streamoff>(offset));
  return static_cast<bool>(in.read(static_cast<char*>(out), static_cast<std::streamsize>(n)));
}

std::ifstream openFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open for reading");
  return in;
}

const char* itemName(ItemType t) {
  switch (t) {
    case ItemType::Byte: return "byte";
    case ItemType::Point10: return "point10";
    case ItemType::GpsTime11: return "gpstime11";
    case ItemType::Rgb12: return "rgb12";
    case ItemType::Wavepacket13: return "wavepacket13";
    case ItemType::Point14: return "point14";
    case ItemType::Rgb14: return "rgb14";
    case ItemType::RgbNir14: return "rgbnir14";
    case ItemType::Wavepacket14: return "wavepacket14";
    case ItemType::Byte14: return "byte14";
  }
  return nullptr;
}

const char* compressorName(Compressor c) {
  switch (c) {
    case Compressor::None: return "none";
    case Compressor::Pointwise: return "pointwise";
    case Compressor::PointwiseChunked: return "pointwise chunked";
    case Compressor::LayeredChunked: return "layered chunked";
  }
  return "unknown";
}

// The items LASzip writes for a point format, the extra bytes' item aside.
std::vector<ItemType> formatItems(int pointFormat) {
  using T = ItemType;
  switch (pointFormat) {
    case 0: return {T::Point10};
    case 1: return {T::Point10, T::GpsTime11};
    case 2: return {T::Point10, T::Rgb12};
    case 3: return {T::Point10, T::GpsTime11, T::Rgb12};
    case 4: return {T::Point10, T::GpsTime11, T::Wavepacket13};
    case 5: return {T::Point10, T::GpsTime11, T::Rgb12, T::Wavepacket13};
    case 6: return {T::Point14};
    case 7: return {T::Point14, T::Rgb14};
    case 8: return {T::Point14, T::RgbNir14};
    case 9: return {T::Point14, T::Wavepacket14};
    case 10: return {T::Point14, T::RgbNir14, T::Wavepacket14};
    default: return {};
  }
}

std::string expectedItemsText(int pointFormat, int extraBytes) {
  std::string text;
  for (ItemType t : formatItems(pointFormat))
    text += (text.empty() ? "" : ", ") + std::string(itemName(t));
  if (extraBytes > 0) {
    text += std::string(", ") + (pointFormat >= 6 ? "byte14" : "byte") + " (" +
            std::to_string(extraBytes) + " extra bytes)";
  }
  return text;
}

// Whether the item types are the point format's, extra bytes last.
bool itemsMatchFormat(const std::vector<Item>& items, int pointFormat, int extraBytes) {
  const std::vector<ItemType> own = formatItems(pointFormat);
  if (items.size() < own.size()) return false;
  for (std::size_t k = 0; k < own.size(); ++k) {
    if (items[k].type != own[k]) return false;
  }
  const ItemType byteItem = pointFormat >= 6 ? ItemType::Byte14 : ItemType::Byte;
  int bytes = 0;
  for (std::size_t k = own.size(); k < items.size(); ++k) {
    if (items[k].type != byteItem) return false;
    bytes += items[k].size;
  }
  return bytes == extraBytes;
}

bool isPoint14Family(const std::vector<Item>& items) {
  return !items.empty() && items[0].type == ItemType::Point14;
}

std::string chunkLabel(std::size_t index, std::size_t count, const Chunk& c) {
  return "chunk " + std::to_string(index + 1) + " of " + std::to_string(count) + " (" +
         std::to_string(c.points) + " points from point " + std::to_string(c.firstPoint) + ", " +
         std::to_string(c.bytes) + " bytes from byte " + std::to_string(c.offset) + ")";
}

}  // namespace

std::vector<Vlr> readVlrs(const std::string& path, const LasHeader& h) {
  std::ifstream in = openFile(path);
  std::vector<Vlr> vlrs;
  std::uint64_t start = h.headerSize;
  for (std::uint32_t k = 0; k < h.info.vlrs; ++k) {
    std::uint8_t header[kVlrHeaderBytes];
    if (start + kVlrHeaderBytes > h.pointDataOffset || !readAt(in, start, header, sizeof header))
      break;
    Vlr v;
    const char* id = reinterpret_cast<const char*>(header + 2);
    v.userId.assign(id, strnlen(id, 16));
    v.recordId = at<std::uint16_t>(header, 18);
    v.offset = start + kVlrHeaderBytes;
    v.size = at<std::uint16_t>(header, 20);
    if (v.offset + v.size > h.pointDataOffset) break;
    start = v.offset + v.size;
    vlrs.push_back(std::move(v));
  }
  return vlrs;
}

LaszipVlr parseLaszipVlr(const std::string& path, const std::uint8_t* data, std::size_t size) {
  const std::string where = path + ": the laszip VLR (" + std::to_string(size) + " bytes)";
  if (size < kLaszipVlrFixedBytes) {
    throw Error(where + " is shorter than its fixed fields (" +
                std::to_string(kLaszipVlrFixedBytes) + " bytes)");
  }
  LaszipVlr v;
  v.compressor = static_cast<Compressor>(at<std::uint16_t>(data, 0));
  v.coder = at<std::uint16_t>(data, 2);
  v.versionMajor = data[4];
  v.versionMinor = data[5];
  v.versionRevision = at<std::uint16_t>(data, 6);
  v.options = at<std::uint32_t>(data, 8);
  v.chunkSize = at<std::uint32_t>(data, 12);
  // 16 to 31: the number and offset of "special EVLRs", which LASzip leaves -1.
  const std::uint16_t count = at<std::uint16_t>(data, 32);
  const std::size_t needed = kLaszipVlrFixedBytes + count * kLaszipItemBytes;
  if (size != needed) {
    throw Error(where + " should hold " + std::to_string(needed) + " bytes for its " +
                std::to_string(count) + " items");
  }
  for (std::uint16_t k = 0; k < count; ++k) {
    const std::size_t o = kLaszipVlrFixedBytes + k * kLaszipItemBytes;
    v.items.push_back({static_cast<ItemType>(at<std::uint16_t>(data, o)),
                       at<std::uint16_t>(data, o + 2), at<std::uint16_t>(data, o + 4)});
  }
  return v;
}

void checkLaszipVlr(const std::string& path, const LaszipVlr& vlr, const LasHeader& h) {
  const std::string where = path + ": the laszip VLR";
  const int format = h.info.pointFormat;
  if (vlr.compressor != Compressor::Pointwise && vlr.compressor != Compressor::PointwiseChunked &&
      vlr.compressor != Compressor::LayeredChunked) {
    throw Error(where + " names compressor " + std::to_string(static_cast<int>(vlr.compressor)) +
                " (" + compressorName(vlr.compressor) +
                "); LASzip's are 1 (pointwise), 2 (pointwise chunked), 3 (layered chunked)");
  }
  if (vlr.coder != 0) {
    throw Error(where + " names coder " + std::to_string(vlr.coder) +
                "; LASzip has one, 0 (arithmetic)");
  }
  if (!itemsMatchFormat(vlr.items, format, h.info.extraBytes)) {
    throw Error(where + "'s items (" + itemsText(vlr.items) + ") are not those of point format " +
                std::to_string(format) + " with " + std::to_string(h.info.extraBytes) +
                " extra bytes (" + expectedItemsText(format, h.info.extraBytes) + ")");
  }
  std::size_t length = 0;
  try {
    length = recordLength(vlr.items);
  } catch (const CodecError& e) {
    throw Error(where + "'s items (" + itemsText(vlr.items) + "): " + e.what());
  }
  if (length != static_cast<std::size_t>(h.info.recordLength)) {
    throw Error(where + "'s items (" + itemsText(vlr.items) + ") make " + std::to_string(length) +
                "-byte records, the header says " + std::to_string(h.info.recordLength));
  }
  const bool layered = vlr.compressor == Compressor::LayeredChunked;
  if (layered != isPoint14Family(vlr.items)) {
    throw Error(where + " names compressor " + std::to_string(static_cast<int>(vlr.compressor)) +
                " (" + compressorName(vlr.compressor) + ") for items of the " +
                (isPoint14Family(vlr.items) ? "point14" : "point10") + " family, which LASzip " +
                (layered ? "compresses pointwise chunked (2) or pointwise (1)"
                         : "compresses layered chunked (3)"));
  }
}

std::string itemsText(const std::vector<Item>& items) {
  std::string text;
  for (const Item& item : items) {
    const char* name = itemName(item.type);
    text += (text.empty() ? "" : ", ") +
            (name != nullptr ? std::string(name)
                             : "type " + std::to_string(static_cast<int>(item.type))) +
            " v" + std::to_string(item.version) + " (" + std::to_string(item.size) + " bytes)";
  }
  return text;
}

std::string chunkName(const LazFile& file, std::size_t index) {
  return chunkLabel(index, file.chunks.size(), file.chunks[index]);
}

void decodeFileChunk(const LazFile& file, std::size_t index, const std::uint8_t* data,
                     std::uint8_t* records, const LayerSkip& skip) {
  const Chunk& c = file.chunks[index];
  try {
    decodeChunk(file.laszip.items, data, static_cast<std::size_t>(c.bytes),
                static_cast<std::uint32_t>(c.points), records, skip);
  } catch (const CodecError& e) {
    throw Error(file.path + ": " + chunkName(file, index) + ": " + e.what());
  }
}

void addLazMetadata(const LazFile& file, ReadContext& context) {
  const LaszipVlr& v = file.laszip;
  context.setMetadata("laz.compressor", compressorName(v.compressor));
  context.setMetadata("laz.version", std::to_string(v.versionMajor) + "." +
                                         std::to_string(v.versionMinor) + "r" +
                                         std::to_string(v.versionRevision));
  context.setMetadata("laz.chunk_size", v.compressor == Compressor::Pointwise ? "none"
                                        : v.variableChunks()                  ? "variable"
                                                             : std::to_string(v.chunkSize));
  context.setMetadata("laz.chunks", std::to_string(file.chunks.size()));
  context.setMetadata("laz.items", itemsText(v.items));
}

namespace {

// The laszip VLR among the file's VLRs, parsed and checked.
LaszipVlr findLaszipVlr(const std::string& path, std::ifstream& in, const LazFile& f) {
  for (const Vlr& v : f.vlrs) {
    if (v.userId != kLaszipUserId || v.recordId != kLaszipRecordId) continue;
    std::vector<std::uint8_t> payload(static_cast<std::size_t>(v.size));
    if (!readAt(in, v.offset, payload.data(), payload.size()))
      throw Error(path + ": cannot read the laszip VLR at byte " + std::to_string(v.offset));
    LaszipVlr vlr = parseLaszipVlr(path, payload.data(), payload.size());
    checkLaszipVlr(path, vlr, f.las);
    return vlr;
  }
  throw Error(path + ": LAZ-compressed (the point format byte has its compression bit set), but " +
              "none of its " + std::to_string(f.vlrs.size()) +
              " VLRs is the laszip VLR (user id 'laszip encoded', record id 22204) that says how");
}

// Where the chunk table starts, and where its bytes must end: the 8 bytes
// at the point data's start, or, when they hold -1 (a writer that could
// not seek back), the file's last 8 bytes.
struct TablePlace {
  std::uint64_t offset = 0;
  std::uint64_t end = 0;
};

TablePlace findChunkTable(const std::string& path, std::ifstream& in, const LazFile& f) {
  const LasHeader& h = f.las;
  const std::uint64_t chunksStart = h.pointDataOffset + 8;
  std::int64_t stated = 0;
  if (chunksStart > h.fileSize || !readAt(in, h.pointDataOffset, &stated, 8)) {
    throw Error(path + ": truncated: the point data (byte " + std::to_string(h.pointDataOffset) +
                ") should start with the chunk table's offset (8 bytes), the file ends at byte " +
                std::to_string(h.fileSize));
  }
  TablePlace t;
  t.end = h.fileSize;
  if (stated == -1) {
    if (h.fileSize < chunksStart + 8 || !readAt(in, h.fileSize - 8, &stated, 8))
      throw Error(path + ": the chunk table's offset should be the file's last 8 bytes");
    t.end = h.fileSize - 8;
  }
  const std::string said = "the chunk table's offset (" + std::to_string(stated) + ")";
  if (stated == static_cast<std::int64_t>(chunksStart)) {
    throw Error(path + ": " + said +
                " is where the chunks start: the writer stopped before it wrote the chunk table");
  }
  if (stated < static_cast<std::int64_t>(chunksStart) ||
      static_cast<std::uint64_t>(stated) > t.end ||
      t.end - static_cast<std::uint64_t>(stated) < 8) {
    throw Error(path + ": " + said + " points " +
                (stated < static_cast<std::int64_t>(chunksStart)
                     ? "before the chunks' start (byte " + std::to_string(chunksStart) + ")"
                     : "past the end of the file (" + std::to_string(h.fileSize) + " bytes)"));
  }
  t.offset = static_cast<std::uint64_t>(stated);
  // The EVLRs follow the chunk table.
  if (h.evlrOffset > t.offset && h.evlrOffset < t.end) t.end = h.evlrOffset;
  return t;
}

// The chunk count the header's points and the chunk size call for, for
// fixed-size chunks; the bounds of a variable one.
void checkChunkCount(const std::string& path, const LazFile& f, std::uint32_t chunks,
                     std::uint64_t room) {
  const std::uint64_t points = f.las.info.headerPoints;
  const std::uint64_t size = f.laszip.chunkSize;
  const std::string listed = path + ": the chunk table lists " + std::to_string(chunks) + " chunks";
  if (!f.laszip.variableChunks()) {
    const std::uint64_t expected = (points + size - 1) / size;
    if (chunks != expected) {
      throw Error(listed + "; the header's " + std::to_string(points) + " points in chunks of " +
                  std::to_string(size) + " make " + std::to_string(expected));
    }
    if (chunks > room) {
      throw Error(listed + " in " + std::to_string(room) +
                  " bytes: the chunks cannot fit between the point data's start and the table");
    }
  } else if (chunks == 0 || chunks > points || chunks > room) {
    throw Error(listed + " of variable size for the header's " + std::to_string(points) +
                " points in " + std::to_string(room) + " bytes");
  }
}

// The chunks from the table's entries, each checked against the file and
// the header's point count.
std::vector<Chunk> chunksFrom(const std::string& path, const LazFile& f,
                              const std::vector<ChunkEntry>& entries, std::uint64_t tableOffset) {
  std::vector<Chunk> chunks;
  chunks.reserve(entries.size());
  const std::uint64_t headerPoints = f.las.info.headerPoints;
  Chunk c;
  c.offset = f.las.pointDataOffset + 8;
  for (std::size_t k = 0; k < entries.size(); ++k) {
    c.bytes = entries[k].bytes;
    c.points = f.laszip.variableChunks()
                   ? entries[k].points
                   : std::min<std::uint64_t>(f.laszip.chunkSize, headerPoints - c.firstPoint);
    const std::string name = path + ": " + chunkLabel(k, entries.size(), c);
    if (c.bytes > tableOffset - c.offset) {
      throw Error(name + " runs past the chunk table's start at byte " +
                  std::to_string(tableOffset) + " (the file has " + std::to_string(f.las.fileSize) +
                  " bytes)");
    }
    if (c.points > headerPoints - c.firstPoint || c.points > 0xFFFFFFFFu) {
      throw Error(name + " goes past the header's " + std::to_string(headerPoints) + " points");
    }
    chunks.push_back(c);
    c.offset += c.bytes;
    c.firstPoint += c.points;
  }
  if (c.firstPoint != headerPoints) {
    throw Error(path + ": the chunk table's " + std::to_string(entries.size()) + " chunks hold " +
                std::to_string(c.firstPoint) + " points, the header says " +
                std::to_string(headerPoints));
  }
  return chunks;
}

void readChunkTable(const std::string& path, std::ifstream& in, LazFile& f) {
  const TablePlace t = findChunkTable(path, in, f);
  std::uint32_t head[2] = {};  // version, chunk count
  if (!readAt(in, t.offset, head, sizeof head)) {
    throw Error(path + ": the chunk table at byte " + std::to_string(t.offset) +
                " is cut off by the end of the file");
  }
  if (head[0] != 0) {
    throw Error(path + ": the chunk table at byte " + std::to_string(t.offset) + " has version " +
                std::to_string(head[0]) + "; LASzip writes version 0");
  }
  const std::uint64_t chunksStart = f.las.pointDataOffset + 8;
  checkChunkCount(path, f, head[1], t.offset - chunksStart);
  // Each entry is one or two integers of at most 32 bits: a few bytes each.
  const std::uint64_t most = std::uint64_t{head[1]} * 24 + 64;
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(std::min(most, t.end - t.offset - 8)));
  if (!readAt(in, t.offset + 8, bytes.data(), bytes.size()))
    throw Error(path + ": cannot read the chunk table at byte " + std::to_string(t.offset));
  std::vector<ChunkEntry> entries;
  try {
    entries = decodeChunkTable(bytes.data(), bytes.size(), head[1], f.laszip.variableChunks());
  } catch (const CodecError& e) {
    throw Error(path + ": the chunk table at byte " + std::to_string(t.offset) +
                " is damaged: " + e.what());
  }
  f.chunkTableOffset = t.offset;
  f.chunks = chunksFrom(path, f, entries, t.offset);
}

}  // namespace

LazFile openLazFile(const std::string& path) {
  LazFile f;
  f.path = path;
  f.las = readLasHeader(path, LasStorage::Laz);
  f.vlrs = readVlrs(path, f.las);
  std::ifstream in = openFile(path);
  f.laszip = findLaszipVlr(path, in, f);
  if (f.las.info.headerPoints == 0) return f;
  if (f.laszip.compressor == Compressor::Pointwise) {
    // One stream from the point data's start to the EVLRs or the file's end.
    const LasHeader& h = f.las;
    const std::uint64_t end =
        h.evlrOffset > h.pointDataOffset && h.evlrOffset <= h.fileSize ? h.evlrOffset : h.fileSize;
    if (h.info.headerPoints > 0xFFFFFFFFu)
      throw Error(path + ": more points than one pointwise-compressed stream holds");
    f.chunks.push_back({h.pointDataOffset, end - h.pointDataOffset, h.info.headerPoints, 0});
  } else {
    readChunkTable(path, in, f);
  }
  for (const Chunk& c : f.chunks) f.largestChunkPoints = std::max(f.largestChunkPoints, c.points);
  return f;
}

}  // namespace pbpr::io::laz
