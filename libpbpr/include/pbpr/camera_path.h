#pragma once
// A camera path: keyframes (a time, eye, target, up and vertical field of
// view each) and how the camera moves between them. The file format is
// JSON, specified in docs/camera-paths.md (and docs/camera-path.schema.json).
//
// Eye and target go through the keys on centripetal Catmull-Rom curves (no
// loops or cusps between few or unevenly spaced keys) or straight lines; up
// turns between the keys' ups and is kept normal to the view; the field of
// view changes linearly in tan(fov / 2), so a zoom's scale changes evenly.
// The speed is as keyed (a key is reached at its time) or constant along the
// eye's arc length, easing in and out at the ends.

#include <pbpr/camera.h>

#include <glm/glm.hpp>
#include <optional>
#include <string>
#include <vector>

namespace pbpr {

/// One keyframe, in world coordinates.
struct CameraKey {
  double time = 0.0;  ///< seconds from the path's start
  glm::dvec3 eye{0.0, 0.0, 3.0};
  glm::dvec3 target{0.0, 0.0, 0.0};
  glm::dvec3 up{0.0, 1.0, 0.0};
  double fovYDegrees = 40.0;
};

/// A key of `camera` at `time` (its clip planes are not part of a key).
CameraKey keyOf(const Camera& camera, double time);

enum class PathInterpolation { Centripetal, Linear };
enum class PathSpeed { Keyed, Constant };

class CameraPath {
 public:
  std::vector<CameraKey> keys;  ///< times strictly increasing
  PathInterpolation interpolation = PathInterpolation::Centripetal;
  PathSpeed speed = PathSpeed::Keyed;
  /// Constant speed only: the shares of the duration spent speeding up from
  /// rest and slowing down to rest (each in [0, 1], their sum at most 1).
  double easeIn = 0.2;
  double easeOut = 0.2;
  /// The style in force, when the path names one: a built-in style's name
  /// or a preset file (styleName), or a style object (styleJson, its JSON
  /// text). At most one of the two is set.
  std::string styleName;
  std::string styleJson;

  /// Throws UsageError naming the first key (by index) or member that does
  /// not form a path: no key, times not increasing, a value not finite, eye
  /// at target, up parallel to the view, fov outside (0, 180), eases out of
  /// range.
  void validate() const;

  /// Seconds from the first key to the last (0 for a still).
  double duration() const;

  /// The camera at `seconds` from the start (clamped to [0, duration()]).
  /// Its clip planes are left to the renderer (0).
  Camera cameraAt(double seconds) const;

  /// Frames of the path at `fps` frames a second: round(duration x fps),
  /// at least 1. Throws UsageError for an fps that is not above 0.
  int frameCount(double fps) const;
  /// Frames of a render at `fps` that asks for `frames` (when given, at
  /// least 1) or for `seconds` of film (when given, above 0: the path is
  /// spread over round(seconds x fps) frames, at least 1), else
  /// frameCount(fps). Throws UsageError: "frames must be at least 1",
  /// "duration must be above 0 seconds", both given, or frameCount's.
  int frameCount(double fps, std::optional<int> frames, std::optional<double> seconds) const;
  /// The time of frame `frame` of `frames` spread over the whole path: the
  /// first frame is the first key, the last frame the last key.
  double frameTime(int frame, int frames) const;
  /// The cameras of frameCount(fps) frames (frameTime of each).
  std::vector<Camera> cameras(double fps) const;

  /// Times for keys given without one, as the JSON form reads them
  /// (docs/camera-paths.md): 0 for the first key, spread evenly between
  /// given ones, 1 s apart after the last given one, or up to the first
  /// key's time + `duration` (when above 0) for a last key without one.
  /// `timed[i]` says whether key i has its time; the others' are set.
  static void fillTimes(std::vector<CameraKey>& keys, std::vector<bool> timed,
                        double duration = 0.0);

  /// The path as JSON text (version 1, every member, the times resolved).
  std::string toJson() const;
  /// Parses JSON text; `source` (a file name) starts every error message.
  /// Throws pbpr::Error for text that is not a valid path.
  static CameraPath fromJson(const std::string& text, const std::string& source);
  /// Reads a path file; throws pbpr::Error naming the file.
  static CameraPath load(const std::string& path);
  /// Writes toJson() to `path`; throws pbpr::Error naming the file.
  void save(const std::string& path) const;
};

const char* toString(PathInterpolation interpolation);
const char* toString(PathSpeed speed);

}  // namespace pbpr
