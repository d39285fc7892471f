#pragma once
// The still life of builtin:scene (scene_model.cpp): a vase, a ring, a
// pumpkin, a pear and a box as signed distance functions on an analytic
// round plinth, with their colours, and the ray tracing of it that the
// virtual scanner (builtin_scene.cpp) shoots its rays into.

#include <cstdint>
#include <glm/glm.hpp>
#include <limits>

namespace pbpr::scene {

// World units, y up, the plinth's top at y = 0.
constexpr float kGroundRadius = 0.9f;
constexpr float kGroundThickness = 0.06f;
// The scene's bounding cylinder, which also bounds the outliers.
constexpr float kSceneBottom = -kGroundThickness, kSceneTop = 1.8f;
// The sphere every view's field of view is fitted to.
const glm::vec3 kSceneCentre(0.0f, 0.87f, 0.0f);
constexpr float kSceneRadius = 1.3f;

enum class Surface : std::uint8_t { kNone, kGround, kVase, kRing, kPumpkin, kPear, kBox };

constexpr float kInfinity = std::numeric_limits<float>::infinity();

struct Hit {
  float t = kInfinity;
  Surface surface = Surface::kNone;
};

/// The first hit of the ray o + t d (d of unit length), t > 0.
Hit traceScene(const glm::vec3& o, const glm::vec3& d);

/// The unit normal of `surface` at `p` (central differences of its distance).
glm::vec3 surfaceNormal(Surface surface, const glm::vec3& p);

/// Albedo in [0, 1] of `surface` at `p`: object colour only, the renderer
/// does the shading.
glm::vec3 albedo(Surface surface, const glm::vec3& p);

}  // namespace pbpr::scene
