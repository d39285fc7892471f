// The names of the settings' enums, one table each: the name a style key,
// a command-line option and a message use, its parser and the "choose one
// of" message (choices.h), for pass one's and pass two's settings alike.

#include <pbpr/coloring.h>
#include <pbpr/eibpr.h>
#include <pbpr/painterly.h>
#include <pbpr/setting_names.h>

#include <string_view>
#include <utility>

#include "choices.h"

namespace pbpr {

using detail::nameOf;
using detail::namesOf;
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
constexpr std::pair<const char*, ColorMode> kColorModes[] = {
    {"auto", ColorMode::Auto},
    {"rgb", ColorMode::Rgb},
    {"intensity", ColorMode::Intensity},
    {"elevation", ColorMode::Elevation},
    {"classification", ColorMode::Classification},
    {"scan", ColorMode::Scan},
    {"normal", ColorMode::Normal},
    {"material", ColorMode::Material}};
constexpr std::pair<const char*, Colormap> kColormaps[] = {
    {"turbo", Colormap::Turbo},
    {"viridis", Colormap::Viridis},
    {"inferno", Colormap::Inferno},
    {"magma", Colormap::Magma},
    {"plasma", Colormap::Plasma},
    {"cividis", Colormap::Cividis},
    {"parula", Colormap::Parula},
    {"jet", Colormap::Jet},
    {"hot", Colormap::Hot},
    {"bone", Colormap::Bone},
    {"autumn", Colormap::Autumn},
    {"winter", Colormap::Winter},
    {"rainbow", Colormap::Rainbow},
    {"ocean", Colormap::Ocean},
    {"summer", Colormap::Summer},
    {"spring", Colormap::Spring},
    {"cool", Colormap::Cool},
    {"hsv", Colormap::Hsv},
    {"pink", Colormap::Pink},
    {"twilight", Colormap::Twilight},
    {"twilight_shifted", Colormap::TwilightShifted},
    {"deepgreen", Colormap::DeepGreen},
    {"grey", Colormap::Grey},
    {"gray", Colormap::Grey}};
constexpr std::pair<const char*, ElevationAxis> kAxes[] = {
    {"x", ElevationAxis::X}, {"y", ElevationAxis::Y}, {"z", ElevationAxis::Z}};
constexpr std::pair<const char*, StrokePlacement> kPlacements[] = {
    {"anchored", StrokePlacement::Anchored}, {"pixels", StrokePlacement::Pixels}};
constexpr std::pair<const char*, GrainSpace> kGrainSpaces[] = {{"auto", GrainSpace::Auto},
                                                               {"screen", GrainSpace::Screen},
                                                               {"dynamic", GrainSpace::Dynamic},
                                                               {"surface", GrainSpace::Surface}};
constexpr std::pair<const char*, SizeUnit> kSizeUnits[] = {{"pixels", SizeUnit::Pixels},
                                                           {"samples", SizeUnit::Samples},
                                                           {"world", SizeUnit::World},
                                                           {"first_frame", SizeUnit::FirstFrame}};
}  // namespace

std::string_view toString(NormalMode m) {
  return nameOf(m, kNormals);
}
std::string_view toString(SurfaceMode m) {
  return nameOf(m, kSurfaces);
}
std::string_view toString(PointPath m) {
  return nameOf(m, kPaths);
}
std::string_view toString(Aov a) {
  return nameOf(a, kAovs);
}
std::string_view toString(LightMode m) {
  return nameOf(m, kLights);
}
NormalMode parseNormalMode(std::string_view s) {
  return parseChoice(s, "normal mode", kNormals);
}
SurfaceMode parseSurfaceMode(std::string_view s) {
  return parseChoice(s, "surface mode", kSurfaces);
}
PointPath parsePointPath(std::string_view s) {
  return parseChoice(s, "point path", kPaths);
}
Aov parseAov(std::string_view s) {
  return parseChoice(s, "AOV", kAovs);
}
LightMode parseLightMode(std::string_view s) {
  return parseChoice(s, "light", kLights);
}
std::string_view toString(ColorMode m) {
  return nameOf(m, kColorModes);
}
std::string_view toString(Colormap m) {
  return nameOf(m, kColormaps);
}
std::string_view toString(ElevationAxis a) {
  return nameOf(a, kAxes);
}
ColorMode parseColorMode(std::string_view s) {
  return parseChoice(s, "colour mode", kColorModes);
}
Colormap parseColormap(std::string_view s) {
  return parseChoice(s, "colormap", kColormaps);
}
ElevationAxis parseElevationAxis(std::string_view s) {
  return parseChoice(s, "elevation axis", kAxes);
}
std::string_view toString(StrokePlacement p) {
  return nameOf(p, kPlacements);
}
std::string_view toString(SizeUnit u) {
  return nameOf(u, kSizeUnits);
}
StrokePlacement parseStrokePlacement(std::string_view s) {
  return parseChoice(s, "stroke placement", kPlacements);
}

std::string_view toString(GrainSpace g) {
  return nameOf(g, kGrainSpaces);
}

GrainSpace parseGrainSpace(std::string_view s) {
  return parseChoice(s, "grain space", kGrainSpaces);
}
SizeUnit parseSizeUnit(std::string_view s) {
  return parseChoice(s, "size unit", kSizeUnits);
}

std::vector<std::string> normalModeNames() {
  return namesOf(kNormals);
}
std::vector<std::string> surfaceModeNames() {
  return namesOf(kSurfaces);
}
std::vector<std::string> pointPathNames() {
  return namesOf(kPaths);
}
std::vector<std::string> aovNames() {
  return namesOf(kAovs);
}
std::vector<std::string> lightModeNames() {
  return namesOf(kLights);
}
std::vector<std::string> colorModeNames() {
  return namesOf(kColorModes);
}
std::vector<std::string> colormapNames() {
  return namesOf(kColormaps);
}
std::vector<std::string> elevationAxisNames() {
  return namesOf(kAxes);
}
std::vector<std::string> strokePlacementNames() {
  return namesOf(kPlacements);
}

std::vector<std::string> grainSpaceNames() {
  return namesOf(kGrainSpaces);
}
std::vector<std::string> sizeUnitNames() {
  return namesOf(kSizeUnits);
}

}  // namespace pbpr
