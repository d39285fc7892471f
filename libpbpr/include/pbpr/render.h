#pragma once
// The front door: a file or a cloud to a painted image in one call.
//
//   pbpr::writeImage("bunny.png", pbpr::render("bun.conf", "impasto", 800, 600));
//
// The image is what `pbpr-batch render INPUT -o FILE --style STYLE --width W
// --height H` writes: the style's two passes, the camera framing the cloud
// at the image's aspect ratio (the default camera; the style's own camera
// when it has one), images beyond the context's render targets in tiles.
// Everything else (cameras, AOVs, pass one alone, several frames of one
// cloud) is the full API: Context, Renderer, loadInputs (renderer.h, io.h).
//
// Behind it one GL context (createContext with the PBPR_BACKEND environment
// variable, else Backend::Auto: EGL, then OSMesa) and one Renderer, made at
// the first call and kept for the next: a later call compiles no shaders.
// Any thread may call; calls are serialised (one renders at a time), the
// loading and preparing of each call's cloud runs before it takes its turn.
// The context is current on the calling thread during the call only; a
// thread that uses its own Context as well finds none current after a
// call (the Renderer makes its context current on every call itself).

#include <pbpr/image_io.h>
#include <pbpr/point_cloud.h>
#include <pbpr/style.h>

#include <opencv2/core.hpp>
#include <string>

namespace pbpr {

/// Renders `input` (a file path or builtin:NAME, as loadInput() reads it)
/// in `style` (a built-in style's name, e.g. "impasto", or a JSON file's
/// path; builtinStyleNames() lists the names) at width x height: BGR8
/// (CV_8UC3), or BGRA8 when the style's background is transparent, top row
/// first. Throws UsageError for an unknown style or a size outside
/// [1, kMaxImageSize], before anything is read; pbpr::Error naming the file
/// when the input cannot be read, ContextError when no context can be made.
cv::Mat render(const std::string& input, const std::string& style = "default", int width = 512,
               int height = 512);
/// The same with a Style value (its eibpr.width and height replaced by
/// width x height).
cv::Mat render(const std::string& input, const Style& style, int width = 512, int height = 512);

/// A cloud instead of a file (taken by value: std::move it in to spare a copy).
cv::Mat render(PointCloud cloud, const std::string& style = "default", int width = 512,
               int height = 512);
cv::Mat render(PointCloud cloud, const Style& style, int width = 512, int height = 512);

/// Frees the context and the renderer behind render() now (the last cloud
/// with them); the next render() makes new ones. They are freed at exit
/// without this call, by a handler registered when they are first made,
/// unless a render() is still running on another thread then. Waits for a
/// running render() to finish.
void releaseSharedRenderer();

}  // namespace pbpr
