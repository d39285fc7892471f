#pragma once
// The parameters pass one derives per frame from the cloud, the camera and
// the settings: the buffer ratio s and the buffer's size, what the level of
// detail selects, the spacing of the points it selected and so gamma: the
// renderer's policy, apart from its orchestration.
// Pure CPU code: tested without a context.

#include <pbpr/camera.h>
#include <pbpr/eibpr.h>
#include <pbpr/point_cloud.h>

#include <cstdint>

#include "lod/point_lod.h"
#include "passes/seen_points.h"

namespace pbpr {

struct PassOneParams {
  float ratio = 1.0f;  ///< s
  int bufferWidth = 2;
  int bufferHeight = 2;
  std::uint64_t budget = 0;  ///< points a frame may draw (0: no limit)
  LodView lodView;           ///< what selectPoints() needs
  /// The depth the frame is planned at: the distance from the eye to the
  /// cloud's centre, or, for a camera inside the cloud, the median depth
  /// of the points it sees (SeenPoints).
  float referenceDepth = 1.0f;
  /// An automatic s beyond its largest (half the image's smaller side): the
  /// cloud is too sparse for this image to hold the points a buffer pixel
  /// needs, and no mesh can join its pixels (planFrame draws it as splats).
  bool tooSparse = false;
};

/// s, the buffer and the LOD view. `camera` has its clip planes set.
/// `dense`: the cloud is denser than the automatic s's buffer needs (see
/// planPassOne), so an automatic s is at least denseMinRatio(keptShare),
/// keptShare the share of the points in view the LOD keeps at the
/// undense s (0: kDenseMinRatio). The
/// automatic budget is lodPointsPerPixel x budgetPixels(). `seen`
/// (measured): the frame is planned at the depth and the spacing of the
/// points in view instead of the sphere's centre and the sampling interval.
PassOneParams derivePassOneParams(const EibprSettings& settings, const Camera& camera,
                                  const BoundingSphere& sphere, double samplingInterval,
                                  bool dense = false, const SeenPoints* seen = nullptr,
                                  double keptShare = 0.0);

/// The parameters and the LOD's selection of a frame. A cloud of which the
/// LOD would draw less than kDenseKeptShare of the points in view at the
/// automatic s is denser than that buffer needs: its sampling interval no
/// longer describes what is drawn, so it is drawn with s of at least
/// denseMinRatio() of the share kept: kDenseMinRatio at a quarter or less
/// (a 20 M-point scan gets 2 instead of 1; the bunny, of which the LOD
/// keeps about 80%, keeps its s), less toward a half.
struct PassOnePlan {
  PassOneParams params;
  PointSelection selection;
  double spacing = 0.0;  ///< selectedSpacing(): what gamma and the splats refer to
  float gamma = 0.0f;    ///< settings.gamma, or gammaFactor x spacing
};
/// `seen`: what a camera inside the cloud sees (null or not measured: a
/// camera outside, planned from the sphere).
PassOnePlan planPassOne(const EibprSettings& settings, const Camera& camera,
                        const BoundingSphere& sphere, double samplingInterval, const PointLod& lod,
                        const SeenPoints* seen = nullptr);

/// The sampling interval a frame is planned with: the cloud's, or, for a
/// camera inside it, the spacing of the points it sees where that is wider.
double plannedInterval(double samplingInterval, const SeenPoints* seen);

inline constexpr float kDenseMinRatio = 2.0f;
inline constexpr double kDenseKeptShare = 0.5;
inline constexpr double kDenseFullShare = 0.25;

/// The least automatic s of a dense cloud of which the LOD keeps
/// `keptShare` of the points in view: kDenseMinRatio up to kDenseFullShare,
/// 1 from kDenseKeptShare on, geometric between.
float denseMinRatio(double keptShare);

/// The pixels the automatic point budget counts (lodPointsPerPixel a
/// pixel): the buffer's, and at least those of a buffer at s =
/// kDenseMinRatio, so that a close-up's coarse buffer keeps the points its
/// surface layers need.
double budgetPixels(const EibprSettings& settings, const PassOneParams& params);

/// The spacing that gamma and the splats refer to: the cloud's sampling
/// interval, or, where the LOD thinned the cloud, the spacing of
/// pointsPerPixel points in a buffer pixel at the cloud's distance.
double selectedSpacing(const PassOneParams& params, const PointSelection& selection,
                       double samplingInterval);

}  // namespace pbpr
