// Styles (JSON presets, the built-ins in assets/styles/, overrides) and the
// painterly settings' names and ranges. No GL context.
#include <gtest/gtest.h>
#include <pbpr/camera.h>
#include <pbpr/error.h>
#include <pbpr/painterly.h>
#include <pbpr/setting_names.h>
#include <pbpr/style.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <glm/glm.hpp>
#include <iterator>
#include <set>
#include <string>
#include <vector>

using namespace pbpr;
namespace fs = std::filesystem;

namespace {

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// The message of the exception `body` throws, which must be of type E.
template <typename E>
std::string messageOf(const std::function<void()>& body) {
  try {
    body();
  } catch (const E& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no exception";
  return "";
}

fs::path writeFile(const std::string& name, const std::string& text) {
  const fs::path dir = fs::path(PBPR_TEST_BINARY_DIR) / "style_tests";
  fs::create_directories(dir);
  const fs::path path = dir / name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

}  // namespace

// ---- names and ranges -------------------------------------------------------

TEST(PainterlyNames, RoundTripAndListTheChoices) {
  for (StrokePlacement p : {StrokePlacement::Anchored, StrokePlacement::Pixels}) {
    EXPECT_EQ(parseStrokePlacement(toString(p)), p);
  }
  for (SizeUnit u : {SizeUnit::Pixels, SizeUnit::Samples, SizeUnit::World}) {
    EXPECT_EQ(parseSizeUnit(toString(u)), u);
  }
  EXPECT_EQ(toString(StrokePlacement::Anchored), "anchored");
  EXPECT_EQ(toString(StrokePlacement::Pixels), "pixels");
  EXPECT_EQ(toString(SizeUnit::Samples), "samples");
  EXPECT_EQ(toString(SizeUnit::World), "world");

  std::string m = messageOf<UsageError>([] { parseStrokePlacement("random"); });
  EXPECT_TRUE(contains(m, "random") && contains(m, "anchored") && contains(m, "pixels")) << m;
  m = messageOf<UsageError>([] { parseSizeUnit("inches"); });
  EXPECT_TRUE(contains(m, "inches") && contains(m, "pixels") && contains(m, "samples") &&
              contains(m, "world"))
      << m;
}

TEST(PainterlySettings, DefaultsAreValid) {
  EXPECT_NO_THROW(PainterlySettings{}.validate());
  EXPECT_NO_THROW(PostSettings{}.validate());
}

// The default grain space is auto: the surface grain for a frame of a
// sequence, the screen grain for a still; a grain space written out is
// kept by both, and the style dump writes "auto".
TEST(PainterlySettings, AutoGrainIsSurfaceForASequenceAndScreenForAStill) {
  const PostSettings byDefault;
  EXPECT_EQ(byDefault.grainSpace, GrainSpace::Auto);
  EXPECT_EQ(byDefault.resolvedForSequence().grainSpace, GrainSpace::Surface);
  EXPECT_EQ(byDefault.resolvedForStill().grainSpace, GrainSpace::Screen);
  for (GrainSpace g : {GrainSpace::Screen, GrainSpace::Dynamic, GrainSpace::Surface}) {
    PostSettings set;
    set.grainSpace = g;
    EXPECT_EQ(set.resolvedForSequence().grainSpace, g) << toString(g);
    EXPECT_EQ(set.resolvedForStill().grainSpace, g) << toString(g);
  }
  PostSettings other;
  other.grainStrength = 0.5f;
  other.edgeDarkening = false;
  EXPECT_EQ(other.resolvedForSequence().grainStrength, 0.5f);  // the rest is kept
  EXPECT_FALSE(other.resolvedForSequence().edgeDarkening);
  EXPECT_EQ(toString(GrainSpace::Auto), "auto");
  EXPECT_EQ(parseGrainSpace("auto"), GrainSpace::Auto);
  EXPECT_EQ(grainSpaceNames().front(), "auto");
  EXPECT_TRUE(contains(toJson(Style{}), "\"grain_space\": \"auto\"")) << toJson(Style{});
  Style screen;
  applyOverrides(screen, {"painterly.post.grain_space=screen"});
  EXPECT_EQ(screen.painterly.post.resolvedForSequence().grainSpace, GrainSpace::Screen);
}

// first_frame: the world width that strokeSize pixels have at the first
// camera's target distance, strokeSize * 2 d tan(fov / 2) / H; the other
// units are kept as they are.
TEST(PainterlySettings, FirstFrameSizeResolvesToTheWorldSizeAtTheFirstCamera) {
  PainterlySettings p;
  p.sizeUnit = parseSizeUnit("first_frame");
  EXPECT_EQ(toString(p.sizeUnit), "first_frame");
  p.strokeSize = 14.0f;
  p.layers = 3;
  EXPECT_NO_THROW(p.validate());
  Camera first;
  first.eye = {1.0, 2.0, 6.0};
  first.target = {1.0, 2.0, 2.0};  // d = 4
  first.fovYDegrees = 40.0f;
  const PainterlySettings world = p.resolvedForFirstFrame(first, 384);
  EXPECT_EQ(world.sizeUnit, SizeUnit::World);
  const double expected = 14.0 * 2.0 * 4.0 * std::tan(glm::radians(20.0)) / 384.0;
  EXPECT_NEAR(world.strokeSize, expected, 1e-6);
  EXPECT_NEAR(world.strokeSize, 0.106, 0.001);  // the world size measured on builtin:scene
  EXPECT_EQ(world.layers, 3);                   // the rest is kept
  // Twice the distance, twice the size; twice the height, half.
  Camera farther = first;
  farther.eye = {1.0, 2.0, 10.0};
  EXPECT_NEAR(p.resolvedForFirstFrame(farther, 384).strokeSize, 2.0 * expected, 1e-6);
  EXPECT_NEAR(p.resolvedForFirstFrame(first, 768).strokeSize, 0.5 * expected, 1e-6);
  EXPECT_THROW(p.resolvedForFirstFrame(first, 0), UsageError);
  for (SizeUnit u : {SizeUnit::Pixels, SizeUnit::Samples, SizeUnit::World}) {
    PainterlySettings other;
    other.sizeUnit = u;
    other.strokeSize = 3.0f;
    const PainterlySettings kept = other.resolvedForFirstFrame(first, 384);
    EXPECT_EQ(kept.sizeUnit, u) << toString(u);
    EXPECT_EQ(kept.strokeSize, 3.0f) << toString(u);
  }
  const std::vector<std::string> names = sizeUnitNames();
  EXPECT_NE(std::find(names.begin(), names.end(), "first_frame"), names.end());
}

// The film style: the default with sizes fixed in the world from the first
// frame, three layers, lighter edges, the grain auto (surface on a path).
TEST(Style, FilmIsTheDefaultWithFirstFrameSizes) {
  const Style film = loadStyle("film");
  EXPECT_EQ(film.name, "film");
  EXPECT_NO_THROW(film.painterly.validate());
  EXPECT_EQ(film.painterly.sizeUnit, SizeUnit::FirstFrame);
  EXPECT_EQ(film.painterly.strokeSize, PainterlySettings{}.strokeSize);
  EXPECT_EQ(film.painterly.layers, 3);
  EXPECT_EQ(film.painterly.post.edgeStrength, 0.2f);
  EXPECT_EQ(film.painterly.post.grainSpace, GrainSpace::Auto);
  Style fromDefault = loadStyle("default");
  applyOverrides(fromDefault, {"painterly.size_unit=first_frame", "painterly.layers=3",
                               "painterly.post.edge_strength=0.2"});
  fromDefault.name = "film";
  EXPECT_EQ(toJson(film), toJson(fromDefault));  // nothing else differs from the default
}

TEST(PainterlySettings, ValidateCatchesEachBadField) {
  struct Case {
    const char* key;  // named in the message
    std::function<void(PainterlySettings&)> spoil;
  };
  const float nan = std::nanf("");
  const std::vector<Case> cases = {
      {"painterly.layers", [](auto& p) { p.layers = 0; }},
      {"painterly.layers", [](auto& p) { p.layers = 4; }},
      {"painterly.stroke_size", [](auto& p) { p.strokeSize = 0.0f; }},
      {"painterly.stroke_size", [](auto& p) { p.strokeSize = 2e6f; }},
      {"painterly.stroke_size", [nan](auto& p) { p.strokeSize = nan; }},
      {"painterly.aspect", [](auto& p) { p.aspect = 0.1f; }},
      {"painterly.aspect", [](auto& p) { p.aspect = 21.0f; }},
      {"painterly.spacing", [](auto& p) { p.spacing = 0.04f; }},
      {"painterly.spacing", [](auto& p) { p.spacing = 10.5f; }},
      {"painterly.opacity", [](auto& p) { p.opacity = -0.1f; }},
      {"painterly.opacity", [](auto& p) { p.opacity = 1.1f; }},
      {"painterly.size_jitter", [](auto& p) { p.sizeJitter = 1.5f; }},
      {"painterly.angle_jitter", [](auto& p) { p.angleJitter = 181.0f; }},
      {"painterly.angle_jitter", [](auto& p) { p.angleJitter = -1.0f; }},
      {"painterly.hue_jitter", [](auto& p) { p.hueJitter = 2.0f; }},
      {"painterly.saturation_jitter", [](auto& p) { p.saturationJitter = -0.5f; }},
      {"painterly.value_jitter", [](auto& p) { p.valueJitter = 1.01f; }},
      {"painterly.detail_threshold", [](auto& p) { p.detailThreshold = 1.5f; }},
      {"painterly.brush", [](auto& p) { p.brush.clear(); }},
      {"painterly.canvas", [](auto& p) { p.canvas.g = 1.2f; }},
      {"painterly.canvas", [](auto& p) { p.canvas.b = -0.01f; }},
      {"painterly.depth_tolerance", [](auto& p) { p.depthTolerance = 0.0f; }},
      {"painterly.post.grain_strength", [](auto& p) { p.post.grainStrength = 1.5f; }},
      {"painterly.post.grain_scale", [](auto& p) { p.post.grainScale = 0.0f; }},
      {"painterly.post.grain_scale", [](auto& p) { p.post.grainScale = 17.0f; }},
      {"painterly.post.edge_strength", [](auto& p) { p.post.edgeStrength = -0.2f; }},
      {"painterly.post.quantize_levels", [](auto& p) { p.post.quantizeLevels = 1; }},
      {"painterly.post.quantize_levels", [](auto& p) { p.post.quantizeLevels = 257; }},
      {"painterly.post.quantize_levels", [](auto& p) { p.post.quantizeLevels = -2; }},
      {"painterly.post.saturation", [](auto& p) { p.post.saturation = 4.5f; }},
      {"painterly.post.saturation", [](auto& p) { p.post.saturation = -1.0f; }},
      {"painterly.palette.colors", [](auto& p) { p.palette.colors = 0; }},
      {"painterly.palette.colors", [](auto& p) { p.palette.colors = 33; }},
      {"painterly.palette.strength", [](auto& p) { p.palette.strength = -0.1f; }},
      {"painterly.palette.strength", [](auto& p) { p.palette.strength = 1.01f; }},
      {"painterly.palette.strength", [nan](auto& p) { p.palette.strength = nan; }},
  };
  for (const Case& c : cases) {
    PainterlySettings p;
    c.spoil(p);
    const std::string m = messageOf<UsageError>([&] { p.validate(); });
    EXPECT_TRUE(contains(m, c.key)) << c.key << ": " << m;
  }
  // The edges of the ranges are valid.
  PainterlySettings p;
  p.layers = 3;
  p.aspect = 20.0f;
  p.spacing = 0.05f;
  p.opacity = 0.0f;
  p.angleJitter = 180.0f;
  p.post.quantizeLevels = 2;
  p.post.grainScale = 16.0f;
  p.post.saturation = 0.0f;
  p.palette.colors = 32;
  p.palette.strength = 1.0f;  // validate() reads no image: resolvePalette does
  EXPECT_NO_THROW(p.validate());
  p.post.quantizeLevels = 256;
  EXPECT_NO_THROW(p.validate());
  // post.validate() runs as part of the painterly settings.
  p.post.edgeStrength = 2.0f;
  EXPECT_THROW(p.validate(), UsageError);
  EXPECT_THROW(p.post.validate(), UsageError);
}

// ---- built-in styles and the JSON format -------------------------------------

TEST(Style, BuiltinsLoadAndValidate) {
  const std::vector<std::string> names = builtinStyleNames();
  for (const char* required :
       {"default", "impasto", "watercolour", "pointillist", "sketch", "film"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), required), names.end()) << required;
  }
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    const Style s = loadStyle(name);
    EXPECT_EQ(s.name, name);
    EXPECT_NO_THROW(s.eibpr.validate());
    EXPECT_NO_THROW(s.painterly.validate());
    EXPECT_FALSE(s.hasSize);  // the command line's size stays in charge
    EXPECT_FALSE(s.camera.has_value());
    if (s.painterly.sizeUnit == SizeUnit::Pixels) {
      EXPECT_GE(s.painterly.strokeSize, 8.0f);
      EXPECT_LE(s.painterly.strokeSize, 30.0f);
    }
  }
  EXPECT_EQ(toJson(loadStyle("default")), toJson(Style{}));

  const Style impasto = loadStyle("impasto");
  EXPECT_EQ(impasto.painterly.layers, 3);
  EXPECT_EQ(impasto.painterly.brush, "flat");
  EXPECT_GE(impasto.painterly.opacity, 0.95f);
  EXPECT_FALSE(impasto.painterly.overPassOne);
  EXPECT_GT(impasto.painterly.post.edgeStrength, PostSettings{}.edgeStrength);

  const Style water = loadStyle("watercolour");
  EXPECT_EQ(water.painterly.brush, "round");
  EXPECT_LE(water.painterly.opacity, 0.5f);
  EXPECT_GT(water.painterly.strokeSize, PainterlySettings{}.strokeSize);
  EXPECT_LT(water.painterly.post.saturation, 1.0f);
  EXPECT_GT(water.painterly.post.grainStrength, PostSettings{}.grainStrength);
  EXPECT_EQ(water.painterly.post.quantizeLevels, 0);

  const Style dots = loadStyle("pointillist");
  EXPECT_EQ(dots.painterly.brush, "round");
  EXPECT_EQ(dots.painterly.layers, 1);
  EXPECT_NEAR(dots.painterly.aspect, 1.0f, 0.2f);
  EXPECT_LT(dots.painterly.strokeSize, PainterlySettings{}.strokeSize);
  EXPECT_LT(dots.painterly.spacing, PainterlySettings{}.spacing);
  EXPECT_GT(dots.painterly.post.saturation, 1.2f);

  EXPECT_EQ(loadStyle("sketch").painterly.brush, "dry");

  // The palette presets name a built-in exemplar and pull by a strength.
  for (const char* name : {"nocturne", "harvest"}) {
    const Style s = loadStyle(name);
    EXPECT_EQ(s.painterly.palette.image, name);
    EXPECT_GT(s.painterly.palette.strength, 0.5f) << name;
    EXPECT_EQ(s.painterly.palette.colors, 8) << name;
  }
  EXPECT_TRUE(loadStyle("nocturne").painterly.palette.keepValue);
  EXPECT_FALSE(loadStyle("harvest").painterly.palette.keepValue);
  // Every other built-in has none.
  for (const std::string& name : names) {
    if (name != "nocturne" && name != "harvest") {
      EXPECT_FALSE(loadStyle(name).painterly.palette.active()) << name;
    }
  }
}

