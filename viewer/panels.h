#pragma once
// pbpr-viewer's ImGui panels: the settings window (scene, view, pass one,
// strokes, post, style file) and the timing overlay. They edit App; a load
// they ask for starts with startLoad.

#include <pbpr/renderer.h>

#include "app.h"

namespace pbpr::viewer {

/// Draws the panels for this frame (between ImGui::NewFrame and Render).
void panels(App& app, const Renderer& renderer);

/// The text shown while the mouse rests on the last ImGui item.
void tooltip(const char* text);

}  // namespace pbpr::viewer
