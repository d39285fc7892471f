#pragma once
// Seeds of the copc fuzz target: small COPC files written by libpbpr.

#include <vector>

#include "seed_formats.h"

namespace pbpr::fuzz {

/// A few hundred points in several nodes, with colour (format 7) and
/// without (6); one with a node whose entry is a child page.
std::vector<SeedFile> copcSeeds();

}  // namespace pbpr::fuzz
