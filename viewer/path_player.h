#pragma once
// pbpr-viewer's camera path being recorded and played (PathEditor): the keys
// (a pbpr::CameraPath), the key selected in the Path panel, the playhead and
// whether it runs, and the camera the window shows while it follows the
// path. Everything here is plain state and arithmetic on it (no ImGui, no
// GL), so the panel, the keys and the scripted run share one set of edits.

#include <pbpr/camera.h>
#include <pbpr/camera_path.h>

#include <optional>
#include <string>
#include <vector>

namespace pbpr::viewer {

struct PathEditor {
  CameraPath path;        ///< its keys may be empty while recording starts
  int selected = -1;      ///< the key the panel selected, -1 for none
  double playhead = 0.0;  ///< seconds from the path's start
  bool playing = false;
  bool loop = true;
  double keySpacing = 1.0;  ///< seconds between a new key and the last one
  /// The camera the window shows while it follows the path (a key jumped to,
  /// the playhead scrubbed or playing); empty: the orbit's.
  std::optional<Camera> view;
  std::string file = "path.json";
  std::string message;      ///< what the last save, load or edit said
  bool styleInFile = true;  ///< save the style in force with the path
  bool drawLine = true;     ///< draw the path over the view
  int revision = 0;         ///< counts the edits (the drawn line is cached by it)
};

/// Appends `camera` as a key, keySpacing seconds after the last (at 0 for
/// the first) and selects it.
void addKey(PathEditor& editor, const Camera& camera);

/// Moves the selected key's view one place earlier (-1) or later (+1); the
/// times stay where they were, so they keep increasing.
void moveSelectedKey(PathEditor& editor, int step);

/// Deletes the selected key; the one after it (else before) is selected.
void deleteSelectedKey(PathEditor& editor);

/// Sets the selected key's time; refuses (false, editor.message says why)
/// a time that is not between its neighbours'.
bool retimeSelectedKey(PathEditor& editor, double seconds);

/// Selects key `index` and shows the path's camera at its time (the
/// playhead there, stopped).
void jumpToKey(PathEditor& editor, int index);

/// Puts the playhead at `seconds` (clamped to the path) and shows the
/// path's camera there. Throws pbpr::Error for a path that does not form
/// one (CameraPath::validate) or has no key.
void showPathAt(PathEditor& editor, double seconds);

/// While playing, moves the playhead on by `seconds` of wall time (the
/// path's own speed) and shows the camera there; at the end it loops or
/// stops.
void advancePlayhead(PathEditor& editor, double seconds);

/// Reads a path file into the editor (its keys, settings and style),
/// selects its first key; throws pbpr::Error naming the file.
void loadPath(PathEditor& editor, const std::string& file);

/// The editor's path with `styleJson` as its style (empty: none), as
/// CameraPath::save writes it; throws pbpr::Error naming the file or the
/// key that makes no path.
void savePath(const PathEditor& editor, const std::string& file, const std::string& styleJson);

/// Eye positions along the path, `perSegment` a segment between keys, for
/// the line drawn in the view.
std::vector<glm::dvec3> pathLine(const CameraPath& path, int perSegment);

}  // namespace pbpr::viewer