TEST(Style, PaletteKeysReadWriteAndOverride) {
  Style s = styleFromJson(
      R"({"painterly": {"palette": {"image": "my painting.jpg", "colors": 5, "strength": 0.3,
                                    "keep_value": false}}})",
      "palette.json");
  EXPECT_EQ(s.painterly.palette.image, "my painting.jpg");
  EXPECT_EQ(s.painterly.palette.colors, 5);
  EXPECT_FLOAT_EQ(s.painterly.palette.strength, 0.3f);
  EXPECT_FALSE(s.painterly.palette.keepValue);
  EXPECT_EQ(toJson(styleFromJson(toJson(s), "round-trip")), toJson(s));
  applyOverrides(s, {"painterly.palette.strength=1", "painterly.palette.image=harvest"});
  EXPECT_EQ(s.painterly.palette.image, "harvest");
  EXPECT_FLOAT_EQ(s.painterly.palette.strength, 1.0f);
  const std::string k =
      messageOf<UsageError>([&] { applyOverrides(s, {"painterly.palette.colors=40"}); });
  EXPECT_TRUE(contains(k, "painterly.palette.colors must be 1..32")) << k;
  EXPECT_EQ(s.painterly.palette.colors, 5);  // unchanged: all or nothing
  const std::string unknown =
      messageOf<Error>([] { styleFromJson(R"({"painterly": {"palette": {"k": 3}}})", "k.json"); });
  EXPECT_TRUE(contains(unknown, "k.json") &&
              contains(unknown, "image, colors, strength, keep_value"))
      << unknown;
}

