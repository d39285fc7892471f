#pragma once
// Reading point sets: INPUT strings are a file path or builtin:NAME.

#include <pbpr/point_cloud.h>

#include <string>

namespace pbpr {

/// True for "builtin:..." strings.
bool isBuiltinInput(const std::string& input);

/// Loads INPUT; throws pbpr::Error naming the input and the problem.
PointCloud loadInput(const std::string& input);

}  // namespace pbpr
