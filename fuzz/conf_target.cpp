// Stanford .conf alignment files through pbpr::loadInputs: the bytes are
// scratch file input.conf, beside small valid scans of each format
// (seed_formats.h: a.xyz, b.ply, c.pcd, d.ptx, e.las, f.obj, written once)
// that its bmesh lines can name, as the generated seeds do.
#include <cstddef>
#include <cstdint>

#include "fuzz_target.h"
#include "seed_formats.h"

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  for (const pbpr::fuzz::SeedFile& scan : pbpr::fuzz::confScans()) {
    pbpr::fuzz::writeFileOrDie(pbpr::fuzz::scratchDir() + "/" + scan.name, scan.bytes);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const pbpr::fuzz::ScratchFile file("input.conf", data, size);
  pbpr::fuzz::loadExpectingOnlyErrors(file.path());
  return 0;
}
