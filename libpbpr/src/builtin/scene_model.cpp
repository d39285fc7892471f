// The still life of builtin:scene (scene_model.h): signed distance
// functions (vase, ring, pumpkin, pear, box) on an analytic round plinth,
// their colours and the tracing. Each object is sphere traced only inside
// its own bounding sphere, which keeps the default scene well under a
// second.
#include "builtin/scene_model.h"

#include <pbpr/builtin.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <glm/gtc/constants.hpp>
#include <limits>

namespace pbpr::scene {

namespace {

// ----------------------------------------------------------------- noise --

float latticeValue(int x, int y, int z) {
  std::uint32_t h = static_cast<std::uint32_t>(x) * 0x8DA6B343u ^
                    static_cast<std::uint32_t>(y) * 0xD8163841u ^
                    static_cast<std::uint32_t>(z) * 0xCB1AB31Fu;
  h ^= h >> 16;
  h *= 0x7FEB352Du;
  h ^= h >> 15;
  h *= 0x846CA68Bu;
  h ^= h >> 16;
  return static_cast<float>(h & 0xFFFFFFu) * (1.0f / 16777215.0f);
}

/// Smooth value noise in [0, 1], period-free.
float valueNoise(const glm::vec3& p) {
  const glm::vec3 f = glm::floor(p);
  const glm::vec3 t = p - f;
  const glm::vec3 w = t * t * (3.0f - 2.0f * t);
  const int x = static_cast<int>(f.x), y = static_cast<int>(f.y), z = static_cast<int>(f.z);
  auto lerp = [](float a, float b, float s) { return a + (b - a) * s; };
  const float x00 = lerp(latticeValue(x, y, z), latticeValue(x + 1, y, z), w.x);
  const float x10 = lerp(latticeValue(x, y + 1, z), latticeValue(x + 1, y + 1, z), w.x);
  const float x01 = lerp(latticeValue(x, y, z + 1), latticeValue(x + 1, y, z + 1), w.x);
  const float x11 = lerp(latticeValue(x, y + 1, z + 1), latticeValue(x + 1, y + 1, z + 1), w.x);
  return lerp(lerp(x00, x10, w.y), lerp(x01, x11, w.y), w.z);
}

/// Three octaves of value noise, in [0, 1]: mottling for the colours.
float fbm(const glm::vec3& p) {
  return (4.0f * valueNoise(p) + 2.0f * valueNoise(p * 2.03f + 17.1f) +
          valueNoise(p * 4.11f - 9.3f)) /
         7.0f;
}

float smoothstepWithSlope(float e0, float e1, float x, float& slope) {
  const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
  slope = (t > 0.0f && t < 1.0f) ? 6.0f * t * (1.0f - t) / (e1 - e0) : 0.0f;
  return t * t * (3.0f - 2.0f * t);
}

float smoothstep(float e0, float e1, float x) {
  float unused;
  return smoothstepWithSlope(e0, e1, x, unused);
}

// ----------------------------------------------------------------- scene --

float groundDistance(const glm::vec3& p) {
  const float half = 0.5f * kGroundThickness;
  const glm::vec2 d(std::sqrt(p.x * p.x + p.z * p.z) - kGroundRadius, std::abs(p.y + half) - half);
  return std::min(std::max(d.x, d.y), 0.0f) + glm::length(glm::max(d, 0.0f));
}

// The vase: a thin-walled surface of revolution, open at the top, with
// spiralling flutes on the body and two beads, so that strokes have
// directions to follow.
const glm::vec3 kVaseBase(-0.05f, 0.0f, -0.15f);
constexpr float kVaseStretch = 1.15f;  // heights of the profile knots to world units
constexpr float kVaseHeight = 1.55f * kVaseStretch;
constexpr float kVaseWall = 0.022f;
constexpr float kVaseFloor = 0.06f;
constexpr int kVaseFlutes = 18;
constexpr float kVaseFluteDepth = 0.03f;  // of the radius
constexpr float kVaseTwist = 0.9f;        // radians per unit height: the flutes spiral

struct ProfileKnot {
  float y, r;
};
constexpr std::array<ProfileKnot, 10> kVaseProfile = {{{0.00f, 0.190f},
                                                       {0.05f, 0.215f},
                                                       {0.10f, 0.200f},
                                                       {0.30f, 0.340f},
                                                       {0.55f, 0.430f},
                                                       {0.80f, 0.410f},
                                                       {1.05f, 0.290f},
                                                       {1.25f, 0.155f},
                                                       {1.42f, 0.150f},
                                                       {1.55f, 0.235f}}};

float profileTangent(std::size_t i) {
  const std::size_t lo = i == 0 ? 0 : i - 1;
  const std::size_t hi = std::min(i + 1, kVaseProfile.size() - 1);
  return (kVaseProfile[hi].r - kVaseProfile[lo].r) / (kVaseProfile[hi].y - kVaseProfile[lo].y);
}

/// The profile's radius at height y and its slope: a cubic Hermite spline
/// through the knots (smooth, and its derivative is exact).
float vaseProfile(float yIn, float& slope) {
  const float y = std::clamp(yIn, kVaseProfile.front().y, kVaseProfile.back().y);
  std::size_t i = 0;
  while (i + 2 < kVaseProfile.size() && y > kVaseProfile[i + 1].y) ++i;
  const ProfileKnot& a = kVaseProfile[i];
  const ProfileKnot& b = kVaseProfile[i + 1];
  const float h = b.y - a.y;
  const float s = (y - a.y) / h;
  const float ma = profileTangent(i) * h, mb = profileTangent(i + 1) * h;
  const float s2 = s * s, s3 = s2 * s;
  const float r = (2 * s3 - 3 * s2 + 1) * a.r + (s3 - 2 * s2 + s) * ma + (-2 * s3 + 3 * s2) * b.r +
                  (s3 - s2) * mb;
  const float dr = (6 * s2 - 6 * s) * a.r + (3 * s2 - 4 * s + 1) * ma + (-6 * s2 + 6 * s) * b.r +
                   (3 * s2 - 2 * s) * mb;
  slope = (y == yIn) ? dr / h : 0.0f;
  return r;
}

struct VaseRadius {
  float r = 0.0f;
  float drdy = 0.0f;
  float drdTheta = 0.0f;
  float flute = 0.0f;  ///< -1 groove .. +1 crest, 0 where there are no flutes
};

/// The wall's radius at height `height` above the base and angle theta.
VaseRadius vaseRadius(float height, float theta) {
  // Everything below is drawn in profile units (the knots' heights); the
  // stretch makes the vase taller without changing its design.
  const float y = height / kVaseStretch;
  VaseRadius v;
  v.r = vaseProfile(y, v.drdy);
  float riseSlope, fallSlope;
  const float rise = smoothstepWithSlope(0.14f, 0.26f, y, riseSlope);
  const float fall = 1.0f - smoothstepWithSlope(0.86f, 0.98f, y, fallSlope);
  const float window = rise * fall;
  const float windowSlope = riseSlope * fall - rise * fallSlope;
  const float phase = static_cast<float>(kVaseFlutes) * (theta + kVaseTwist * y);
  const float c = std::cos(phase), s = std::sin(phase);
  // Flutes as deep as a fixed fraction of the radius keep the same slope
  // all the way down, so the narrow foot is not all grazing facets.
  const float depth = kVaseFluteDepth * v.r * window;
  const float depthSlope = kVaseFluteDepth * (v.drdy * window + v.r * windowSlope);
  v.r += depth * c;
  v.drdy += depthSlope * c - depth * s * kVaseFlutes * kVaseTwist;
  v.drdTheta = -depth * s * kVaseFlutes;
  v.flute = window * c;
  struct Bead {
    float y, height, width;
  };
  for (const Bead& b : {Bead{0.135f, 0.010f, 0.014f}, Bead{1.07f, 0.018f, 0.022f}}) {
    const float u = (y - b.y) / b.width;
    const float g = std::exp(-u * u);
    v.r += b.height * g;
    v.drdy += b.height * g * (-2.0f * u / b.width);
  }
  v.drdy /= kVaseStretch;
  return v;
}

float vaseDistance(const glm::vec3& p) {
  const glm::vec3 q = p - kVaseBase;
  const float rho = std::sqrt(q.x * q.x + q.z * q.z);
  const VaseRadius v = vaseRadius(q.y, std::atan2(q.z, q.x));
  // rho - r has gradient (1, -dr/dy, -dr/dtheta / rho): dividing by its
  // length makes it a distance near the wall, where the thin wall needs it.
  // Toward the axis the flutes' angular term would shrink it to nothing,
  // though the wall is no nearer: there, half the radius stands for rho.
  const float tangential = v.drdTheta / std::max(rho, 0.5f * v.r);
  const float side = (rho - v.r) / std::sqrt(1.0f + v.drdy * v.drdy + tangential * tangential);
  const float outer = std::max(side, -q.y);
  const float cavity = std::max(side + kVaseWall, kVaseFloor - q.y);
  return std::max(std::max(outer, -cavity), q.y - kVaseHeight);
}

// A ring lying on the plinth.
const glm::vec3 kRingCentre(0.5f, 0.055f, 0.42f);
constexpr float kRingMajor = 0.17f, kRingMinor = 0.055f;

float ringDistance(const glm::vec3& p) {
  const glm::vec3 q = p - kRingCentre;
  const glm::vec2 t(std::sqrt(q.x * q.x + q.z * q.z) - kRingMajor, q.y);
  return glm::length(t) - kRingMinor;
}

float cappedCylinderDistance(const glm::vec3& q, float radius, float height) {
  const glm::vec2 d(std::sqrt(q.x * q.x + q.z * q.z) - radius,
                    std::abs(q.y - 0.5f * height) - 0.5f * height);
  return std::min(std::max(d.x, d.y), 0.0f) + glm::length(glm::max(d, 0.0f));
}

// A lobed pumpkin with a stem.
const glm::vec3 kPumpkinCentre(-0.55f, 0.125f, 0.33f);
constexpr float kPumpkinRadius = 0.175f, kPumpkinHalfHeight = 0.125f;
constexpr int kPumpkinLobes = 10;

float pumpkinDistance(const glm::vec3& p) {
  const glm::vec3 q = p - kPumpkinCentre;
  const float lobe = 1.0f + 0.045f * std::cos(kPumpkinLobes * std::atan2(q.z, q.x));
  const glm::vec3 radii(kPumpkinRadius * lobe, kPumpkinHalfHeight, kPumpkinRadius * lobe);
  // Ellipsoid distance estimate (k0 (k0 - 1) / k1), shrunk by the lobes'
  // slope so that it stays a lower bound for the tracer.
  const float k0 = glm::length(q / radii);
  const float k1 = std::max(glm::length(q / (radii * radii)), 1e-6f);
  const float body = k0 * (k0 - 1.0f) / k1 / 1.1f;
  const float stem =
      cappedCylinderDistance(q - glm::vec3(0.0f, kPumpkinHalfHeight - 0.02f, 0.0f), 0.017f, 0.075f);
  return std::min(body, stem);
}

// A pear: two spheres blended, with a thin stem.
const glm::vec3 kPearBase(0.5f, 0.0f, -0.5f);

float pearDistance(const glm::vec3& p) {
  const glm::vec3 q = p - kPearBase;
  const float lower = glm::length(q - glm::vec3(0.0f, 0.12f, 0.0f)) - 0.12f;
  const float upper = glm::length(q - glm::vec3(0.025f, 0.265f, 0.0f)) - 0.07f;
  const float k = 0.09f;  // polynomial smooth minimum
  const float h = std::clamp(0.5f + 0.5f * (upper - lower) / k, 0.0f, 1.0f);
  const float body = upper + (lower - upper) * h - k * h * (1.0f - h);
  // Stem: a capsule leaning away from the blush side.
  const glm::vec3 a(0.03f, 0.32f, 0.0f), b(0.055f, 0.39f, 0.012f);
  const glm::vec3 pa = q - a, ba = b - a;
  const float t = std::clamp(glm::dot(pa, ba) / glm::dot(ba, ba), 0.0f, 1.0f);
  const float stem = glm::length(pa - ba * t) - 0.008f;
  return std::min(body, stem);
}

// A small rounded box, turned about y.
const glm::vec3 kBoxCentre(-0.16f, 0.05f, 0.64f);
const glm::vec3 kBoxHalf(0.12f, 0.05f, 0.075f);
constexpr float kBoxYaw = 0.45f, kBoxRounding = 0.012f;

glm::vec3 boxLocal(const glm::vec3& p) {
  const glm::vec3 q = p - kBoxCentre;
  const float c = std::cos(kBoxYaw), s = std::sin(kBoxYaw);
  return {c * q.x - s * q.z, q.y, s * q.x + c * q.z};
}

float boxDistance(const glm::vec3& p) {
  const glm::vec3 q = glm::abs(boxLocal(p)) - (kBoxHalf - kBoxRounding);
  return glm::length(glm::max(q, 0.0f)) + std::min(std::max(q.x, std::max(q.y, q.z)), 0.0f) -
         kBoxRounding;
}

struct Shape {
  Surface surface;
  glm::vec3 boundCentre;
  float boundRadius;
  float (*distance)(const glm::vec3&);
};

const std::array<Shape, 5> kShapes = {{
    {Surface::kVase, kVaseBase + glm::vec3(0.0f, 0.5f * kVaseHeight, 0.0f), 1.0f, vaseDistance},
    {Surface::kRing, kRingCentre, kRingMajor + kRingMinor + 0.01f, ringDistance},
    {Surface::kPumpkin, kPumpkinCentre, 0.21f, pumpkinDistance},
    {Surface::kPear, kPearBase + glm::vec3(0.01f, 0.2f, 0.0f), 0.22f, pearDistance},
    {Surface::kBox, kBoxCentre, glm::length(kBoxHalf) + 0.01f, boxDistance},
}};

float distanceTo(Surface surface, const glm::vec3& p) {
  if (surface == Surface::kGround) return groundDistance(p);
  for (const Shape& s : kShapes)
    if (s.surface == surface) return s.distance(p);
  return std::numeric_limits<float>::infinity();
}

// --------------------------------------------------------------- tracing --

/// The plinth, analytically: its top disc, side and bottom.
float traceGround(const glm::vec3& o, const glm::vec3& d) {
  float best = kInfinity;
  const float r2 = kGroundRadius * kGroundRadius;
  for (const float planeY : {0.0f, -kGroundThickness}) {
    if (d.y == 0.0f) break;
    const float t = (planeY - o.y) / d.y;
    const glm::vec3 p = o + d * t;
    if (t > 0.0f && t < best && p.x * p.x + p.z * p.z <= r2) best = t;
  }
  const float a = d.x * d.x + d.z * d.z;
  if (a > 0.0f) {
    const float b = o.x * d.x + o.z * d.z;
    const float c = o.x * o.x + o.z * o.z - r2;
    const float disc = b * b - a * c;
    if (disc >= 0.0f) {
      for (const float t : {(-b - std::sqrt(disc)) / a, (-b + std::sqrt(disc)) / a}) {
        const float y = o.y + d.y * t;
        if (t > 0.0f && t < best && y <= 0.0f && y >= -kGroundThickness) best = t;
      }
    }
  }
  return best;
}

/// Sphere traces one shape inside its bounding sphere, up to tMax.
float traceShape(const Shape& shape, const glm::vec3& o, const glm::vec3& d, float tMax) {
  const glm::vec3 oc = o - shape.boundCentre;
  const float b = glm::dot(oc, d);
  const float disc = b * b - (glm::dot(oc, oc) - shape.boundRadius * shape.boundRadius);
  if (disc < 0.0f) return kInfinity;
  const float root = std::sqrt(disc);
  const float tEnd = std::min(-b + root, tMax);
  float t = std::max(-b - root, 0.0f);
  float outside = t;
  constexpr int kMaxSteps = 192;
  constexpr float kHitEpsilon = 2e-5f;
  // Below 1, so that the estimates near concave profiles never step through
  // the vase's thin wall.
  constexpr float kStepFactor = 0.9f;
  for (int step = 0; step < kMaxSteps && t <= tEnd; ++step) {
    const float dist = shape.distance(o + d * t);
    if (dist < kHitEpsilon) {
      if (dist < 0.0f && t > outside) {
        // Stepped inside: bisect back to the crossing.
        float inside = t;
        for (int i = 0; i < 24; ++i) {
          const float mid = 0.5f * (outside + inside);
          (shape.distance(o + d * mid) < 0.0f ? inside : outside) = mid;
        }
        t = outside;
      }
      return t;
    }
    outside = t;
    t += kStepFactor * dist;
  }
  return kInfinity;
}

}  // namespace

Hit traceScene(const glm::vec3& o, const glm::vec3& d) {
  Hit hit;
  hit.t = traceGround(o, d);
  if (hit.t < kInfinity) hit.surface = Surface::kGround;
  for (const Shape& shape : kShapes) {
    const float t = traceShape(shape, o, d, hit.t);
    if (t < hit.t) {
      hit.t = t;
      hit.surface = shape.surface;
    }
  }
  return hit;
}

glm::vec3 surfaceNormal(Surface surface, const glm::vec3& p) {
  constexpr float h = 2e-4f;
  const glm::vec3 g(
      distanceTo(surface, p + glm::vec3(h, 0, 0)) - distanceTo(surface, p - glm::vec3(h, 0, 0)),
      distanceTo(surface, p + glm::vec3(0, h, 0)) - distanceTo(surface, p - glm::vec3(0, h, 0)),
      distanceTo(surface, p + glm::vec3(0, 0, h)) - distanceTo(surface, p - glm::vec3(0, 0, h)));
  const float len = glm::length(g);
  return len > 0.0f ? g / len : glm::vec3(0.0f, 1.0f, 0.0f);
}

// ---------------------------------------------------------------- colour --

namespace {

glm::vec3 groundColour(const glm::vec3& p) {
  const float rho = std::sqrt(p.x * p.x + p.z * p.z);
  if (p.y < -0.004f) return glm::vec3(0.36f, 0.38f, 0.33f) * (0.9f + 0.2f * fbm(p * 9.0f));
  glm::vec3 c(0.47f, 0.52f, 0.43f);
  c *= 0.82f + 0.36f * fbm(p * 3.5f);
  c = glm::mix(c, glm::vec3(0.52f, 0.50f, 0.42f), 0.5f * smoothstep(0.55f, 0.75f, fbm(p * 11.0f)));
  // A painted rim near the edge.
  const float edge = rho / kGroundRadius;
  const float rim = smoothstep(0.885f, 0.895f, edge) * (1.0f - smoothstep(0.925f, 0.935f, edge));
  return glm::mix(c, glm::vec3(0.33f, 0.36f, 0.31f), rim);
}

glm::vec3 vaseColour(const glm::vec3& p) {
  const glm::vec3 q = p - kVaseBase;
  const float theta = std::atan2(q.z, q.x);
  const float rho = std::sqrt(q.x * q.x + q.z * q.z);
  const VaseRadius v = vaseRadius(q.y, theta);
  const float y = q.y / kVaseStretch;  // bands are placed in profile units
  const float mottle = 0.88f + 0.24f * fbm(p * 7.0f);
  if (rho < v.r - 0.5f * kVaseWall && q.y < kVaseHeight - 0.002f)
    return glm::vec3(0.40f, 0.20f, 0.11f) * mottle;  // the unglazed inside
  glm::vec3 c(0.78f, 0.40f, 0.21f);                  // terracotta
  c = glm::mix(c, glm::vec3(0.86f, 0.64f, 0.30f), smoothstep(1.0f, 1.3f, y));  // ochre neck glaze
  c *= 0.9f + 0.1f * v.flute;  // crests catch the glaze, grooves hold the dark
  // Bands: a dark line low, a cream band with a dark wave, dots on the
  // shoulder, a dark bead, a dark lip.
  const glm::vec3 dark(0.36f, 0.15f, 0.09f), cream(0.93f, 0.84f, 0.64f);
  if (y > 0.27f && y < 0.31f) c = glm::vec3(0.55f, 0.19f, 0.10f);
  if (y > 0.50f && y < 0.63f) {
    c = cream * (0.95f + 0.05f * v.flute);
    const float wave = 0.565f + 0.03f * std::sin(6.0f * theta);
    if (std::abs(y - wave) < 0.012f) c = dark;
  }
  if (y > 0.83f && y < 1.0f) {
    constexpr int kDots = 11;
    const float sector = 2.0f * glm::pi<float>() / kDots;
    const float a = theta - sector * std::round(theta / sector);
    const float along = a * rho, up = y - 0.915f;
    if (along * along + up * up < 0.034f * 0.034f) c = cream;
  }
  if (y > 1.045f && y < 1.095f) c = dark;
  if (y > 1.52f) c = glm::vec3(0.42f, 0.18f, 0.10f);
  return c * mottle;
}

glm::vec3 ringColour(const glm::vec3& p) {
  const glm::vec3 q = p - kRingCentre;
  const float around = std::atan2(q.z, q.x);
  const float stripe = smoothstep(0.2f, 0.4f, std::sin(12.0f * around));
  const glm::vec3 c =
      glm::mix(glm::vec3(0.10f, 0.42f, 0.52f), glm::vec3(0.55f, 0.80f, 0.76f), stripe);
  return c * (0.9f + 0.2f * fbm(p * 12.0f));
}

glm::vec3 pumpkinColour(const glm::vec3& p) {
  const glm::vec3 q = p - kPumpkinCentre;
  if (q.y > kPumpkinHalfHeight - 0.012f && q.x * q.x + q.z * q.z < 0.03f * 0.03f)
    return glm::vec3(0.36f, 0.40f, 0.17f) * (0.85f + 0.3f * fbm(p * 40.0f));  // stem
  const float lobe = 0.5f + 0.5f * std::cos(kPumpkinLobes * std::atan2(q.z, q.x));
  glm::vec3 c = glm::mix(glm::vec3(0.72f, 0.30f, 0.05f), glm::vec3(0.97f, 0.56f, 0.12f), lobe);
  // Darker and greener toward the stem.
  c = glm::mix(c, glm::vec3(0.55f, 0.42f, 0.12f), smoothstep(0.7f, 1.0f, q.y / kPumpkinHalfHeight));
  return c * (0.9f + 0.2f * fbm(p * 10.0f));
}

glm::vec3 pearColour(const glm::vec3& p) {
  const glm::vec3 q = p - kPearBase;
  if (q.y > 0.325f) return {0.35f, 0.24f, 0.12f};  // stem
  glm::vec3 c(0.74f, 0.76f, 0.26f);
  const glm::vec2 side = glm::normalize(glm::vec2(q.x, q.z) + glm::vec2(1e-6f, 0.0f));
  const float blush = smoothstep(0.1f, 0.9f, glm::dot(side, glm::normalize(glm::vec2(0.3f, 1.0f))));
  c = glm::mix(c, glm::vec3(0.80f, 0.30f, 0.14f), 0.7f * blush * (0.6f + 0.4f * fbm(p * 8.0f)));
  // Russet speckles.
  if (valueNoise(p * 90.0f) > 0.8f) c *= 0.7f;
  return c;
}

glm::vec3 boxColour(const glm::vec3& p) {
  const glm::vec3 l = boxLocal(p);
  glm::vec3 c(0.16f, 0.22f, 0.52f);
  if (std::abs(l.x) < 0.018f || std::abs(l.x - 0.07f) < 0.006f) c = glm::vec3(0.88f, 0.70f, 0.28f);
  return c * (0.92f + 0.16f * fbm(p * 15.0f));
}

}  // namespace

glm::vec3 albedo(Surface surface, const glm::vec3& p) {
  switch (surface) {
    case Surface::kGround: return groundColour(p);
    case Surface::kVase: return vaseColour(p);
    case Surface::kRing: return ringColour(p);
    case Surface::kPumpkin: return pumpkinColour(p);
    case Surface::kPear: return pearColour(p);
    case Surface::kBox: return boxColour(p);
    case Surface::kNone: break;
  }
  return glm::vec3(0.5f);
}

}  // namespace pbpr::scene

namespace pbpr {

float scannedSceneDistance(const glm::vec3& p) {
  float d = scene::groundDistance(p);
  for (const scene::Shape& s : scene::kShapes) d = std::min(d, s.distance(p));
  return d;
}

}  // namespace pbpr