// The built-ins are the files of assets/styles/, embedded at build time.
TEST(Style, EveryPresetFileIsABuiltinThatLoadsAsTheFileSays) {
  std::set<std::string> files;
  for (const auto& entry : fs::directory_iterator(fs::path(PBPR_ASSETS_DIR) / "styles")) {
    if (entry.path().extension() == ".json") files.insert(entry.path().stem().string());
  }
  const std::vector<std::string> names = builtinStyleNames();
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()), files)
      << "every assets/styles/*.json is listed in libpbpr/CMakeLists.txt (PBPR_ASSETS)";
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size());
  for (const std::string& name : files) {
    SCOPED_TRACE(name);
    const fs::path path = fs::path(PBPR_ASSETS_DIR) / "styles" / (name + ".json");
    std::ifstream in(path, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const Style builtin = loadStyle(name);
    // The embedded copy is the file as it stands.
    EXPECT_EQ(toJson(builtin), toJson(styleFromJson(text, path.string())));
    EXPECT_EQ(toJson(styleFromJson(toJson(builtin), "round-trip")), toJson(builtin));
    // A built-in sets its name and pass two only: pass one, the size and
    // the camera are the command line's.
    Style passTwoOnly;
    passTwoOnly.name = builtin.name;
    passTwoOnly.painterly = builtin.painterly;
    EXPECT_EQ(toJson(builtin), toJson(passTwoOnly));
  }
}

