#pragma once
// What pbpr-viewer's window shows: the orbit camera the mouse moves, and the
// chosen view (the painting, pass one, an AOV, the buffer) rendered through it.

#include <pbpr/camera.h>
#include <pbpr/renderer.h>

#include <opencv2/core.hpp>

#include "app.h"

namespace pbpr::viewer {

/// The orbit's camera: a turntable camera (common/turntable_camera.h) about
/// the up axis (`up`; Auto: the cloud's, Renderer::upAxis) through the
/// cloud's centre moved by the pan, at the orbit's yaw and pitch, the zoom
/// scaling its distance; clip planes left to the renderer.
Camera orbitCamera(const Orbit& orbit, const Renderer& renderer, float aspect, UpAxis up);

/// The camera the window shows: the path's while the view follows it
/// (app.path.view), else the orbit's.
Camera viewCamera(const App& app, const Renderer& renderer, float aspect);

/// The orbit nearest to `camera`: its target as the pan, its direction as
/// yaw and pitch, its distance as the zoom (the orbit keeps its own field
/// of view and its up axis `up`, as orbitCamera's), so that dragging from
/// a path's view goes on from it.
Orbit orbitFromCamera(const Camera& camera, const Renderer& renderer, float aspect, UpAxis up);

/// Moves the orbit with the mouse: left drag orbits, right or middle drag
/// pans (with a cloud shown), the wheel zooms. `aspect` is the window's.
/// A view that follows the path becomes the orbit nearest to it first.
void orbitWithMouse(App& app, const Renderer& renderer, float aspect);

/// The chosen view through `camera` with `style` (app.style, or a moving
/// frame's), as a BGR image of the style's size; sets app.stats. `profile`:
/// per-pass times in the stats (which change no pixel).
cv::Mat renderView(App& app, Renderer& renderer, const Camera& camera, const Style& style,
                   bool profile);

}  // namespace pbpr::viewer
