#pragma once
// `pbpr-batch convert INPUT... -o OUT.copc.laz [--memory-limit SIZE]`: the
// inputs written as a COPC file (pbpr/copc.h).

#include <string>

#include "cli_util.h"

namespace pbpr::cli {

/// True for an output name ending in .copc.laz (any case).
bool isCopcOutput(const std::string& path);

/// Writes the inputs to `output` as COPC (several files without denoising:
/// loaded one at a time, never merged), building the octree within
/// `memoryLimit` ("" for the default, or a size such as 2G, 512M:
/// parseMemorySize). Prints
/// what it wrote on stderr. Returns the exit code.
int runConvertCopc(const InputArgs& input, const std::string& output,
                   const std::string& memoryLimit);

}  // namespace pbpr::cli
