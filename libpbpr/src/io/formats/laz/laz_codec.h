#pragma once
// The LAZ chunk codec: one chunk of LASzip-compressed point records to raw
// LAS records and back. A chunk is self-contained (its first point is
// stored raw, the coder's models start afresh), so chunks decode in
// parallel; the container (the laszip VLR, the chunk table, the file's
// VLRs and EVLRs) is laz_file.h's. Decoding gives the very bytes the
// records would have in the uncompressed LAS file, so the LAS record
// decoder (fast_las.cpp) makes points of them as it does for a .las.
//
// Items (LASzip's `design/specification.rst`): point formats 0-5 use the
// point10 family (point10, gpstime11, rgb12, wavepacket13, byte; versions 1
// and 2), 6-10 the layered point14 family (point14, rgb14, rgbnir14,
// wavepacket14, byte14; version 3), whose chunks store each layer's byte
// count so that a layer nobody asks for is skipped unread.

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace pbpr::io::laz {

/// LASzip's item types (the laszip VLR's numbering).
enum class ItemType : std::uint16_t {
  Byte = 0,
  Point10 = 6,
  GpsTime11 = 7,
  Rgb12 = 8,
  Wavepacket13 = 9,
  Point14 = 10,
  Rgb14 = 11,
  RgbNir14 = 12,
  Wavepacket14 = 13,
  Byte14 = 14,
};

/// One item of a record: its type, its size in bytes, its version.
struct Item {
  ItemType type = ItemType::Point10;
  std::uint16_t size = 0;
  std::uint16_t version = 0;
};

/// What is wrong with a chunk's bytes or an item list, without the file's
/// name (the container adds it and the chunk's index): the codec's only
/// exception.
class CodecError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The point14 layers a decode may leave unread (their record bytes stay
/// zero); point10 chunks are one stream and ignore it.
struct LayerSkip {
  bool gpsTime = false;
  bool rgb = false;
  bool nir = false;
  bool wavepacket = false;
  bool extraBytes = false;
};

/// Bytes per record of `items` (their sizes' sum). Throws CodecError for an
/// empty list, an unknown type or version, a size the type does not have,
/// or items of both families.
std::size_t recordLength(const std::vector<Item>& items);

/// Decodes one chunk of `count` points from `data[0, size)` into `records`
/// (count * recordLength(items) bytes). Throws CodecError when the bytes
/// run out or disagree with `count` (a point10 chunk's stream must end at
/// `size`), or for an item list the family does not code; never reads
/// outside `data` nor writes outside `records`.
void decodeChunk(const std::vector<Item>& items, const std::uint8_t* data, std::size_t size,
                 std::uint32_t count, std::uint8_t* records, const LayerSkip& skip = {});

/// Encodes `count` records (count * recordLength(items) bytes) as one chunk,
/// appended to `out`.
void encodeChunk(const std::vector<Item>& items, const std::uint8_t* records, std::uint32_t count,
                 std::vector<std::uint8_t>& out);

/// One entry of the chunk table.
struct ChunkEntry {
  std::uint64_t points = 0;  ///< stored only for variable-sized chunks
  std::uint64_t bytes = 0;
};

/// The chunk table's compressed entries (what follows its version and
/// chunk count): `chunks` entries, with point counts when `variable`
/// (otherwise each entry's `points` is left 0 for the container to fill).
std::vector<ChunkEntry> decodeChunkTable(const std::uint8_t* data, std::size_t size,
                                         std::uint32_t chunks, bool variable);
void encodeChunkTable(const std::vector<ChunkEntry>& entries, bool variable,
                      std::vector<std::uint8_t>& out);

}  // namespace pbpr::io::laz
