// The E57 fuzz target: the bytes become scratch file input.e57, opened as
// the reader opens it (io/formats/e57/e57_file.h: the header, page 0's CRC,
// the XML section's pages and their CRCs, the XML parsed into scans) and
// every scan's compressed vector decoded (its section header, its packets,
// each field's byte stream), the values of every block touched; then the
// file goes through pbpr::loadInputs as `pbpr-batch info` takes it.
// Every whole page's CRC-32C is rewritten to match the mutated bytes
// before the file is opened, so that a mutation reaches the XML and the
// packets instead of failing the CRC check nearly always (tests/
// test_e57_file.cpp checks the CRC check itself; a trailing part page keeps
// its bytes). pbpr::Error is expected; anything else is a finding.
#include <pbpr/error.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "fuzz_target.h"
#include "io/formats/e57/e57_file.h"

namespace {

// The input with every whole 1024-byte page's last 4 bytes set to the
// CRC-32C of its first 1020, most significant byte first.
std::string withPageCrcs(const std::uint8_t* data, std::size_t size) {
  std::string bytes(reinterpret_cast<const char*>(data), size);
  for (std::size_t page = 0; page + 1024 <= size; page += 1024) {
    const std::uint32_t crc = pbpr::io::e57::crc32c(bytes.data() + page, 1020);
    for (int i = 0; i < 4; ++i) bytes[page + 1020 + i] = static_cast<char>(crc >> (24 - 8 * i));
  }
  return bytes;
}

// Reads every record of every scan; returns a sum of them, so that no
// value goes unread.
double decodeEveryScan(const std::string& path) {
  const pbpr::io::e57::File file(path);
  double sum = 0.0;
  for (std::size_t s = 0; s < file.scans().size(); ++s)
    file.readRecords(s, [&](const pbpr::io::e57::RecordBlock& block) {
      for (const double* values : block.values)
        for (std::size_t i = 0; i < block.count; ++i) sum += values[i];
    });
  return sum;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes = withPageCrcs(data, size);
  const pbpr::fuzz::ScratchFile file(
      "input.e57", reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  try {
    volatile double sum = decodeEveryScan(file.path());
    (void)sum;
  } catch (const pbpr::Error& e) {
    pbpr::fuzz::noteError(e.what());  // a damaged file, reported as such
  } catch (const std::exception& e) {
    std::fprintf(stderr, "e57: %s escaped as %s\n", file.path().c_str(), e.what());
    std::abort();
  }
  pbpr::fuzz::loadExpectingOnlyErrors(file.path());
  return 0;
}