TEST(Style, UnknownNameListsTheBuiltins) {
  const std::string m = messageOf<UsageError>([] { loadStyle("no-such-style"); });
  EXPECT_TRUE(contains(m, "no-such-style")) << m;
  for (const std::string& name : builtinStyleNames()) EXPECT_TRUE(contains(m, name)) << m;
}

TEST(Style, JsonWritesEveryKey) {
  const std::string j = toJson(Style{});
  for (const char* key : {"\"name\"",           "\"eibpr\"",
                          "\"buffer_ratio\"",   "\"auto_samples\"",
                          "\"gamma\"",          "\"gamma_factor\"",
                          "\"neighbourhood\"",  "\"edge_tau\"",
                          "\"splat_scale\"",    "\"normals\"",
                          "\"surface\"",        "\"point_path\"",
                          "\"background\"",     "\"transparent_background\"",
                          "\"material_color\"", "\"ambient\"",
                          "\"diffuse\"",        "\"specular\"",
                          "\"shininess\"",      "\"profile\"",
                          "\"ssaa\"",           "\"painterly\"",
                          "\"placement\"",      "\"layers\"",
                          "\"stroke_size\"",    "\"size_unit\"",
                          "\"aspect\"",         "\"anisotropic\"",
                          "\"spacing\"",        "\"opacity\"",
                          "\"size_jitter\"",    "\"angle_jitter\"",
                          "\"hue_jitter\"",     "\"saturation_jitter\"",
                          "\"value_jitter\"",   "\"detail_threshold\"",
                          "\"brush\"",          "\"over_pass_one\"",
                          "\"canvas\"",         "\"depth_tolerance\"",
                          "\"seed\"",           "\"post\"",
                          "\"canvas_grain\"",   "\"grain_strength\"",
                          "\"grain_scale\"",    "\"edge_darkening\"",
                          "\"edge_strength\"",  "\"quantize_levels\"",
                          "\"saturation\"",     "\"palette\"",
                          "\"image\"",          "\"colors\"",
                          "\"strength\"",       "\"keep_value\""}) {
    EXPECT_TRUE(contains(j, key)) << key << "\n" << j;
  }
  EXPECT_TRUE(contains(j, "\"normals\": \"pca\"")) << j;
  EXPECT_TRUE(contains(j, "\"grain_strength\": 0.06")) << j;  // shortest float, not 0.0599999...
  EXPECT_TRUE(contains(j, "\n  \"eibpr\": {")) << j;          // 2-space indentation
  // Optional parts are left out when not set.
  EXPECT_FALSE(contains(j, "\"camera\"")) << j;
  EXPECT_FALSE(contains(j, "\"width\"")) << j;
}

