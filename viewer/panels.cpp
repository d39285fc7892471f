// pbpr-viewer's ImGui panels (panels.h): one function a section of the
// settings window (Scene, View, Pass one, Strokes, Palette, Post, Style
// file) and the timing overlay.

#include "panels.h"

#include <imgui.h>
#include <imgui_stdlib.h>
#include <pbpr/brush.h>
#include <pbpr/palette.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <fstream>
#include <string>
#include <vector>

#include "views.h"

namespace pbpr::viewer {

void tooltip(const char* text) {
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", text);
}

namespace {

template <typename E>
bool combo(const char* label, E& value, const E* values, std::size_t count, const char* help) {
  int current = 0;
  for (std::size_t i = 0; i < count; ++i)
    if (values[i] == value) current = static_cast<int>(i);
  std::string names;
  for (std::size_t i = 0; i < count; ++i) names += std::string(toString(values[i])) + '\0';
  const bool changed = ImGui::Combo(label, &current, names.c_str());
  tooltip(help);
  if (changed) value = values[current];
  return changed;
}

template <typename E, std::size_t N>
bool combo(const char* label, E& value, const E (&values)[N], const char* help) {
  return combo(label, value, values, N, help);
}

// A slider with its explanation on hover.
void slider(const char* label, float& value, float lo, float hi, const char* format,
            const char* help) {
  ImGui::SliderFloat(label, &value, lo, hi, format);
  tooltip(help);
}

void scenePanel(App& app) {
  ImGui::InputText("input", &app.pathField);
  tooltip(
      "A point file (.ply .pcd .las .ptx .e57 .obj .xyz), a Stanford .conf or builtin:scene / "
      "builtin:sphere; or drop files on the window");
  ImGui::SameLine();
  if (ImGui::Button("Load") && !app.loader.busy()) startLoad(app, {app.pathField});
  ImGui::InputText("denoise", &app.denoise);
  tooltip("none, light, strong or sor,ror,voxel,mls: applied on the next load");
  if (app.loader.busy()) {
    ImGui::Text(app.loader.showingFirstLevel ? "refining %s ... %.1f s (a first level shown)"
                                             : "loading %s ... %.1f s",
                app.loader.inputs.front().c_str(), msSince(app.loader.started) / 1000.0);
  } else if (!app.loadError.empty()) {
    ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.4f, 1.0f), "%s", app.loadError.c_str());
  }
  ImGui::Text("%zu points, %zu scans, sampling interval %.4g", app.points, app.scans,
              app.samplingInterval);
  const std::string streaming = streamingStatus(app);
  if (!streaming.empty()) ImGui::Text("%s", streaming.c_str());
}

void viewPanel(App& app) {
  int v = static_cast<int>(app.view);
  if (ImGui::Combo("show", &v, kViewNames, IM_ARRAYSIZE(kViewNames)))
    app.view = static_cast<View>(v);
  tooltip(
      "What the window shows: the painting, pass one, its AOVs, the strokes without pass one, "
      "the reduced buffer");
  ImGui::Checkbox("turntable preview (T)", &app.turntable);
  ImGui::Text("F frame all, 1/3/7 views, P screenshot");
}

