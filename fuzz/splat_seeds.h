#pragma once
// The splat target's seeds: small generated Gaussian splat scenes
// (tools/splat_scene) as 3DGS PLYs (binary and ASCII, spherical harmonics
// of degree 0 to 3, properties in the INRIA order and shuffled) and as
// .splat records, and its dictionary's tokens.

#include <string>
#include <vector>

#include "seed_formats.h"

namespace pbpr::fuzz {

std::vector<SeedFile> splatSeeds();
std::vector<std::string> splatTokens();

}  // namespace pbpr::fuzz