TEST(Style, JsonRoundTripsExactly) {
  std::vector<Style> styles;
  for (const std::string& name : builtinStyleNames()) styles.push_back(loadStyle(name));
  Style odd;
  odd.name = "odd \"quoted\" name";
  odd.hasSize = true;
  odd.eibpr.width = 640;
  odd.eibpr.height = 360;
  odd.eibpr.normals = NormalMode::Average;
  odd.eibpr.surface = SurfaceMode::Splats;
  odd.eibpr.pointPath = PointPath::Compute;
  odd.eibpr.gamma = 0.0123456789f;
  odd.eibpr.background = {0.1f, 0.2f, 0.3f};
  odd.eibpr.profile = true;
  odd.eibpr.light = LightMode::Headlight;
  odd.eibpr.keyLight = {0.25f, -1.0f / 3.0f, 2.0f};
  odd.painterly.fade = 0.0f;
  odd.painterly.placement = StrokePlacement::Pixels;
  odd.painterly.sizeUnit = SizeUnit::World;
  odd.painterly.strokeSize = 1.0f / 3.0f;
  odd.painterly.seed = 4294967295u;
  odd.painterly.brush = "/tmp/brush one.png";
  odd.painterly.post.quantizeLevels = 7;
  Camera cam;
  cam.eye = {-1.5f, 2.25f, 3.1f};
  cam.target = {0.1f, 0.0f, -0.2f};
  cam.fovYDegrees = 33.3f;
  cam.nearPlane = 0.05f;
  cam.farPlane = 50.0f;
  odd.camera = cam;
  styles.push_back(odd);

  for (const Style& s : styles) {
    SCOPED_TRACE(s.name);
    const std::string text = toJson(s);
    const Style back = styleFromJson(text, "round-trip");
    EXPECT_EQ(toJson(back), text);
    EXPECT_EQ(back.hasSize, s.hasSize);
    EXPECT_EQ(back.camera.has_value(), s.camera.has_value());
  }
  const Style back = styleFromJson(toJson(odd), "round-trip");
  EXPECT_EQ(back.painterly.strokeSize, odd.painterly.strokeSize);  // bit-exact
  EXPECT_EQ(back.eibpr.gamma, odd.eibpr.gamma);
  EXPECT_EQ(back.painterly.seed, 4294967295u);
  ASSERT_TRUE(back.camera);
  EXPECT_EQ(back.camera->eye, cam.eye);
  EXPECT_EQ(back.camera->farPlane, 50.0f);
}

