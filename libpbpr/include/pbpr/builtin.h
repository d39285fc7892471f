#pragma once
// Procedural point sets that need no data files, addressed as builtin:NAME.

#include <pbpr/point_cloud.h>

#include <string>
#include <string_view>
#include <vector>

namespace pbpr {

/// The names accepted after "builtin:".
std::vector<std::string> builtinNames();

/// Makes builtin:NAME (without the prefix); throws UsageError listing the
/// valid names when it is unknown.
PointCloud makeBuiltin(std::string_view name);

/// A unit sphere sampled on a Fibonacci spiral, coloured by latitude and
/// longitude (so that orientation is visible in images).
PointCloud makeSphere(std::size_t pointCount = 40000, float radius = 1.0f);

}  // namespace pbpr
