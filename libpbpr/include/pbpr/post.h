#pragma once
// Post-processing of the painted image (OpenCV): canvas grain, edge
// darkening from pass one's depth and normal discontinuities, colour
// quantisation and saturation.

#include <pbpr/camera.h>
#include <pbpr/painterly.h>

#include <glm/glm.hpp>

#include <opencv2/core.hpp>

namespace pbpr {

/// What the dynamic and surface grain spaces (PostSettings::grainSpace)
/// need of a frame: its camera and the scene's anchor, in one frame of
/// reference (any, the same for every frame of a sequence). The grain is a
/// function of these, the settings and the seed: a frame rendered alone
/// has the grain it has in a sequence.
///
/// Dynamic: the canvas lies on a sphere around the eye, pinned to the
/// direction of `anchor` (turning the camera by an angle a shifts it by
/// f a pixels, f the focal length in pixels; orbiting the anchor leaves it
/// in place) and scaled by referenceDistance / the anchor's distance (and
/// the zoom), its octaves blended so that the weave keeps between 1 and 2
/// times its nominal size. Surface: where `depth` sees a surface, the weave
/// is projected on it from the world's axes (weighted by the normal) at
/// octaves chosen by the pixel's depth, so it stays on the surface.
struct CanvasView {
  Camera camera;  ///< the frame's camera
  glm::dvec3 anchor{0.0};
  /// The anchor's distance at which the weave has its nominal size in a 40
  /// degree field of view (above 0).
  double referenceDistance = 1.0;
};

/// Applies the steps of `post` that are on, in the order: saturation,
/// quantisation, edge darkening, canvas grain. `color` is CV_8UC3 (BGR),
/// or CV_8UC4 (BGRA, straight alpha: a transparent background), whose
/// colour steps leave alpha alone and whose gains are composited: over any
/// background the result looks like the opaque post over it, the edge
/// darkening beside a silhouette as black at partial alpha, the grain on
/// the paint alone (there is no canvas to grain); `depth` (CV_32FC1 linear eye depth, 0 background)
/// and `normal` (CV_32FC3 eye-space, 0 background) are pass one's AOVs of the same size (they may
/// be empty when edge darkening is off). `seed` keeps the grain fixed for a
/// given run. `view` places the grain of the dynamic and surface grain
/// spaces (required by them: UsageError without it; the surface space also
/// needs `depth`); the screen space ignores it. `bufferPixel` is the size
/// of pass one's buffer pixel in output pixels (the frame's s,
/// FrameStats::bufferRatio; 1 or less: the output's pixel): the edges are
/// found at that scale, so that a sample unlike its neighbours draws none
/// and the silhouette is the surface's smoothed outline. Returns a new
/// image; never modifies the inputs.
cv::Mat postProcess(const cv::Mat& color, const cv::Mat& depth, const cv::Mat& normal,
                    const PostSettings& post, std::uint32_t seed = 1,
                    const CanvasView* view = nullptr, float bufferPixel = 1.0f);

}  // namespace pbpr