TEST(Style, SavedFileLoads) {
  Style s = loadStyle("watercolour");
  s.name = "my watercolour";
  s.painterly.layers = 3;
  const fs::path path = writeFile("saved.json", toJson(s));
  const Style loaded = loadStyle(path.string());
  EXPECT_EQ(toJson(loaded), toJson(s));
  EXPECT_EQ(loaded.painterly.layers, 3);
}

TEST(Style, MissingKeysKeepTheirDefaults) {
  const Style s = styleFromJson(
      R"({"painterly": {"layers": 3, "post": {"saturation": 1.5}}, "width": 800})", "partial");
  EXPECT_EQ(s.painterly.layers, 3);
  EXPECT_FLOAT_EQ(s.painterly.post.saturation, 1.5f);
  EXPECT_TRUE(s.hasSize);
  EXPECT_EQ(s.eibpr.width, 800);
  EXPECT_EQ(s.eibpr.height, 512);
  EXPECT_EQ(s.name, "default");
  EXPECT_FLOAT_EQ(s.painterly.strokeSize, PainterlySettings{}.strokeSize);
  EXPECT_FLOAT_EQ(s.painterly.post.grainStrength, PostSettings{}.grainStrength);
  EXPECT_FALSE(s.camera);

  const Style withCamera = styleFromJson(R"({"camera": {"eye": [0, 1, 4]}})", "cam");
  ASSERT_TRUE(withCamera.camera);
  EXPECT_EQ(withCamera.camera->eye, glm::dvec3(0.0, 1.0, 4.0));
  EXPECT_EQ(withCamera.camera->target, Camera{}.target);

  EXPECT_TRUE(styleFromJson(R"({"camera": {}})", "empty camera").camera);

  // Comments are allowed in a preset.
  EXPECT_EQ(styleFromJson("{ // a note\n \"painterly\": {\"layers\": 1} }", "c").painterly.layers,
            1);
}

