// Camera paths (camera_path.h): the curves through the keys, the speed along
// them, and the JSON format of docs/camera-paths.md.

#include <pbpr/camera_path.h>
#include <pbpr/error.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <glm/gtc/quaternion.hpp>
#include <nlohmann/json.hpp>
#include <sstream>

namespace pbpr {
namespace {

using Json = nlohmann::json;

bool finite(const glm::dvec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// The knot interval of a centripetal Catmull-Rom spline: the square root of
// the distance between two control points (alpha = 1/2).
double centripetalInterval(const glm::dvec3& a, const glm::dvec3& b) {
  return std::sqrt(glm::length(b - a));
}

// Point u in [0, 1] of the segment p1-p2 of a centripetal Catmull-Rom spline
// with neighbours p0 and p3 (Barry and Goldman's pyramid). Coincident
// neighbours borrow the middle interval, so no knot interval is 0.
glm::dvec3 centripetalPoint(const glm::dvec3& p0, const glm::dvec3& p1, const glm::dvec3& p2,
                            const glm::dvec3& p3, double u) {
  const double d12 = centripetalInterval(p1, p2);
  if (d12 <= 0.0) return p1;
  double d01 = centripetalInterval(p0, p1);
  double d23 = centripetalInterval(p2, p3);
  if (d01 <= 0.0) d01 = d12;
  if (d23 <= 0.0) d23 = d12;
  const double t0 = 0.0, t1 = d01, t2 = t1 + d12, t3 = t2 + d23;
  const double t = t1 + u * d12;
  const auto mix = [t](const glm::dvec3& a, const glm::dvec3& b, double ta, double tb) {
    return (tb - t) / (tb - ta) * a + (t - ta) / (tb - ta) * b;
  };
  const glm::dvec3 a1 = mix(p0, p1, t0, t1);
  const glm::dvec3 a2 = mix(p1, p2, t1, t2);
  const glm::dvec3 a3 = mix(p2, p3, t2, t3);
  const glm::dvec3 b1 = mix(a1, a2, t0, t2);
  const glm::dvec3 b2 = mix(a2, a3, t1, t3);
  return mix(b1, b2, t1, t2);
}

// Point u of segment `i` (keys i to i+1) of the curve through `points`; the
// ends continue by reflection, so two points give a straight line.
glm::dvec3 curvePoint(const std::vector<glm::dvec3>& points, std::size_t i, double u,
                      PathInterpolation interpolation) {
  const glm::dvec3& p1 = points[i];
  const glm::dvec3& p2 = points[i + 1];
  if (interpolation == PathInterpolation::Linear) return p1 + u * (p2 - p1);
  const glm::dvec3 p0 = i > 0 ? points[i - 1] : 2.0 * p1 - p2;
  const glm::dvec3 p3 = i + 2 < points.size() ? points[i + 2] : 2.0 * p2 - p1;
  return centripetalPoint(p0, p1, p2, p3, u);
}

// A position on the path: segment `index` (keys index to index+1), `u` of it.
struct SegmentPoint {
  std::size_t index = 0;
  double u = 0.0;
};

// Share s of the way, at share tau of the time, with the speed rising
// linearly from rest over easeIn, constant, falling to rest over easeOut.
double eased(double tau, double easeIn, double easeOut) {
  const double peak = 1.0 / (1.0 - 0.5 * (easeIn + easeOut));
  if (tau < easeIn) return peak * tau * tau / (2.0 * easeIn);
  if (tau > 1.0 - easeOut) return 1.0 - peak * (1.0 - tau) * (1.0 - tau) / (2.0 * easeOut);
  return peak * (tau - 0.5 * easeIn);
}

constexpr int kArcSamplesPerSegment = 256;

// The eye's arc length at each sample of each segment, from the start.
std::vector<double> eyeArcLengths(const std::vector<glm::dvec3>& eyes,
                                  PathInterpolation interpolation) {
  std::vector<double> lengths{0.0};
  for (std::size_t i = 0; i + 1 < eyes.size(); ++i) {
    glm::dvec3 last = eyes[i];
    for (int k = 1; k <= kArcSamplesPerSegment; ++k) {
      const glm::dvec3 p =
          curvePoint(eyes, i, static_cast<double>(k) / kArcSamplesPerSegment, interpolation);
      lengths.push_back(lengths.back() + glm::length(p - last));
      last = p;
    }
  }
  return lengths;
}

// The sample at arc length `length` of `lengths`, as a segment point.
SegmentPoint atArcLength(const std::vector<double>& lengths, double length) {
  const auto above = std::upper_bound(lengths.begin(), lengths.end(), length);
  if (above == lengths.end()) {
    return {(lengths.size() - 1) / kArcSamplesPerSegment - 1, 1.0};
  }
  const std::size_t k = static_cast<std::size_t>(above - lengths.begin());  // >= 1
  const double step = lengths[k] - lengths[k - 1];
  const double within = step > 0.0 ? (length - lengths[k - 1]) / step : 0.0;
  const double sample = static_cast<double>(k - 1) + within;
  const std::size_t index = static_cast<std::size_t>(k - 1) / kArcSamplesPerSegment;
  return {index, sample / kArcSamplesPerSegment - static_cast<double>(index)};
}

// Unit `a` turned toward unit `b` by share u of the angle between them.
glm::dvec3 turned(const glm::dvec3& a, const glm::dvec3& b, double u) {
  const double cosAngle = std::clamp(glm::dot(a, b), -1.0, 1.0);
  const double angle = std::acos(cosAngle);
  if (angle < 1e-9) return a;
  if (std::abs(angle - M_PI) < 1e-9) return glm::normalize(a + u * (b - a) + 1e-6);
  return (std::sin((1.0 - u) * angle) * a + std::sin(u * angle) * b) / std::sin(angle);
}

// An up for `forward` at segment point p: the keys' ups turned into each
// other; where that is parallel to the view, the nearer key's up made
// normal to it, else any normal.
glm::dvec3 upAt(const std::vector<CameraKey>& keys, SegmentPoint p, const glm::dvec3& forward) {
  const glm::dvec3 a = glm::normalize(keys[p.index].up);
  const glm::dvec3 b = glm::normalize(keys[p.index + 1].up);
  const glm::dvec3 up = turned(a, b, p.u);
  const glm::dvec3 f = glm::normalize(forward);
  if (glm::length(glm::cross(f, up)) >= 1e-4) return up;
  for (const glm::dvec3& candidate :
       {p.u < 0.5 ? a : b, glm::dvec3(0, 1, 0), glm::dvec3(0, 0, 1), glm::dvec3(1, 0, 0)}) {
    const glm::dvec3 normal = candidate - glm::dot(candidate, f) * f;
    if (glm::length(normal) >= 1e-4) return glm::normalize(normal);
  }
  return up;
}

std::string keyName(std::size_t i) {
  return "key " + std::to_string(i);
}

}  // namespace

const char* toString(PathInterpolation interpolation) {
  return interpolation == PathInterpolation::Linear ? "linear" : "centripetal";
}

const char* toString(PathSpeed speed) {
  return speed == PathSpeed::Constant ? "constant" : "keyed";
}

void CameraPath::validate() const {
  if (keys.empty()) throw UsageError("a camera path needs at least one key");
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const CameraKey& k = keys[i];
    if (!std::isfinite(k.time) || !finite(k.eye) || !finite(k.target) || !finite(k.up) ||
        !std::isfinite(k.fovYDegrees)) {
      throw UsageError(keyName(i) + ": time, eye, target, up and fov must be finite numbers");
    }
    if (i > 0 && !(k.time > keys[i - 1].time)) {
      throw UsageError(keyName(i) + ": its time (" + std::to_string(k.time) +
                       " s) must be after key " + std::to_string(i - 1) + "'s (" +
                       std::to_string(keys[i - 1].time) + " s)");
    }
    Camera camera;
    camera.eye = k.eye;
    camera.target = k.target;
    camera.up = glm::vec3(k.up);
    camera.fovYDegrees = static_cast<float>(k.fovYDegrees);
    try {
      camera.validate();
    } catch (const UsageError& bad) {
      std::string why = bad.what();
      if (why.rfind("camera: ", 0) == 0) why = why.substr(8);
      throw UsageError(keyName(i) + ": " + why);
    }
  }
  const auto share = [](double v) { return v >= 0.0 && v <= 1.0; };
  if (!share(easeIn) || !share(easeOut) || !(easeIn + easeOut <= 1.0)) {
    throw UsageError("ease: in and out must each be in [0, 1] and together at most 1");
  }
}

double CameraPath::duration() const {
  return keys.size() < 2 ? 0.0 : keys.back().time - keys.front().time;
}

CameraKey keyOf(const Camera& camera, double time) {
  CameraKey key;
  key.time = time;
  key.eye = camera.eye;
  key.target = camera.target;
  key.up = glm::dvec3(camera.up);
  key.fovYDegrees = camera.fovYDegrees;
  return key;
}

Camera CameraPath::cameraAt(double seconds) const {
  if (keys.empty()) throw UsageError("a camera path needs at least one key");
  const auto keyCamera = [this](const CameraKey& k) {
    Camera c;
    c.eye = k.eye;
    c.target = k.target;
    c.up = glm::vec3(glm::normalize(k.up));
    c.fovYDegrees = static_cast<float>(k.fovYDegrees);
    return c;
  };
  const double t = std::clamp(seconds - keys.front().time, 0.0, duration());
  if (keys.size() == 1 || t <= 0.0) return keyCamera(keys.front());
  if (t >= duration()) return keyCamera(keys.back());
  std::vector<glm::dvec3> eyes, targets;
  for (const CameraKey& k : keys) {
    eyes.push_back(k.eye);
    targets.push_back(k.target);
  }
  const std::vector<double> arc =
      speed == PathSpeed::Constant ? eyeArcLengths(eyes, interpolation) : std::vector<double>{};
  SegmentPoint p;
  if (!arc.empty() && arc.back() > 0.0) {
    p = atArcLength(arc, arc.back() * eased(t / duration(), easeIn, easeOut));
  } else {
    const double absolute = keys.front().time + t;
    while (p.index + 2 < keys.size() && keys[p.index + 1].time <= absolute) ++p.index;
    const CameraKey& a = keys[p.index];
    p.u = std::clamp((absolute - a.time) / (keys[p.index + 1].time - a.time), 0.0, 1.0);
  }
  if (p.u <= 0.0) return keyCamera(keys[p.index]);
  if (p.u >= 1.0) return keyCamera(keys[p.index + 1]);
  Camera c;
  c.eye = curvePoint(eyes, p.index, p.u, interpolation);
  c.target = curvePoint(targets, p.index, p.u, interpolation);
  c.up = glm::vec3(upAt(keys, p, c.target - c.eye));
  const double tanA = std::tan(glm::radians(keys[p.index].fovYDegrees) / 2.0);
  const double tanB = std::tan(glm::radians(keys[p.index + 1].fovYDegrees) / 2.0);
  c.fovYDegrees = static_cast<float>(glm::degrees(2.0 * std::atan(tanA + p.u * (tanB - tanA))));
  return c;
}

int CameraPath::frameCount(double fps) const {
  if (!(fps > 0.0) || !std::isfinite(fps)) {
    throw UsageError("fps must be above 0, got " + std::to_string(fps));
  }
  return std::max(1, static_cast<int>(std::lround(duration() * fps)));
}

int CameraPath::frameCount(double fps, std::optional<int> frames,
                           std::optional<double> seconds) const {
  if (frames && seconds) throw UsageError("give the frames or the duration, not both");
  if (frames) {
    if (*frames < 1) throw UsageError("frames must be at least 1");
    return *frames;
  }
  if (seconds) {
    if (!(*seconds > 0.0) || !std::isfinite(*seconds))
      throw UsageError("duration must be above 0 seconds");
    return std::max(1, static_cast<int>(std::lround(*seconds * fps)));
  }
  return frameCount(fps);
}

double CameraPath::frameTime(int frame, int frames) const {
  const double start = keys.empty() ? 0.0 : keys.front().time;
  if (frames <= 1) return start;
  return start + duration() * static_cast<double>(frame) / static_cast<double>(frames - 1);
}

std::vector<Camera> CameraPath::cameras(double fps) const {
  const int frames = frameCount(fps);
  std::vector<Camera> out;
  out.reserve(static_cast<std::size_t>(frames));
  for (int f = 0; f < frames; ++f) out.push_back(cameraAt(frameTime(f, frames)));
  return out;
}

}  // namespace pbpr
