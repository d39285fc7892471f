// pbpr-viewer's camera path being recorded and played (path_player.h).

#include "path_player.h"

#include <pbpr/error.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <utility>

namespace pbpr::viewer {
namespace {

bool hasSelection(const PathEditor& editor) {
  return editor.selected >= 0 && editor.selected < static_cast<int>(editor.path.keys.size());
}

std::string secondsText(double seconds) {
  std::ostringstream s;
  s << std::setprecision(6) << seconds << " s";
  return s.str();
}

}  // namespace

void addKey(PathEditor& editor, const Camera& camera) {
  std::vector<CameraKey>& keys = editor.path.keys;
  const double time = keys.empty() ? 0.0 : keys.back().time + editor.keySpacing;
  keys.push_back(keyOf(camera, time));
  editor.selected = static_cast<int>(keys.size()) - 1;
  editor.playhead = time;
  editor.message = "key " + std::to_string(editor.selected) + " at " + secondsText(time);
  ++editor.revision;
}

void moveSelectedKey(PathEditor& editor, int step) {
  if (!hasSelection(editor)) return;
  const int to = editor.selected + step;
  std::vector<CameraKey>& keys = editor.path.keys;
  if (to < 0 || to >= static_cast<int>(keys.size())) return;
  CameraKey& a = keys[static_cast<std::size_t>(editor.selected)];
  CameraKey& b = keys[static_cast<std::size_t>(to)];
  std::swap(a.time, b.time);  // the views trade places, the times stay in order
  std::swap(a, b);
  editor.selected = to;
  ++editor.revision;
}

void deleteSelectedKey(PathEditor& editor) {
  if (!hasSelection(editor)) return;
  std::vector<CameraKey>& keys = editor.path.keys;
  keys.erase(keys.begin() + editor.selected);
  editor.selected = std::min(editor.selected, static_cast<int>(keys.size()) - 1);
  if (keys.empty()) {
    editor.view.reset();
    editor.playing = false;
    editor.playhead = 0.0;
  }
  ++editor.revision;
}

bool retimeSelectedKey(PathEditor& editor, double seconds) {
  if (!hasSelection(editor)) return false;
  const std::vector<CameraKey>& keys = editor.path.keys;
  const std::size_t i = static_cast<std::size_t>(editor.selected);
  const bool afterPrevious = i == 0 || seconds > keys[i - 1].time;
  const bool beforeNext = i + 1 == keys.size() || seconds < keys[i + 1].time;
  if (!std::isfinite(seconds) || seconds < 0.0 || !afterPrevious || !beforeNext) {
    editor.message = "key " + std::to_string(i) + ": " + secondsText(seconds) +
                     " is not between its neighbours' times (times must increase)";
    return false;
  }
  editor.path.keys[i].time = seconds;
  editor.message.clear();
  ++editor.revision;
  return true;
}

void showPathAt(PathEditor& editor, double seconds) {
  editor.path.validate();
  const double start = editor.path.keys.front().time;
  const double end = start + editor.path.duration();
  editor.playhead = std::clamp(seconds, start, end);
  editor.view = editor.path.cameraAt(editor.playhead);
}

void jumpToKey(PathEditor& editor, int index) {
  if (index < 0 || index >= static_cast<int>(editor.path.keys.size())) return;
  editor.selected = index;
  editor.playing = false;
  showPathAt(editor, editor.path.keys[static_cast<std::size_t>(index)].time);
}

void advancePlayhead(PathEditor& editor, double seconds) {
  if (!editor.playing || editor.path.keys.empty()) return;
  const double start = editor.path.keys.front().time;
  const double duration = editor.path.duration();
  double t = editor.playhead + seconds;
  if (t > start + duration) {
    if (editor.loop && duration > 0.0) {
      t = start + std::fmod(t - start, duration);
    } else {
      t = start + duration;
      editor.playing = false;
    }
  }
  showPathAt(editor, t);
}

void loadPath(PathEditor& editor, const std::string& file) {
  CameraPath path = CameraPath::load(file);
  editor.path = std::move(path);
  editor.selected = 0;
  editor.playing = false;
  editor.playhead = editor.path.keys.front().time;
  editor.view.reset();
  editor.message = "loaded " + file + ": " + std::to_string(editor.path.keys.size()) + " keys, " +
                   secondsText(editor.path.duration());
  ++editor.revision;
}

void savePath(const PathEditor& editor, const std::string& file, const std::string& styleJson) {
  CameraPath path = editor.path;
  path.styleName.clear();
  path.styleJson = styleJson;
  if (path.keys.empty()) throw Error(file + ": the path has no key to save (add one with K)");
  path.validate();
  path.save(file);
}

std::vector<glm::dvec3> pathLine(const CameraPath& path, int perSegment) {
  std::vector<glm::dvec3> line;
  if (path.keys.size() < 2) return line;
  const int samples = perSegment * static_cast<int>(path.keys.size() - 1);
  const double start = path.keys.front().time;
  const double duration = path.duration();
  for (int i = 0; i <= samples; ++i)
    line.push_back(path.cameraAt(start + duration * static_cast<double>(i) / samples).eye);
  return line;
}

}  // namespace pbpr::viewer
