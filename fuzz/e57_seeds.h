#pragma once
// Seeds of the e57 fuzz target: small E57 files written by tools/e57_writer,
// and the tokens of its dictionary.

#include <string>
#include <vector>

#include "seed_formats.h"

namespace pbpr::fuzz {

/// Cartesian double and single scans, bit-packed Integer and ScaledInteger
/// fields (colour, intensity, invalid states, grid indices), spherical
/// coordinates, several scans with poses, small packets, a scan of no
/// points and a file of no scans.
std::vector<SeedFile> e57Seeds();

/// The XML's element and type names, the header's signature, packet bytes.
std::vector<std::string> e57Tokens();

}  // namespace pbpr::fuzz
