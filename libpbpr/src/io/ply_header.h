#pragma once
// A check of PLY headers and sizes before PCL's reader runs: PCL reports a
// broken PLY file only as "failed" (and prints the reason to the console),
// so the cases a user meets (truncation, a count the data does not hold, an
// unknown property type) are found here and named. Throws pbpr::Error.

#include <string>

namespace pbpr::io {

void checkPlyFile(const std::string& path);

}  // namespace pbpr::io
