#pragma once
// What the bad-input suites share (test_bad_input.cpp, test_fuzz_findings.cpp):
// an input pbpr-batch must refuse, and the check that it did so cleanly.

#include <initializer_list>
#include <string>
#include <vector>

#include "run_process.h"

namespace pbpr::test {

/// An input file that pbpr-batch must refuse.
struct BadInput {
  std::string what;         ///< the trace's name: what is wrong with it
  std::string path;         ///< the file
  std::string mustMention;  ///< besides the file's name (e.g. ":3" for a line); "" for nothing
};

/// A clean refusal of `input` in `r`: no hang, no signal, exit 1, nothing
/// on stdout, and an error naming the file (and `mustMention`).
void expectCleanFailure(const BadInput& input, const ProcessResult& r);

/// `batch info FILE` of each input, in a process of its own (60 s at most),
/// refuses it cleanly (expectCleanFailure), each under its own trace.
void expectEachRefusedByInfo(const std::string& batch, const std::vector<BadInput>& inputs);

/// The bytes of `values` as 32-bit floats in this machine's order
/// (little-endian here): a binary body.
std::string floatBytes(std::initializer_list<float> values);

}  // namespace pbpr::test