// Colour by attribute (pbpr/coloring.h): what colours the points, and the
// map and range of the scalar ones. The renderer makes the colours again
// when these change.
void colorPanel(ColorSettings& c) {
  const ColorMode modes[] = {
      ColorMode::Auto,           ColorMode::Rgb,  ColorMode::Intensity, ColorMode::Elevation,
      ColorMode::Classification, ColorMode::Scan, ColorMode::Normal,    ColorMode::Material};
  combo("colour", c.mode, modes,
        "auto: rgb, else intensity, else the material; classification: the ASPRS classes; "
        "normal: the world normal as colour");
  if (c.mode != ColorMode::Intensity && c.mode != ColorMode::Elevation && c.mode != ColorMode::Auto)
    return;
  // Every map the enum names, in its order (Grey last).
  std::vector<Colormap> maps;
  for (int i = 0; i <= static_cast<int>(Colormap::Grey); ++i)
    maps.push_back(static_cast<Colormap>(i));
  combo("colormap", c.colormap, maps.data(), maps.size(),
        "OpenCV's colour map for intensity and elevation");
  ImGui::DragFloatRange2("range (%)", &c.percentiles.x, &c.percentiles.y, 0.25f, 0.0f, 100.0f,
                         "%.1f", "%.1f", ImGuiSliderFlags_AlwaysClamp);
  if (!(c.percentiles.x < c.percentiles.y)) c.percentiles = ColorSettings{}.percentiles;
  tooltip("The map spans these percentiles of the cloud's values (outliers beyond are clamped)");
  ImGui::InputFloat2("values", &c.values.x, "%.6g");
  if (!(c.values.x <= c.values.y) || !std::isfinite(c.values.x) || !std::isfinite(c.values.y))
    c.values = ColorSettings{}.values;
  tooltip("An absolute range MIN, MAX instead of the percentiles (0, 0: the percentiles)");
  if (c.mode == ColorMode::Elevation) {
    const ElevationAxis axes[] = {ElevationAxis::X, ElevationAxis::Y, ElevationAxis::Z};
    combo("elevation axis", c.elevationAxis, axes, "The world axis elevation follows");
  }
}

void passOnePanel(EibprSettings& e) {
  slider("s (buffer ratio)", e.bufferRatio, 0.0f, 8.0f, "%.2f",
         "Screen / buffer size; 0: automatic (a buffer pixel spans auto-samples sampling "
         "intervals)");
  slider("auto samples", e.autoSamples, 0.5f, 8.0f, "%.2f",
         "Sampling intervals per buffer pixel when s is automatic");
  slider("gamma factor", e.gammaFactor, 0.5f, 12.0f, "%.2f",
         "Depth threshold gamma in sampling intervals (the paper: 1 to 3)");
  ImGui::SliderInt("k", &e.neighbourhood, 0, 7);
  if (e.neighbourhood > 0 && e.neighbourhood % 2 == 0) e.neighbourhood += 1;
  tooltip(
      "PCA neighbourhood k x k (odd); 0 chooses it per pixel from the data; 1 is the "
      "paper's cluster");
  slider("tau", e.edgeTau, 0.0f, 1.0f, "%.2f",
         "Edges, where |n.v| < tau, get splats behind the mesh");
  ImGui::SliderFloat("splat scale", &e.splatScale, 0.25f, 3.0f, "%.2f");
  slider("min opacity", e.minOpacity, 0.0f, 1.0f, "%.2f",
         "A Gaussian splat scene's Gaussians below this opacity are not painted");
  {
    const int factors[] = {1, 2, 4};
    int current = e.ssaa == 4 ? 2 : e.ssaa == 2 ? 1 : 0;
    if (ImGui::Combo("ssaa", &current,
                     "1 (off)\0"
                     "2\0"
                     "4\0"))
      e.ssaa = factors[current];
    tooltip(
        "Supersampling: the frame drawn N x N times larger and reduced in linear light "
        "(smoother edges; costs up to N^2)");
  }
  const NormalMode normals[] = {NormalMode::Pca, NormalMode::Average, NormalMode::File};
  combo("normals", e.normals, normals,
        "pca (the paper), average (older IBPR estimate) or file (the cloud's own normals, "
        "averaged per pixel)");
  const SurfaceMode surfaces[] = {SurfaceMode::Hybrid, SurfaceMode::Mesh, SurfaceMode::Splats};
  combo("surface", e.surface, surfaces,
        "hybrid (mesh + edge splats), mesh alone, splats of every point (baseline)");
  const PointPath paths[] = {PointPath::Auto, PointPath::Raster, PointPath::Compute};
  combo("point path", e.pointPath, paths, "raster (GL 3.3 points) or compute (GL 4.3 atomics)");
  ImGui::SliderFloat("LOD points/pixel", &e.lodPointsPerPixel, 0.0f, 64.0f, "%.1f");
  tooltip(
      "Level of detail: points a buffer pixel gets where the cloud is denser (0: every "
      "point of the chunks in view)");
  {
    int budget = static_cast<int>(std::clamp<std::int64_t>(e.pointBudget, -1, 1 << 30));
    if (ImGui::InputInt("point budget", &budget, 100000, 1000000))
      e.pointBudget = std::max(-1, budget);
    tooltip(
        "At most this many points a frame (-1: automatic, from the buffer size; 0: no "
        "limit)");
  }
  const LightMode lights[] = {LightMode::Key, LightMode::Headlight};
  combo("light", e.light, lights,
        "key: fixed in the world (shading holds still as you orbit); headlight: at the eye");
  if (e.light == LightMode::Key) {
    ImGui::SliderFloat3("key light", &e.keyLight.x, -1.0f, 1.0f, "%.2f");
    tooltip("Direction toward the key light, world coordinates");
    if (!(glm::length(e.keyLight) > 1e-3f)) e.keyLight = EibprSettings{}.keyLight;
  }
  ImGui::SliderFloat("ambient", &e.ambient, 0.0f, 1.0f);
  ImGui::SliderFloat("diffuse", &e.diffuse, 0.0f, 1.5f);
  ImGui::SliderFloat("specular", &e.specular, 0.0f, 1.0f);
  ImGui::SliderFloat("shininess", &e.shininess, 1.0f, 128.0f);
  ImGui::ColorEdit3("background", &e.background.r);
  ImGui::ColorEdit3("material", &e.materialColor.r);
  tooltip("Colour of points that are not coloured (no rgb, or colour: material)");
  colorPanel(e.color);
}

