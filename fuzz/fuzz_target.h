#pragma once
// What the fuzz targets share (docs/testing.md, "Fuzzing"): each target
// is one LLVMFuzzerTestOneInput that hands the bytes to one of the
// library's parsing entry points. libFuzzer links it with its own main
// (`make fuzz`, build-fuzz/); replay_main.cpp links it with a main of ours
// that feeds it every file of a corpus (the fuzz_* ctest cases, any
// compiler).
//
// The contract a target checks: the library either succeeds or throws
// pbpr::Error (UsageError included) with a message. Anything else that
// escapes, another exception (vector::_M_range_check), a crash, a leak, a
// time-out, is a finding.

#include <cstddef>
#include <cstdint>
#include <string>

namespace pbpr {
struct Style;
}

namespace pbpr::fuzz {

/// A folder of this process's own for the files the readers that take
/// paths are given: $PBPR_FUZZ_SCRATCH when set (the ctest cases point it
/// into the build tree), else /dev/shm (memory, for the fuzzing speed) or
/// $TMPDIR. Made on first use, removed at exit.
const std::string& scratchDir();

/// A file in scratchDir() holding the input's bytes, removed when this
/// goes. `name` gives the extension the readers dispatch on ("input.ply").
class ScratchFile {
 public:
  ScratchFile(const std::string& name, const std::uint8_t* data, std::size_t size);
  ~ScratchFile();
  ScratchFile(const ScratchFile&) = delete;
  ScratchFile& operator=(const ScratchFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

/// Writes `bytes` to `path` whole; aborts (a broken harness, not a finding
/// of the library) when it cannot.
void writeFileOrDie(const std::string& path, const std::string& bytes);

/// Reads the file through pbpr::loadInputs as `pbpr-batch info` would,
/// without the sampling-interval pass (PCL's k-d tree, not a parser):
/// dispatch on the extension, the fast readers or PCL's, validation of the
/// cloud. pbpr::Error is expected; every other exception is a finding.
void loadExpectingOnlyErrors(const std::string& path);

/// Writes the style as JSON (toJson), reads that back (styleFromJson) and
/// writes it again: aborts, printing both, unless the two texts are the
/// same. `what` says where the style came from.
void checkRoundTrip(const Style& style, const char* what);

/// Runs `body`; returns normally for pbpr::Error, aborts with the message
/// for any other exception (the library must name its problem).
template <class Body>
void expectOnlyErrors(const char* what, Body&& body);

[[noreturn]] void abortOnForeignException(const char* what, const char* message);

/// With PBPR_FUZZ_VERBOSE=1, prints the expected errors too (is a seed
/// accepted? what does an input give?); quiet otherwise.
void noteError(const char* message);

}  // namespace pbpr::fuzz

#include <pbpr/error.h>

#include <exception>

template <class Body>
void pbpr::fuzz::expectOnlyErrors(const char* what, Body&& body) {
  try {
    body();
  } catch (const pbpr::Error& e) {
    noteError(e.what());  // the library's own report of a bad input: the expected outcome
  } catch (const std::exception& e) {
    abortOnForeignException(what, e.what());
  }
}
