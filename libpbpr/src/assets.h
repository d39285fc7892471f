#pragma once
// The files of assets/ at the top level (the built-in style presets),
// embedded into the library at build time (cmake/PbprEmbedFiles.cmake, the
// list in libpbpr/CMakeLists.txt). Names are paths below assets/:
// "styles/impasto.json".

#include <string_view>
#include <vector>

namespace pbpr::assets {

/// The file's text; empty when no file of that name is embedded.
std::string_view find(std::string_view name);

/// Every embedded file's name, in the order of the list.
std::vector<std::string_view> names();

}  // namespace pbpr::assets
