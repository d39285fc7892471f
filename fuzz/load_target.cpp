// The point-file readers' fuzz target, one binary per format: the bytes
// become scratch file PBPR_FUZZ_FILE_NAME (input.ply, input.pcd, input.xyz,
// input.las, input.laz, input.ptx, input.obj) and go through pbpr::loadInputs, which
// picks the reader as it does for a user: the extension's format, or the
// one whose magic number the first bytes hold (io/format_table.h). For PLY and
// PCD that is the header check (ply_header.cpp, pcd_header.cpp), then the
// body: libpbpr's readers, or PCL's for the files they leave to it (range
// grids, lists, ascii and compressed PCD); for OBJ, libpbpr's reader; for
// LAZ, the container's checks (laz_file.h), then each chunk's decoding.
#include <cstddef>
#include <cstdint>

#include "fuzz_target.h"

#ifndef PBPR_FUZZ_FILE_NAME
#error "PBPR_FUZZ_FILE_NAME (input.ply, ...) is set by fuzz/CMakeLists.txt"
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const pbpr::fuzz::ScratchFile file(PBPR_FUZZ_FILE_NAME, data, size);
  pbpr::fuzz::loadExpectingOnlyErrors(file.path());
  return 0;
}
