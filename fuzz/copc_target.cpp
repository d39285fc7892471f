// The COPC reader's fuzz target: the bytes become scratch file
// input.copc.laz, opened as the streamer opens it (io::copc::CopcSource:
// the LAS 1.4 header and the LAZ container's VLR checks, the info VLR, the
// hierarchy walked page by page) and every node loaded (its chunk read and
// decoded, its points made). pbpr::Error is expected; anything else is a
// finding.
#include <pbpr/error.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "fuzz_target.h"
#include "io/formats/laz/copc_source.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const pbpr::fuzz::ScratchFile file("input.copc.laz", data, size);
  try {
    const pbpr::io::copc::CopcSource source(file.path());
    for (std::size_t i = 0; i < source.nodes().size(); ++i) source.load(i);
  } catch (const pbpr::Error&) {
    // A damaged file, reported as such.
  } catch (const std::exception& e) {
    std::fprintf(stderr, "copc: %s escaped as %s\n", file.path().c_str(), e.what());
    std::abort();
  }
  return 0;
}
