// The names of the settings' enums, one table each: the name a style key,
// a command-line option and a message use, its parser and the "choose one
// of" message (choices.h), for pass one's and pass two's settings alike.

#include <pbpr/eibpr.h>
#include <pbpr/painterly.h>

#include <string_view>
#include <utility>

#include "choices.h"

namespace pbpr {

using detail::nameOf;
using detail::parseChoice;

namespace {
constexpr std::pair<const char*, NormalMode> kNormals[] = {
    {"pca", NormalMode::Pca}, {"average", NormalMode::Average}, {"file", NormalMode::File}};
constexpr std::pair<const char*, SurfaceMode> kSurfaces[] = {
    {"hybrid", SurfaceMode::Hybrid}, {"mesh", SurfaceMode::Mesh}, {"splats", SurfaceMode::Splats}};
constexpr std::pair<const char*, PointPath> kPaths[] = {
    {"auto", PointPath::Auto}, {"raster", PointPath::Raster}, {"compute", PointPath::Compute}};
constexpr std::pair<const char*, Aov> kAovs[] = {{"color", Aov::Color},
                                                 {"normal", Aov::Normal},
                                                 {"depth", Aov::Depth},
                                                 {"e1", Aov::E1},
                                                 {"count", Aov::Count}};
constexpr std::pair<const char*, LightMode> kLights[] = {{"key", LightMode::Key},
                                                         {"headlight", LightMode::Headlight}};
constexpr std::pair<const char*, StrokePlacement> kPlacements[] = {
    {"anchored", StrokePlacement::Anchored}, {"pixels", StrokePlacement::Pixels}};
constexpr std::pair<const char*, SizeUnit> kSizeUnits[] = {
    {"pixels", SizeUnit::Pixels}, {"samples", SizeUnit::Samples}, {"world", SizeUnit::World}};
}  // namespace

std::string_view toString(NormalMode m) { return nameOf(m, kNormals); }
std::string_view toString(SurfaceMode m) { return nameOf(m, kSurfaces); }
std::string_view toString(PointPath m) { return nameOf(m, kPaths); }
std::string_view toString(Aov a) { return nameOf(a, kAovs); }
std::string_view toString(LightMode m) { return nameOf(m, kLights); }
NormalMode parseNormalMode(std::string_view s) { return parseChoice(s, "normal mode", kNormals); }
SurfaceMode parseSurfaceMode(std::string_view s) {
  return parseChoice(s, "surface mode", kSurfaces);
}
PointPath parsePointPath(std::string_view s) { return parseChoice(s, "point path", kPaths); }
Aov parseAov(std::string_view s) { return parseChoice(s, "AOV", kAovs); }
LightMode parseLightMode(std::string_view s) { return parseChoice(s, "light", kLights); }
std::string_view toString(StrokePlacement p) { return nameOf(p, kPlacements); }
std::string_view toString(SizeUnit u) { return nameOf(u, kSizeUnits); }
StrokePlacement parseStrokePlacement(std::string_view s) {
  return parseChoice(s, "stroke placement", kPlacements);
}
SizeUnit parseSizeUnit(std::string_view s) { return parseChoice(s, "size unit", kSizeUnits); }

}  // namespace pbpr
