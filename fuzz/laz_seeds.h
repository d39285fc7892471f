#pragma once
// The LAZ fuzz target's seeds: the LAS seeds (seed_formats.h) compressed
// with the library's codec (tools/laz_bytes), in chunks of a few points,
// fixed and variable, point10 v1 and v2, the chunk table's offset at the
// end. Library code, so apart from the bytes-only seed_formats.

#include <string>
#include <vector>

#include "seed_formats.h"

namespace pbpr::fuzz {

std::vector<SeedFile> lazSeeds();

/// The LAZ target's dictionary: the laszip VLR's user id and record id
/// (22204), the variable chunk size, the point10 and point14 items.
std::vector<std::string> lazTokens();

}  // namespace pbpr::fuzz
