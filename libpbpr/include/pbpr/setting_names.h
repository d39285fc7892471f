#pragma once
// The names the settings' parsers accept (parseNormalMode(), parseColorMode(),
// ...), in their order, from the same tables: for the programs' man pages
// and shell completion, and for anything else that lists the choices.

#include <string>
#include <vector>

namespace pbpr {

std::vector<std::string> normalModeNames();       ///< parseNormalMode (eibpr.h)
std::vector<std::string> surfaceModeNames();      ///< parseSurfaceMode
std::vector<std::string> pointPathNames();        ///< parsePointPath
std::vector<std::string> aovNames();              ///< parseAov
std::vector<std::string> lightModeNames();        ///< parseLightMode
std::vector<std::string> colorModeNames();        ///< parseColorMode (coloring.h)
std::vector<std::string> colormapNames();         ///< parseColormap, "gray" included
std::vector<std::string> elevationAxisNames();    ///< parseElevationAxis
std::vector<std::string> strokePlacementNames();  ///< parseStrokePlacement (painterly.h)
std::vector<std::string> grainSpaceNames();       ///< parseGrainSpace (painterly.h)
std::vector<std::string> sizeUnitNames();         ///< parseSizeUnit

}  // namespace pbpr
