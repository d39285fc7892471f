// pbpr-viewer's Path panel and the path drawn over the view (path_panel.h).

#include "path_panel.h"

#include <imgui.h>
#include <imgui_stdlib.h>
#include <pbpr/error.h>
#include <pbpr/style.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "panels.h"
#include "views.h"

namespace pbpr::viewer {
namespace {

// Runs an edit that may throw; its error goes to the panel's message.
template <typename F>
void guarded(PathEditor& editor, F edit) {
  try {
    edit();
  } catch (const std::exception& e) {
    editor.message = e.what();
    editor.playing = false;
  }
}

// The keys, one line each: its number and time; a click jumps to it.
void keyList(PathEditor& editor) {
  const std::vector<CameraKey>& keys = editor.path.keys;
  ImGui::BeginChild("keys", ImVec2(0, 110), true);
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const CameraKey& k = keys[i];
    char label[160];
    std::snprintf(label, sizeof label, "%2zu  %7.3f s   eye %.3g %.3g %.3g  fov %.0f", i, k.time,
                  k.eye.x, k.eye.y, k.eye.z, k.fovYDegrees);
    if (ImGui::Selectable(label, editor.selected == static_cast<int>(i)))
      guarded(editor, [&] { jumpToKey(editor, static_cast<int>(i)); });
  }
  ImGui::EndChild();
}

// Move, delete and re-time the selected key.
void selectedKeyControls(PathEditor& editor) {
  if (editor.selected < 0 || editor.selected >= static_cast<int>(editor.path.keys.size())) {
    ImGui::TextDisabled("select a key to move, delete or re-time it");
    return;
  }
  if (ImGui::Button("Earlier")) moveSelectedKey(editor, -1);
  tooltip("Swap this key's view with the one before (the times stay)");
  ImGui::SameLine();
  if (ImGui::Button("Later")) moveSelectedKey(editor, +1);
  ImGui::SameLine();
  if (ImGui::Button("Delete")) deleteSelectedKey(editor);
  if (editor.selected < 0) return;
  double time = editor.path.keys[static_cast<std::size_t>(editor.selected)].time;
  ImGui::SetNextItemWidth(120);
  if (ImGui::InputDouble("key time (s)", &time, 0.1, 1.0, "%.3f",
                         ImGuiInputTextFlags_EnterReturnsTrue))
    retimeSelectedKey(editor, time);
  tooltip("Seconds from the start; between the neighbours' times (Enter applies)");
}

// Interpolation, speed and easing, as the file's members.
void pathSettings(PathEditor& editor) {
  CameraPath& p = editor.path;
  int interpolation = p.interpolation == PathInterpolation::Linear ? 1 : 0;
  ImGui::SetNextItemWidth(130);
  if (ImGui::Combo("curve", &interpolation, "centripetal\0linear\0")) {
    p.interpolation =
        interpolation == 1 ? PathInterpolation::Linear : PathInterpolation::Centripetal;
    ++editor.revision;
  }
  tooltip("Centripetal Catmull-Rom through the keys (no loops or cusps), or straight lines");
  ImGui::SameLine();
  int speed = p.speed == PathSpeed::Constant ? 1 : 0;
  ImGui::SetNextItemWidth(100);
  if (ImGui::Combo("speed", &speed, "keyed\0constant\0")) {
    p.speed = speed == 1 ? PathSpeed::Constant : PathSpeed::Keyed;
    ++editor.revision;
  }
  tooltip("keyed: at each key at its time; constant: even speed along the eye's arc, eased");
  if (p.speed == PathSpeed::Constant) {
    double ease[2] = {p.easeIn, p.easeOut};
    ImGui::SetNextItemWidth(160);
    if (ImGui::InputScalarN("ease in / out", ImGuiDataType_Double, ease, 2, nullptr, nullptr,
                            "%.2f") &&
        ease[0] >= 0.0 && ease[1] >= 0.0 && ease[0] + ease[1] <= 1.0) {
      p.easeIn = ease[0];
      p.easeOut = ease[1];
      ++editor.revision;
    }
    tooltip("Shares of the duration spent speeding up and slowing down (sum at most 1)");
  }
  ImGui::SetNextItemWidth(120);
  ImGui::InputDouble("key spacing (s)", &editor.keySpacing, 0.25, 1.0, "%.2f");
  editor.keySpacing = std::max(editor.keySpacing, 0.01);
  tooltip("A new key comes this long after the last one");
}

// Play / pause, the scrubber, and the way back to the orbit.
void playControls(PathEditor& editor) {
  if (editor.path.keys.empty()) return;
  const double start = editor.path.keys.front().time;
  const double end = start + editor.path.duration();
  if (ImGui::Button(editor.playing ? "Pause" : "Play")) {
    guarded(editor, [&] {
      if (!editor.playing && editor.playhead >= end) editor.playhead = start;
      editor.playing = !editor.playing;
      showPathAt(editor, editor.playhead);
    });
  }
  tooltip("Plays the path in the window at its own speed (space)");
  ImGui::SameLine();
  ImGui::Checkbox("loop", &editor.loop);
  ImGui::SameLine();
  if (ImGui::Button("Orbit")) {
    editor.view.reset();
    editor.playing = false;
  }
  tooltip("Back to the orbit camera (so does dragging in the view)");
  float t = static_cast<float>(editor.playhead);
  if (ImGui::SliderFloat("time", &t, static_cast<float>(start), static_cast<float>(end),
                         "%.2f s")) {
    editor.playing = false;
    guarded(editor, [&] { showPathAt(editor, t); });
  }
  tooltip("Scrub: the view follows the path's camera at this time");
  ImGui::Text("%zu keys, %.2f s%s", editor.path.keys.size(), editor.path.duration(),
              editor.view ? ", the view follows the path" : "");
}

// The file: its name, Save and Load.
void fileControls(App& app) {
  PathEditor& editor = app.path;
  ImGui::SetNextItemWidth(200);
  ImGui::InputText("path file", &editor.file);
  if (ImGui::Button("Save path")) {
    guarded(editor, [&] {
      savePathFile(app, editor.file);
      editor.message = "saved " + editor.file;
    });
  }
  ImGui::SameLine();
  if (ImGui::Button("Load path")) guarded(editor, [&] { loadPathFile(app, editor.file, false); });
  ImGui::SameLine();
  ImGui::Checkbox("with the style", &editor.styleInFile);
  tooltip(
      "Save the style in force in the path file (its \"style\"), so that pbpr-batch path paints "
      "what the viewer shows; a loaded path's style becomes the viewer's");
}

// The style a path file names: a preset beside the file, a built-in name or
// a file, or the style object it holds.
Style styleOfPath(const CameraPath& path, const std::string& file) {
  if (!path.styleJson.empty()) return styleFromJson(path.styleJson, file + ": style");
  namespace fs = std::filesystem;
  const fs::path beside = fs::path(file).parent_path() / path.styleName;
  std::error_code ec;
  const bool isBeside = fs::path(path.styleName).is_relative() && fs::is_regular_file(beside, ec);
  try {
    return loadStyle(isBeside ? beside.string() : path.styleName);
  } catch (const Error& bad) {
    throw Error(file + ": style: " + bad.what());
  }
}

// A point of the world on the view, in ImGui's coordinates; false behind
// the eye (nearer than `nearest` along the view).
struct Projector {
  glm::dvec3 eye, right, up, forward;
  double tanHalf = 1.0;
  ViewRect rect;

