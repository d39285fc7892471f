#pragma once
// pbpr-viewer's Path panel (an ImGui window of its own): the keys of the
// camera path being recorded, their times, play / pause / scrub, the file;
// and the path drawn over the 3D view, projected through the view's camera
// with ImGui's draw list (no GL of its own).

#include <pbpr/renderer.h>

#include <string>

#include "app.h"

namespace pbpr::viewer {

/// Where the view lies in ImGui's coordinates (points, not pixels).
struct ViewRect {
  float x0 = 0.0f;
  float y0 = 0.0f;
  float x1 = 0.0f;
  float y1 = 0.0f;
  float aspect() const { return (x1 - x0) / (y1 - y0 > 0.0f ? y1 - y0 : 1.0f); }
};

/// Draws the Path window for this frame (between ImGui::NewFrame and Render).
void pathPanel(App& app, const Renderer& renderer, const ViewRect& view);

/// Adds the window's view as a key (the K key and the panel's button).
void addViewAsKey(App& app, const Renderer& renderer, float aspect);

/// Draws the path over the view: the eye's line through the keys, each key
/// a dot with its number and a tick toward its target, the selected one
/// larger. Nothing for a path of fewer than two keys' line, or when the
/// panel turned the line off.
void drawPathOverlay(const App& app, const Renderer& renderer, const ViewRect& view);

/// Reads a path file into app.path; the style it names, if any, becomes the
/// viewer's (as pbpr-batch path uses it), keeping the window's size, unless
/// `keepStyle`. Throws pbpr::Error naming the file.
void loadPathFile(App& app, const std::string& file, bool keepStyle);

/// Writes app.path to `file`, with the style in force when
/// app.path.styleInFile (so that pbpr-batch path renders what the viewer
/// shows). Throws pbpr::Error naming the file.
void savePathFile(const App& app, const std::string& file);

}  // namespace pbpr::viewer
