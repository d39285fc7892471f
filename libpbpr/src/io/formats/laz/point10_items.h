#pragma once
// Chunks of the point10 family (point formats 0-5): one arithmetic-coded
// stream after the first record, which is stored raw. The items are
// point10 first, then any of gpstime11, rgb12 and extra bytes in that
// order, all of version 1 or all of version 2.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "io/formats/laz/laz_codec.h"

namespace pbpr::io::laz {

/// Whether `items` starts with a point10 item (the family's chunks are
/// coded here).
bool isPoint10Family(const std::vector<Item>& items);

/// decodeChunk and encodeChunk (laz_codec.h) for the point10 family;
/// `items` passed recordLength.
void decodePoint10Chunk(const std::vector<Item>& items, const std::uint8_t* data, std::size_t size,
                        std::uint32_t count, std::uint8_t* records);
void encodePoint10Chunk(const std::vector<Item>& items, const std::uint8_t* records,
                        std::uint32_t count, std::vector<std::uint8_t>& out);

}  // namespace pbpr::io::laz