TEST(Style, FileErrorsNameTheFileAndTheKey) {
  struct Case {
    const char* file;
    const char* json;
    std::vector<std::string> mentions;
  };
  const std::vector<Case> cases = {
      {"unknown_key.json", R"({"painterly": {"layerz": 2}})", {"painterly.layerz", "unknown"}},
      {"unknown_top.json", R"({"colour": 2})", {"colour", "unknown"}},
      {"unknown_post.json", R"({"painterly": {"post": {"blur": 1}}})", {"painterly.post.blur"}},
      {"wrong_type.json", R"({"painterly": {"layers": "two"}})", {"painterly.layers", "integer"}},
      {"wrong_bool.json", R"({"eibpr": {"profile": 1}})", {"eibpr.profile", "true or false"}},
      {"wrong_float.json", R"({"painterly": {"opacity": true}})", {"painterly.opacity", "number"}},
      {"wrong_array.json", R"({"eibpr": {"background": [1, 1]}})", {"eibpr.background", "3"}},
      {"wrong_group.json", R"({"painterly": 3})", {"painterly", "object"}},
      {"fraction.json", R"({"painterly": {"layers": 2.5}})", {"painterly.layers", "integer"}},
      {"range.json", R"({"painterly": {"layers": 5}})", {"painterly.layers", "1..3"}},
      {"range_post.json",
       R"({"painterly": {"post": {"quantize_levels": 1}}})",
       {"painterly.post.quantize_levels", "2..256"}},
      {"range_eibpr.json", R"({"eibpr": {"neighbourhood": 4}})", {"eibpr.neighbourhood"}},
      {"range_size.json", R"({"width": 0})", {"width"}},
      {"bad_enum.json", R"({"eibpr": {"normals": "magic"}})", {"eibpr.normals", "pca", "average"}},
      {"bad_unit.json", R"({"painterly": {"size_unit": "cm"}})", {"painterly.size_unit", "world"}},
      {"bad_seed.json", R"({"painterly": {"seed": -1}})", {"painterly.seed"}},
      {"bad_camera.json", R"({"camera": {"eye": [0, 0, 0]}})", {"camera"}},
      {"not_object.json", R"([1, 2, 3])", {"object"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file);
    const fs::path path = writeFile(c.file, c.json);
    const std::string m = messageOf<Error>([&] { loadStyle(path.string()); });
    EXPECT_TRUE(contains(m, path.string())) << m;
    for (const std::string& part : c.mentions) EXPECT_TRUE(contains(m, part)) << m;
  }
  // The example of the docs, as a message: "FILE: painterly.layers must be 1..3, got 5".
  const fs::path path = writeFile("style.json", R"({"painterly": {"layers": 5}})");
  const std::string m = messageOf<Error>([&] { loadStyle(path.string()); });
  EXPECT_TRUE(contains(m, path.string() + ": painterly.layers")) << m;
}

TEST(Style, NotJsonNamesTheFileAndThePosition) {
  const fs::path path = writeFile("broken.json", "{\n  \"painterly\": {\"layers\": 2,,}\n}\n");
  const std::string m = messageOf<Error>([&] { loadStyle(path.string()); });
  EXPECT_TRUE(contains(m, path.string())) << m;
  EXPECT_TRUE(contains(m, "line 2")) << m;
  EXPECT_TRUE(contains(m, "column")) << m;
  EXPECT_THROW(styleFromJson("", "empty"), Error);
}

TEST(Style, OverridesSetNumbersBoolsStringsArraysAndNestedKeys) {
  Style s = loadStyle("impasto");
  applyOverrides(
      s, {"painterly.stroke_size=20", "painterly.anisotropic=true", "painterly.brush=dry",
          "painterly.canvas=[1,0,0]", "painterly.post.saturation=1.3", "eibpr.normals=average",
          "painterly.post.canvas_grain=false", "name=2024", " painterly.layers = 1 "});
  EXPECT_FLOAT_EQ(s.painterly.strokeSize, 20.0f);
  EXPECT_TRUE(s.painterly.anisotropic);
  EXPECT_EQ(s.painterly.brush, "dry");
  EXPECT_EQ(s.painterly.canvas, glm::vec3(1.0f, 0.0f, 0.0f));
  EXPECT_FLOAT_EQ(s.painterly.post.saturation, 1.3f);
  EXPECT_FALSE(s.painterly.post.canvasGrain);
  EXPECT_EQ(s.eibpr.normals, NormalMode::Average);
  EXPECT_EQ(s.name, "2024");
  EXPECT_EQ(s.painterly.layers, 1);
  EXPECT_FALSE(s.hasSize);
  EXPECT_FALSE(s.camera);

  applyOverrides(s, {"width=640", "camera.eye=-1,0,3", "camera.fov_y_degrees=30",
                     "painterly.post={\"quantize_levels\": 8}", "painterly.brush=\"round\""});
  EXPECT_TRUE(s.hasSize);
  EXPECT_EQ(s.eibpr.width, 640);
  ASSERT_TRUE(s.camera);
  EXPECT_EQ(s.camera->eye, glm::dvec3(-1.0, 0.0, 3.0));
  EXPECT_FLOAT_EQ(s.camera->fovYDegrees, 30.0f);
  EXPECT_EQ(s.painterly.post.quantizeLevels, 8);
  EXPECT_FLOAT_EQ(s.painterly.post.saturation, 1.3f);  // the rest of post is kept
  EXPECT_EQ(s.painterly.brush, "round");
}

TEST(Style, BadOverridesAreUsageErrorsNamingTheKey) {
  const Style before = loadStyle("pointillist");
  struct Case {
    const char* item;
    std::vector<std::string> mentions;
  };
  const std::vector<Case> cases = {
      {"painterly.layerz=2", {"painterly.layerz", "layers"}},
      {"paint.layers=2", {"paint.layers"}},
      {"painterly.post.blur=1", {"painterly.post.blur", "saturation"}},
      {"painterly.layers=many", {"painterly.layers", "integer"}},
      {"painterly.layers=7", {"painterly.layers", "1..3"}},
      {"painterly.opacity=2", {"painterly.opacity", "[0, 1]"}},
      {"painterly.anisotropic=yes", {"painterly.anisotropic", "true or false"}},
      {"painterly.canvas=[1,0]", {"painterly.canvas", "3 numbers"}},
      {"painterly.placement=everywhere", {"painterly.placement", "anchored"}},
      {"painterly.brush=", {"painterly.brush"}},
      {"painterly.post.grain_scale=0", {"painterly.post.grain_scale"}},
      {"painterly.stroke_size", {"key=value"}},
      {"camera.eye=[0,0,0]", {"camera"}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.item);
    Style s = before;
    const std::string m = messageOf<UsageError>([&] { applyOverrides(s, {c.item}); });
    for (const std::string& part : c.mentions) EXPECT_TRUE(contains(m, part)) << m;
    EXPECT_EQ(toJson(s), toJson(before));  // nothing changed
  }
  // All or nothing: a good override before a bad one is not applied either.
  Style s = before;
  EXPECT_THROW(applyOverrides(s, {"painterly.layers=2", "painterly.layers=9"}), UsageError);
  EXPECT_EQ(s.painterly.layers, before.painterly.layers);
}

// Hostile JSON: 100,000 nested arrays would overflow the stack, 300,000
// keys would take minutes (an ordered object finds its keys one by one).
// Limits, each with an error naming the source.
TEST(Style, HostileJsonMeetsTheLimitsWithAClearError) {
  const auto message = [](const std::string& text, const std::string& source) {
    try {
      styleFromJson(text, source);
    } catch (const UsageError& e) {
      return std::string("usage error: ") + e.what();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const std::string nested = std::string(100000, '[') + std::string(100000, ']');
  EXPECT_EQ(message(nested, "deep.json"),
            "deep.json: nested more than 16 levels deep; a style is at most that");
  std::string keys = "{\"painterly\": {";
  for (int i = 0; i < 5000; ++i) keys += (i ? ",\"k" : "\"k") + std::to_string(i) + "\": 1";
  keys += "}}";
  EXPECT_EQ(message(keys, "keys.json"),
            "keys.json: an object with more than 1000 keys; a style has at most that many");
  const std::string big = "{\"name\": \"" + std::string(2 << 20, 'a') + "\"}";
  EXPECT_NE(message(big, "big.json").find("big.json: 2097164 bytes; a style is at most 1 MiB"),
            std::string::npos)
      << message(big, "big.json");
  // A real style nests three levels and is far from the limits.
  EXPECT_EQ(message(toJson(loadStyle("impasto")), "impasto"), "accepted");
  // --set values meet them too, as usage errors.
  Style s = loadStyle("default");
  EXPECT_THROW(applyOverrides(s, {"painterly=" + std::string(40, '[') + std::string(40, ']')}),
               UsageError);
  // A number beyond double's range is no JSON nlohmann parses (out_of_range, not a
  // parse_error): an error naming the file, in a file and in --set.
  EXPECT_EQ(message(R"({"painterly": {"stroke_size": 1e400}})", "huge.json")
                .rfind("huge.json: not valid JSON: ", 0),
            0u)
      << message(R"({"painterly": {"stroke_size": 1e400}})", "huge.json");
  try {
    applyOverrides(s, {"painterly.stroke_size=1e400"});
    ADD_FAILURE() << "accepted";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("painterly.stroke_size"), std::string::npos) << e.what();
  }
  // Text that is not UTF-8, as a string field's value and as any other: a usage error naming
  // the key, not nlohmann's type_error.
  for (const char* key : {"name", "painterly.post.saturation"}) {
    try {
      applyOverrides(s, {std::string(key) + "=wat\xe9\xff"});
      ADD_FAILURE() << key << ": accepted";
    } catch (const UsageError& e) {
      EXPECT_EQ(std::string(e.what()),
                "--set " + std::string(key) + ": the value is not valid UTF-8 text");
    }
  }
  // A vector's value without brackets ("1,0,0") is bracketed and parsed again: that parse
  // meets the limits as well (unlimited, it would overflow the stack).
  try {
    applyOverrides(s, {"eibpr.background=1," + nested});
    ADD_FAILURE() << "accepted";
  } catch (const UsageError& e) {
    EXPECT_STREQ(
        e.what(),
        "--set eibpr.background: nested more than 16 levels deep; a style is at most that");
  }
}