  Projector(const Camera& c, const ViewRect& r) : eye(c.eye), rect(r) {
    forward = glm::normalize(c.target - c.eye);
    right = glm::normalize(glm::cross(forward, glm::dvec3(c.up)));
    up = glm::cross(right, forward);
    tanHalf = std::tan(glm::radians(static_cast<double>(c.fovYDegrees)) / 2.0);
  }
  glm::dvec3 toEye(const glm::dvec3& p) const {
    const glm::dvec3 d = p - eye;
    return {glm::dot(d, right), glm::dot(d, up), glm::dot(d, forward)};
  }
  ImVec2 toScreen(const glm::dvec3& e) const {
    const double x = e.x / (e.z * tanHalf * rect.aspect());
    const double y = e.y / (e.z * tanHalf);
    return ImVec2(rect.x0 + static_cast<float>((x + 1.0) / 2.0) * (rect.x1 - rect.x0),
                  rect.y0 + static_cast<float>((1.0 - y) / 2.0) * (rect.y1 - rect.y0));
  }
};

// The segment a-b (eye coordinates) cut to the part in front of `nearest`.
bool clipSegment(glm::dvec3& a, glm::dvec3& b, double nearest) {
  if (a.z < nearest && b.z < nearest) return false;
  if (a.z < nearest) a = a + (b - a) * ((nearest - a.z) / (b.z - a.z));
  if (b.z < nearest) b = b + (a - b) * ((nearest - b.z) / (a.z - b.z));
  return true;
}

// The eye's line, cached by the editor's revision.
const std::vector<glm::dvec3>& cachedLine(const PathEditor& editor) {
  static int revision = -1;
  static const PathEditor* owner = nullptr;
  static std::vector<glm::dvec3> line;
  if (revision != editor.revision || owner != &editor) {
    line.clear();
    try {
      editor.path.validate();
      line = pathLine(editor.path, 48);
    } catch (const std::exception&) {
      // A path that does not form one draws no line; the panel says why.
    }
    revision = editor.revision;
    owner = &editor;
  }
  return line;
}

}  // namespace

