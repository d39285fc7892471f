#pragma once
// `pbpr-batch convert INPUT... -o OUT.copc.laz [--memory-limit SIZE]`: the
// inputs written as a COPC file (pbpr/copc.h).

#include <string>

#include "cli_util.h"

namespace pbpr::cli {

/// True for an output name ending in .copc.laz (any case).
bool isCopcOutput(const std::string& path);

/// Loads the inputs and writes `output` as COPC, building the octree within
/// `memoryLimit` ("" or a size such as 2G, 512M: parseByteSize). Prints
/// what it wrote on stderr. Returns the exit code.
int runConvertCopc(const InputArgs& input, const std::string& output,
                   const std::string& memoryLimit);

}  // namespace pbpr::cli
