// The Gaussian splat readers' fuzz target: bytes that start with "ply" are
// a 3D Gaussian splat PLY (input.ply: the PLY header check, then the fast
// reader's Gaussian decoding, or PCL's path for what it leaves), any others
// a .splat (input.splat: 32-byte records), both through pbpr::loadInputs.
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const bool ply = size >= 3 && std::memcmp(data, "ply", 3) == 0;
  const pbpr::fuzz::ScratchFile file(ply ? "input.ply" : "input.splat", data, size);
  pbpr::fuzz::loadExpectingOnlyErrors(file.path());
  return 0;
}