void strokesPanel(PainterlySettings& p) {
  const StrokePlacement placements[] = {StrokePlacement::Anchored, StrokePlacement::Pixels};
  combo("strokes", p.placement, placements,
        "Placement (--strokes, painterly.placement): anchored to the points (hold still) or "
        "pixels, one per buffer cell (the paper; swims)");
  static std::vector<std::string> brushes = builtinBrushNames();
  if (ImGui::BeginCombo("brush", p.brush.c_str())) {
    for (const std::string& b : brushes)
      if (ImGui::Selectable(b.c_str(), b == p.brush)) p.brush = b;
    ImGui::EndCombo();
  }
  tooltip("A built-in brush; a PNG brush can be set in a style file (painterly.brush)");
  ImGui::SliderInt("layers", &p.layers, 1, 3);
  tooltip("Coarse to fine; each finer layer halves the size and goes where detail is high");
  ImGui::SliderFloat("size", &p.strokeSize, 2.0f, 60.0f, "%.1f");
  const SizeUnit units[] = {SizeUnit::Pixels, SizeUnit::Samples, SizeUnit::World,
                            SizeUnit::FirstFrame};
  combo("size unit", p.sizeUnit, units,
        "pixels, sampling intervals, world units, or the world size pixels have at the first "
        "frame");
  ImGui::SliderFloat("aspect", &p.aspect, 0.5f, 8.0f);
  tooltip("Length / width, along the principal direction e1");
  ImGui::Checkbox("anisotropic", &p.anisotropic);
  tooltip("Stretch strokes by the eigenvalue ratio (the paper's future work)");
  ImGui::SliderFloat("spacing", &p.spacing, 0.1f, 2.0f);
  tooltip("Stroke spacing on screen, as a fraction of the stroke width (density)");
  ImGui::SliderFloat("opacity", &p.opacity, 0.05f, 1.0f);
  ImGui::SliderFloat("size jitter", &p.sizeJitter, 0.0f, 1.0f);
  ImGui::SliderFloat("angle jitter", &p.angleJitter, 0.0f, 90.0f, "%.0f deg");
  ImGui::SliderFloat("hue jitter", &p.hueJitter, 0.0f, 0.2f);
  ImGui::SliderFloat("saturation jitter", &p.saturationJitter, 0.0f, 0.5f);
  ImGui::SliderFloat("value jitter", &p.valueJitter, 0.0f, 0.5f);
  ImGui::SliderFloat("detail threshold", &p.detailThreshold, 0.0f, 1.0f);
  tooltip("Finer layers go where pass one's detail is above this");
  ImGui::SliderFloat("fade", &p.fade, 0.0f, 1.0f);
  tooltip(
      "Strokes that come and go as the view changes fade over this share of each test's "
      "range (0: they pop)");
  ImGui::Checkbox("over pass one", &p.overPassOne);
  ImGui::SliderFloat("underpaint", &p.underpaint, 0.0f, 1.0f);
  tooltip("Pass one's image painted under the strokes on its surface (0: the canvas between them)");
  ImGui::ColorEdit3("canvas", &p.canvas.r);
  int seed = static_cast<int>(p.seed);
  if (ImGui::InputInt("seed", &seed)) p.seed = static_cast<std::uint32_t>(std::max(seed, 0));
}

