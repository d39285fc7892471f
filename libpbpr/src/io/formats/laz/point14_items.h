#pragma once
// LASzip's layered chunks (compressor 3, items of version 3 or 4): point formats
// 6-10 as the point14 item, then rgb14 or rgbnir14, wavepacket14 and byte14
// as the record has them. A chunk is
//
//   the first record, raw (the record length)
//   uint32  the number of points in the chunk
//   uint32  per layer of each item, in item order, its byte count
//           (point14: 9 layers, rgb14: 1, rgbnir14: 2 (RGB, NIR),
//            wavepacket14: 1, byte14: one per extra byte; 0: left out)
//   the layers' bytes, in the same order
//
// so a decoder can step over a layer it does not want without reading it.
// laz_codec.cpp's decodeChunk and encodeChunk hand such item lists here.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "io/formats/laz/laz_codec.h"

namespace pbpr::io::laz {

/// The items LASzip writes for point format 6-10 records with `extraBytes`
/// bytes past the format's own: point14, rgb14 (7) or rgbnir14 (8, 10),
/// wavepacket14 (9, 10), byte14 (with extra bytes), all of version 3.
/// Throws CodecError for another format.
std::vector<Item> layeredItems(int pointFormat, std::uint16_t extraBytes);

/// Whether `items` is a layered item list (its first item is point14).
bool isLayered(const std::vector<Item>& items);

/// Bytes per record of a layered item list. Throws CodecError unless it is
/// point14 (30 bytes), then at most one of rgb14 (6) or rgbnir14 (8), at
/// most one wavepacket14 (29) and at most one byte14 (1 or more bytes), of
/// version 3 or 4 (extra14_coders.h's SwitchRule: the one difference).
std::size_t layeredRecordLength(const std::vector<Item>& items);

/// Decodes one layered chunk (decodeChunk's contract; its layers end at
/// `size`, as they do when chunks lie back to back). The layers `skip`
/// names are stepped over unread (the GPS time layer of point14, rgb14's or
/// rgbnir14's RGB layer, rgbnir14's NIR layer, wavepacket14's layer, every
/// byte14 layer) and their fields are zero in every record, the first
/// included.
void decodeLayeredChunk(const std::vector<Item>& items, const std::uint8_t* data, std::size_t size,
                        std::uint32_t count, std::uint8_t* records, const LayerSkip& skip);

/// Encodes `count` records as one layered chunk appended to `out` (nothing
/// for 0 records).
void encodeLayeredChunk(const std::vector<Item>& items, const std::uint8_t* records,
                        std::uint32_t count, std::vector<std::uint8_t>& out);

}  // namespace pbpr::io::laz