void addViewAsKey(App& app, const Renderer& renderer, float aspect) {
  addKey(app.path, viewCamera(app, renderer, aspect));
}

void pathPanel(App& app, const Renderer& renderer, const ViewRect& view) {
  PathEditor& editor = app.path;
  // At the view's bottom right, below the timing overlay.
  const ImVec2 size(440, 380);
  ImGui::SetNextWindowPos(ImVec2(std::max(view.x0, view.x1 - size.x - 10), view.y1 - size.y - 10),
                          ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(size, ImGuiCond_FirstUseEver);
  ImGui::Begin("Path");
  if (ImGui::Button("Add view as key (K)") && app.hasCloud)
    addViewAsKey(app, renderer, view.aspect());
  tooltip("Appends the window's camera as a key, key spacing after the last");
  ImGui::SameLine();
  ImGui::Checkbox("draw path", &editor.drawLine);
  keyList(editor);
  selectedKeyControls(editor);
  pathSettings(editor);
  playControls(editor);
  fileControls(app);
  if (!editor.message.empty()) ImGui::TextWrapped("%s", editor.message.c_str());
  ImGui::End();
}

void drawPathOverlay(const App& app, const Renderer& renderer, const ViewRect& view) {
  const PathEditor& editor = app.path;
  if (!editor.drawLine || editor.path.keys.empty() || !app.hasCloud) return;
  const Projector project(viewCamera(app, renderer, view.aspect()), view);
  const double nearest = 1e-3 * std::max(renderer.framingSphere().radius, 1e-30);
  ImDrawList* draw = ImGui::GetBackgroundDrawList();
  draw->PushClipRect(ImVec2(view.x0, view.y0), ImVec2(view.x1, view.y1), true);
  const std::vector<glm::dvec3>& line = cachedLine(editor);
  for (std::size_t i = 1; i < line.size(); ++i) {
    glm::dvec3 a = project.toEye(line[i - 1]), b = project.toEye(line[i]);
    if (clipSegment(a, b, nearest))
      draw->AddLine(project.toScreen(a), project.toScreen(b), IM_COL32(255, 210, 60, 230), 2.0f);
  }
  for (std::size_t i = 0; i < editor.path.keys.size(); ++i) {
    const CameraKey& k = editor.path.keys[i];
    glm::dvec3 eye = project.toEye(k.eye);
    if (eye.z < nearest) continue;
    // A tick a tenth of the way toward the target: which way the key looks.
    glm::dvec3 toward = project.toEye(k.eye + 0.1 * (k.target - k.eye));
    if (clipSegment(eye, toward, nearest))
      draw->AddLine(project.toScreen(eye), project.toScreen(toward), IM_COL32(90, 200, 255, 230),
                    2.0f);
    const bool selected = editor.selected == static_cast<int>(i);
    const ImVec2 at = project.toScreen(project.toEye(k.eye));
    draw->AddCircleFilled(at, selected ? 7.0f : 5.0f,
                          selected ? IM_COL32(255, 80, 60, 255) : IM_COL32(255, 210, 60, 255));
    // The key's number on a dark label, readable on light and dark canvases.
    const std::string number = std::to_string(i);
    const ImVec2 textAt(at.x + 9, at.y - 9);
    const ImVec2 textSize = ImGui::CalcTextSize(number.c_str());
    draw->AddRectFilled(ImVec2(textAt.x - 2, textAt.y - 1),
                        ImVec2(textAt.x + textSize.x + 2, textAt.y + textSize.y + 1),
                        IM_COL32(30, 30, 30, 200), 3.0f);
    draw->AddText(textAt, IM_COL32(255, 255, 255, 240), number.c_str());
  }
  draw->PopClipRect();
}

void loadPathFile(App& app, const std::string& file, bool keepStyle) {
  PathEditor loaded = app.path;
  loadPath(loaded, file);
  if (!keepStyle && (!loaded.path.styleJson.empty() || !loaded.path.styleName.empty())) {
    Style s = styleOfPath(loaded.path, file);
    s.eibpr.width = app.style.eibpr.width;
    s.eibpr.height = app.style.eibpr.height;
    s.camera.reset();
    app.style = s;
    loaded.message += ", with its style";
  }
  app.path = std::move(loaded);
}

void savePathFile(const App& app, const std::string& file) {
  std::string styleJson;
  if (app.path.styleInFile) {
    Style s = app.style;
    s.camera.reset();
    s.hasSize = false;  // the size is the window's; pbpr-batch path takes --width / --height
    styleJson = toJson(s);
  }
  savePath(app.path, file, styleJson);
}

}  // namespace pbpr::viewer