// The palette of `settings` as the strokes take it, read again only when its
// image or K change; `error` says why there is none.
const Palette& shownPalette(const PaletteSettings& settings, std::string& error) {
  static std::string key;
  static Palette palette;
  static std::string failure;
  const std::string wanted = std::to_string(settings.colors) + "|" + settings.image;
  if (wanted != key) {
    key = wanted;
    palette = {};
    failure.clear();
    try {
      if (!settings.image.empty()) palette = extractPalette(settings.image, settings.colors);
    } catch (const std::exception& e) {
      failure = e.what();
    }
  }
  error = failure;
  return palette;
}

// The palette from an exemplar (painterly.palette): the image, K, the
// strength, whether the scan's lightness stays, and its colours as swatches
// (each as wide as its share of the exemplar).
void palettePanel(PaletteSettings& p) {
  static std::vector<std::string> exemplars = builtinPaletteNames();
  if (ImGui::BeginCombo("exemplar", p.image.empty() ? "(none)" : p.image.c_str())) {
    for (const std::string& name : exemplars)
      if (ImGui::Selectable(name.c_str(), name == p.image)) p.image = name;
    ImGui::EndCombo();
  }
  tooltip("A built-in exemplar; or type an image file below (a painting: PNG, JPEG, ...)");
  ImGui::InputText("image", &p.image);
  ImGui::SliderInt("colours (K)", &p.colors, 1, 32);
  tooltip("The palette's colours: k-means in CIELAB over the exemplar");
  slider("strength", p.strength, 0.0f, 1.0f, "%.2f",
         "How far the strokes' colours move to their nearest palette colour (0: off)");
  ImGui::Checkbox("keep value", &p.keepValue);
  tooltip("Keep the scan's lightness and take the palette's hue and chroma");
  std::string error;
  const Palette& palette = shownPalette(p, error);
  if (!error.empty()) {
    ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.35f, 1.0f), "%s", error.c_str());
    return;
  }
  const float width = ImGui::GetContentRegionAvail().x;
  for (std::size_t i = 0; i < palette.colors.size(); ++i) {
    const glm::vec3& c = palette.colors[i];
    const std::string id = "##swatch" + std::to_string(i);
    const float w = std::max(6.0f, width * palette.shares[i] - ImGui::GetStyle().ItemSpacing.x);
    if (i > 0) ImGui::SameLine();
    ImGui::ColorButton(id.c_str(), ImVec4(c.r, c.g, c.b, 1.0f), ImGuiColorEditFlags_NoTooltip,
                       ImVec2(w, 22.0f));
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip(
          "#%02x%02x%02x, %.0f%% of the exemplar", static_cast<int>(c.r * 255.0f + 0.5f),
          static_cast<int>(c.g * 255.0f + 0.5f), static_cast<int>(c.b * 255.0f + 0.5f),
          100.0 * static_cast<double>(palette.shares[i]));
  }
}

void postPanel(PostSettings& post) {
  ImGui::Checkbox("canvas grain", &post.canvasGrain);
  ImGui::SliderFloat("grain strength", &post.grainStrength, 0.0f, 1.0f);
  ImGui::SliderFloat("grain scale", &post.grainScale, 0.25f, 8.0f);
  ImGui::Checkbox("edge darkening", &post.edgeDarkening);
  ImGui::SliderFloat("edge strength", &post.edgeStrength, 0.0f, 1.0f);
  ImGui::SliderInt("quantize levels", &post.quantizeLevels, 0, 32);
  if (post.quantizeLevels == 1) post.quantizeLevels = 2;
  ImGui::SliderFloat("saturation", &post.saturation, 0.0f, 2.5f);
}

