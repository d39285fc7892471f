#pragma once
// A check of PCD headers and sizes that runs before PCL sees a file: PCL
// 1.13's loadPCDFile crashes (segmentation fault) on some malformed files,
// random bytes among them. Throws pbpr::Error naming the file and the
// problem; returns normally when PCL can be trusted with the file.

#include <string>

namespace pbpr::io {

void checkPcdFile(const std::string& path);

}  // namespace pbpr::io