// Saves the style (with the camera and size) or loads one; a built-in one
// replaces the settings at once.
void styleFilePanel(App& app, const Renderer& renderer) {
  const EibprSettings& e = app.style.eibpr;
  static int builtin = 0;
  static std::vector<std::string> styles = builtinStyleNames();
  std::string names;
  for (const std::string& s : styles) names += s + '\0';
  if (ImGui::Combo("built-in", &builtin, names.c_str())) {
    app.style = loadStyle(styles[static_cast<std::size_t>(builtin)]);
  }
  ImGui::InputText("file", &app.stylePath);
  if (ImGui::Button("Save")) {
    try {
      Style s = app.style;
      s.camera = orbitCamera(app.orbit, renderer, float(e.width) / float(e.height), app.upAxis);
      s.hasSize = true;
      std::ofstream(app.stylePath) << toJson(s);
      app.styleError = "saved " + app.stylePath;
    } catch (const std::exception& ex) {
      app.styleError = ex.what();
    }
  }
  ImGui::SameLine();
  if (ImGui::Button("Load style")) {
    try {
      Style s = loadStyle(app.stylePath);
      s.eibpr.width = e.width;
      s.eibpr.height = e.height;
      app.style = s;
      app.styleError = "loaded " + app.stylePath;
    } catch (const std::exception& ex) {
      app.styleError = ex.what();
    }
  }
  if (!app.styleError.empty()) ImGui::TextWrapped("%s", app.styleError.c_str());
}

// The timing overlay, top right: the frame, pass one's figures, the passes.
void timingOverlay(const App& app) {
  ImGui::SetNextWindowPos(ImVec2(ImGui::GetIO().DisplaySize.x - 320, 10), ImGuiCond_Always);
  ImGui::SetNextWindowBgAlpha(0.6f);
  ImGui::Begin(
      "timing", nullptr,
      ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoMove);
  ImGui::Text("%.1f ms a frame (%.1f fps)", app.frameMs,
              app.frameMs > 0 ? 1000.0 / app.frameMs : 0.0);
  ImGui::Text("%s", app.shownKind == FrameKind::Moving
                        ? "moving frame (smaller, scaled up); the full one follows"
                        : "full frame");
  ImGui::Text("%s path, %d point draws, s %.2f", std::string(toString(app.stats.pointPath)).c_str(),
              app.stats.pointDraws, app.stats.bufferRatio);
  ImGui::Text("buffer %d x %d, gamma %.3g", app.stats.bufferWidth, app.stats.bufferHeight,
              app.stats.gamma);
  ImGui::Text("LOD: %.2f M of %.2f M points in view", app.stats.pointsSelected / 1e6,
              app.stats.pointsInView / 1e6);
  ImGui::Text("GPU memory %.0f MiB", app.stats.gpuBytes / 1048576.0);
  for (const auto& [pass, ms] : app.stats.passMs) ImGui::Text("  %-13s %6.1f ms", pass.c_str(), ms);
  ImGui::End();
}

}  // namespace

void panels(App& app, const Renderer& renderer) {
  ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(370, 0), ImGuiCond_FirstUseEver);
  ImGui::Begin("libpbpr");
  if (ImGui::CollapsingHeader("Scene", ImGuiTreeNodeFlags_DefaultOpen)) scenePanel(app);
  if (ImGui::CollapsingHeader("View", ImGuiTreeNodeFlags_DefaultOpen)) viewPanel(app);
  if (ImGui::CollapsingHeader("Pass one (E-IBPR)", ImGuiTreeNodeFlags_DefaultOpen))
    passOnePanel(app.style.eibpr);
  if (ImGui::CollapsingHeader("Strokes", ImGuiTreeNodeFlags_DefaultOpen))
    strokesPanel(app.style.painterly);
  if (ImGui::CollapsingHeader("Palette", app.style.painterly.palette.active()
                                             ? ImGuiTreeNodeFlags_DefaultOpen
                                             : ImGuiTreeNodeFlags_None))
    palettePanel(app.style.painterly.palette);
  if (ImGui::CollapsingHeader("Post")) postPanel(app.style.painterly.post);
  if (ImGui::CollapsingHeader("Style file")) styleFilePanel(app, renderer);
  ImGui::End();
  timingOverlay(app);
}

}  // namespace pbpr::viewer
